#pragma once
#include "dgtex/high/b.hpp"
