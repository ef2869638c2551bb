#pragma once
// Runs an external program (gnuplot) without a shell, so no argument needs quoting, and waits for it.
#include <filesystem>
#include <string>
#include <vector>

namespace skipframe {

struct ProgramOutcome {
  bool started = false;     // false: the program could not be run (not installed, not executable)
  std::string start_error;  // why it could not be started
  int exit_status = -1;     // its exit status; -1 when it was killed by a signal
  int signal = 0;           // the signal that killed it, if any
};

// Runs argv[0] (looked up in PATH) with argv, stdin from /dev/null and stdout and stderr into
// `output_file`.
ProgramOutcome run_program(const std::vector<std::string>& argv, const std::filesystem::path& output_file);

}  // namespace skipframe
