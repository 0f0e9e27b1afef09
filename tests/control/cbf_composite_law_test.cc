#include "control/cbf_composite_law.h"
#include <gtest/gtest.h>
