#include "../high/x.hpp"
#include "dgtex/low/a.hpp"
#include "internal/bridge.hpp"
