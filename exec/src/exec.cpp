#include "gr1x/exec.hpp"
