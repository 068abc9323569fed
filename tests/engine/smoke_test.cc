#include <gtest/gtest.h>

#include "engine/world.h"

TEST(Smoke, Builds) { SUCCEED(); }
