// Runs a shell command line and captures what it prints: the tests that drive the real `brhpo`
// binary (its path is the BRHPO_BINARY definition of those tests) use this.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace brhpo::testing {

struct CliRun {
  int code = -1;       // exit status; -1 when the command did not exit normally
  std::string output;  // stdout and stderr together
};

inline CliRun RunCaptured(const std::string& command_line) {
  const std::string cmd = command_line + " 2>&1";
  CliRun run;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return run;
  std::array<char, 4096> buffer;
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) {
    run.output.append(buffer.data(), n);
  }
  const int status = pclose(pipe);
  run.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

}  // namespace brhpo::testing
