#pragma once
// Runs the built `skipframe` program the way a user does and captures what it prints.
#include <string>

namespace skipframe::testing {

struct ProgramResult {
  int exit_status = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

// `arguments` is appended to the program path as shell words.
ProgramResult run_skipframe(const std::string& arguments);
// The same with `environment` ("NAME=value ..." shell words) set for the program only.
ProgramResult run_skipframe_with(const std::string& environment, const std::string& arguments);

// A fresh, empty directory under the system temp folder.
std::string fresh_temp_dir(const std::string& name);

}  // namespace skipframe::testing
