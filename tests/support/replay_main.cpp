// A minimal replay program (the -O0 build of tests/loop.cmake): surgauto_replay_O0 SESSION OUT.
#include <cstdio>
#include <exception>

#include "replay.hpp"
#include "session.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: surgauto_replay_O0 SESSION OUT\n");
    return 2;
  }
  try {
    const auto s = surgauto::harness::parse_session(surgauto::harness::read_text(argv[1]), argv[1]);
    std::string text;
    for (const auto& l : surgauto::harness::replay_session(s)) text += l + "\n";
    surgauto::harness::write_text(argv[2], text);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "surgauto_replay_O0: %s\n", e.what());
    return 3;
  }
  return 0;
}
