#include "core/util/run_program.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

extern char** environ;

namespace skipframe {

ProgramOutcome run_program(const std::vector<std::string>& argv, const std::filesystem::path& output_file) {
  ProgramOutcome outcome;
  if (argv.empty()) {
    outcome.start_error = "no program named";
    return outcome;
  }
  std::vector<char*> arguments;
  for (const std::string& argument : argv) arguments.push_back(const_cast<char*>(argument.c_str()));
  arguments.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, output_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  // glibc reports a failed exec (program missing) as posix_spawnp's own return value.
  const int spawn_error = posix_spawnp(&pid, argv[0].c_str(), &actions, nullptr, arguments.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawn_error != 0) {
    outcome.start_error = std::strerror(spawn_error);
    return outcome;
  }
  outcome.started = true;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      outcome.start_error = std::strerror(errno);
      return outcome;
    }
  }
  if (WIFEXITED(status)) {
    outcome.exit_status = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    outcome.signal = WTERMSIG(status);
  }
  // An exec failure in the child exits 127 on older C libraries.
  if (outcome.exit_status == 127) {
    outcome.started = false;
    outcome.start_error = "exit status 127 (command not found?)";
  }
  return outcome;
}

}  // namespace skipframe
