#include "gr1x/frontend.hpp"
