// GoogleTest entry point shared by every test binary: the same process set-up as the program.
#include <gtest/gtest.h>

#include <cstdlib>

#include "core/util/malloc_tuning.h"
#include "envs/mujoco_errors.h"

int main(int argc, char** argv) {
  skipframe::tune_malloc();
  skipframe::install_mujoco_error_handlers();
  // Estimates come from the shipped cost table unless a test says otherwise: the default, this
  // machine's table, is measured on first use (a minute), and the programs the tests run inherit this.
  const char* table = std::getenv("SKIPFRAME_COST_TABLE");
  if (table == nullptr || *table == '\0') ::setenv("SKIPFRAME_COST_TABLE", SKIPFRAME_SOURCE_DIR "/experiments/costs.toml", 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
