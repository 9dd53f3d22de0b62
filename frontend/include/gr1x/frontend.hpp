// gr1x front ends: reading specifications into the IR (gr1x/spec.hpp).
#pragma once
#include "gr1x/spec.hpp"
