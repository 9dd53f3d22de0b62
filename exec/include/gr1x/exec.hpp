// gr1x executor library: stepping strategies, the open-world loop, simulation.
#pragma once
#include "gr1x/solver.hpp"
