#pragma once
// Runs the surgauto program (SURGAUTO_EXE, defined by the test target) with arguments and returns
// its exit code and its stdout and stderr together.
#include <array>
#include <cstdio>
#include <string>

#include <sys/wait.h>

namespace surgauto::testing {

struct CliRun {
  int code;
  std::string out;
};

inline CliRun run_cli(const std::string& args) {
  const std::string cmd = std::string(SURGAUTO_EXE) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (p && fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = p ? pclose(p) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

}  // namespace surgauto::testing
