#include "dgtex/low/a.hpp"
