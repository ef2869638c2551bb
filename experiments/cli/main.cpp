// skipframe: the command-line program (experiments/cli/program.h).
#include "core/util/malloc_tuning.h"
#include "experiments/cli/program.h"

int main(int argc, char** argv) {
  skipframe::tune_malloc();
  return skipframe::skipframe_main(argc, argv);
}
