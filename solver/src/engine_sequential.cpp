#include "engines.hpp"
namespace gr1x::engine_factories {
std::unique_ptr<Engine> make_sequential() { throw Error(ErrorKind::Internal, "engine sequential: not implemented yet"); }
}  // namespace gr1x::engine_factories
