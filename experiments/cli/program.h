#pragma once
// The `skipframe` program as a function: main() calls it, and a test can run the real program
// in its own process, with registrations of its own linked in (a test-only relabeler, agent, ...).
namespace skipframe {

// Parses the command line and runs the subcommand: 0 on success, 2 for bad input (one line on
// stderr), 128 + N when stopped by signal N, 1 for an internal error.
int skipframe_main(int argc, const char* const* argv);

}  // namespace skipframe
