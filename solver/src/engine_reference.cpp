#include "engines.hpp"
namespace gr1x::engine_factories {
std::unique_ptr<Engine> make_reference() { throw Error(ErrorKind::Internal, "engine reference: not implemented yet"); }
}  // namespace gr1x::engine_factories
