// Runs the built kanedyn program (KANEDYN_CLI) for end-to-end tests.
#pragma once

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <string>

namespace kanedyn::testing_support {

struct CliRun {
  int status;       // exit status; -1 if the program did not exit normally (a crash)
  std::string out;  // its standard output (merged with the standard error by run_shell and run_cli)
};

// Runs a shell command line as it is: its exit status and standard output.
inline CliRun run_command(const std::string& cmd) {
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (std::size_t n = fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// Runs `command` with /bin/sh; its exit status and merged output ("2>&1" is appended).
inline CliRun run_shell(const std::string& command) { return run_command(command + " 2>&1"); }

// kanedyn ARGS, standard output and standard error merged.
inline CliRun run_cli(const std::string& args) { return run_shell(std::string(KANEDYN_CLI) + " " + args); }

}  // namespace kanedyn::testing_support
