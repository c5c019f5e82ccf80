#pragma once
#include "dgtex/low/a.hpp"
