// Factories of the registered engines; each is defined in its engine's .cpp.
#pragma once

#include <memory>

#include "gr1x/solver.hpp"

namespace gr1x::engine_factories {

std::unique_ptr<Engine> make_reference();
std::unique_ptr<Engine> make_sequential();
std::unique_ptr<Engine> make_parallel();
std::unique_ptr<Engine> make_graphblas();
std::unique_ptr<Engine> make_recycling();

}  // namespace gr1x::engine_factories

namespace gr1x {
// The sequential engine's method (engine_sequential.cpp): counter-based
// worklists on the calling thread, no TBB. The parallel engine solves small
// games with it (Engine::solve_on_one_thread).
Solution solve_with_worklists(const GameGraph& game, const SolveOptions& options);
}  // namespace gr1x
