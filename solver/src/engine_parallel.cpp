#include "engines.hpp"
namespace gr1x::engine_factories {
std::unique_ptr<Engine> make_parallel() { throw Error(ErrorKind::Internal, "engine parallel: not implemented yet"); }
}  // namespace gr1x::engine_factories
