// A minimal replay program (the -O0 build of tests/golden/golden.cmake): surgauto_replay_O0 SESSION OUT.
#include <cstdio>
#include <exception>

#include "surgauto/session/replay.hpp"
#include "surgauto/session/session.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: surgauto_replay_O0 SESSION OUT\n");
    return 2;
  }
  try {
    namespace ss = surgauto::session;
    const auto s = ss::parse_session(ss::read_text(argv[1]), argv[1]);
    std::string text;
    for (const auto& l : ss::replay_session(s)) text += l + "\n";
    ss::write_text(argv[2], text);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "surgauto_replay_O0: %s\n", e.what());
    return 3;
  }
  return 0;
}
