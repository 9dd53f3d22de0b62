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

