#include "core/util/environment_switch.h"

#include <gtest/gtest.h>

#include <cstdlib>

namespace skipframe {
namespace {

constexpr const char* kName = "SKIPFRAME_ENVIRONMENT_SWITCH_TEST";

TEST(EnvironmentSwitch, MatchesOnlyTheExactValue) {
  unsetenv(kName);
  EXPECT_FALSE(environment_variable_is(kName, "default"));
  setenv(kName, "default", 1);
  EXPECT_TRUE(environment_variable_is(kName, "default"));
  EXPECT_FALSE(environment_variable_is(kName, "torch"));
  setenv(kName, "defaults", 1);
  EXPECT_FALSE(environment_variable_is(kName, "default"));
  setenv(kName, "", 1);
  EXPECT_FALSE(environment_variable_is(kName, "default"));
  unsetenv(kName);
}

}  // namespace
}  // namespace skipframe
