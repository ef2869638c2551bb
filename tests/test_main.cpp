// GoogleTest entry point shared by every test binary: the same process set-up as the program.
#include <gtest/gtest.h>

#include "core/util/malloc_tuning.h"
#include "envs/mujoco_errors.h"

int main(int argc, char** argv) {
  skipframe::tune_malloc();
  skipframe::install_mujoco_error_handlers();
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
