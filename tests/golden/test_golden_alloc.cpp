// Every recorded golden session (fixtures/tasks/*/sessions/*.session.txt.zst, found at run time, so a new
// golden is covered without editing this file) through a fresh core with the allocation guard
// alive from the first tick to the last: no tick allocates, on any thread, and neither does
// reset(). The outputs stepped under the guard are then checked against the golden outputs, so the
// guarded run is the real replay and not a shortcut.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "alloc_guard.hpp"
#include "surgauto/session/replay.hpp"
#include "surgauto/session/session.hpp"

using namespace surgauto;

namespace {

// Every task's sessions: "<task>/<name>" for fixtures/tasks/<task>/sessions/<name>.session.txt.zst.
std::vector<std::string> golden_sessions() {
  std::vector<std::string> names;
  const std::string suffix = ".session.txt.zst";
  for (const auto& task : std::filesystem::directory_iterator(std::string(SURGAUTO_FIXTURES_DIR) + "/tasks")) {
    if (!std::filesystem::is_directory(task.path() / "sessions")) continue;
    for (const auto& e : std::filesystem::directory_iterator(task.path() / "sessions")) {
      const std::string f = e.path().filename().string();
      if (f.size() > suffix.size() && f.compare(f.size() - suffix.size(), suffix.size(), suffix) == 0)
        names.push_back(task.path().filename().string() + "/" + f.substr(0, f.size() - suffix.size()));
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

// The guarded part of one pass: every tick stepped, the allocation count read after each.
// Returns the index of the first tick that allocated (-1: none) and how many allocations it made.
struct Pass {
  int64_t first_allocating_tick = -1;
  int64_t allocations_there = 0;
  int64_t total = 0;
};

Pass guarded_pass(core::Controller& c, const std::vector<core::ControllerInput>& inputs,
                  std::vector<core::ControllerOutput>& outs, bool reset_first) {
  Pass p;
  surgauto::testing::AllocGuard guard;
  int64_t before = 0;
  if (reset_first) {
    c.reset();
    before = guard.allocations();
    if (before != 0) p.first_allocating_tick = -2;  // reset() itself allocated
  }
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    c.step(inputs[i], outs[i]);
    const int64_t now = guard.allocations();
    if (now != before && p.first_allocating_tick == -1) {
      p.first_allocating_tick = static_cast<int64_t>(i);
      p.allocations_there = now - before;
    }
    before = now;
  }
  p.total = guard.allocations();
  return p;
}

TEST(GoldenAlloc, EveryGoldenSessionIsFound) {
  const std::vector<std::string> names = golden_sessions();
  EXPECT_GE(names.size(), 3u);
  for (const char* n : {"peg_and_ring/paper", "peg_and_ring/drop", "peg_and_ring/moved"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
}

TEST(GoldenAlloc, NoTickOfAnyGoldenSessionAllocates) {
  if (!surgauto::testing::AllocGuard::active()) GTEST_SKIP() << "allocation counting is off under sanitizers";
  for (const std::string& name : golden_sessions()) {
    SCOPED_TRACE(name);
    const std::string task = name.substr(0, name.find('/')), file = name.substr(name.find('/') + 1);
    const std::string dir = std::string(SURGAUTO_FIXTURES_DIR) + "/tasks/" + task + "/sessions/";
    const session::Session s = session::parse_session(session::read_text(dir + file + ".session.txt.zst"), name);
    const std::string golden = session::read_text(dir + file + ".outputs.txt.zst");
    const std::vector<std::string> action_names = session::session_action_names(s);
    ASSERT_FALSE(s.ticks.empty());
    // Set-up (may allocate): configure, the inputs decoded, the outputs' storage.
    core::Controller c;
    ASSERT_EQ(c.configure(session::controller_config_from_session(s)), core::Status::kOk);
    std::vector<core::ControllerInput> inputs;
    inputs.reserve(s.ticks.size());
    for (const auto& t : s.ticks) inputs.push_back(session::input_of(s, t));
    std::vector<core::ControllerOutput> outs(inputs.size());

    for (const bool after_reset : {false, true}) {
      const Pass p = guarded_pass(c, inputs, outs, after_reset);
      EXPECT_EQ(p.total, 0) << (after_reset ? "after reset(): " : "") << "first allocating tick "
                            << p.first_allocating_tick << " (-2: reset itself) made " << p.allocations_there;
      EXPECT_EQ(p.first_allocating_tick, -1);
      std::vector<std::string> lines;
      lines.reserve(outs.size());
      for (const auto& o : outs) lines.push_back(session::format_output(o, action_names));
      const session::OutputDiff d = session::compare_outputs(lines, golden);
      EXPECT_EQ(d.line, 0u) << (after_reset ? "after reset(): " : "") << d.message;
    }
  }
}

}  // namespace
