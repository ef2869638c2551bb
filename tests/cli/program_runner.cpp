#include "tests/cli/program_runner.h"

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace skipframe::testing {
namespace {

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

std::string fresh_temp_dir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("skipframe_cli_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

ProgramResult run_skipframe(const std::string& arguments) { return run_skipframe_with("", arguments); }

ProgramResult run_skipframe_with(const std::string& environment, const std::string& arguments) {
  // Unique per process and call: ctest runs test processes side by side.
  static std::atomic<int> calls{0};
  const std::filesystem::path scratch =
      fresh_temp_dir("capture_" + std::to_string(::getpid()) + "_" + std::to_string(++calls));
  const std::string command = (environment.empty() ? std::string() : "env " + environment + " ") +
                              std::string(SKIPFRAME_BINARY) + " " + arguments + " >" + (scratch / "out").string() +
                              " 2>" + (scratch / "err").string() + " </dev/null";
  const int status = std::system(command.c_str());
  ProgramResult result;
  result.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = slurp(scratch / "out");
  result.err = slurp(scratch / "err");
  std::filesystem::remove_all(scratch);
  return result;
}

}  // namespace skipframe::testing
