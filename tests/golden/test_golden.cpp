// Golden sessions: each recorded session replays through a fresh core bit for bit; each golden is
// regenerated from its scenario and must give the same bytes AND a success by the simulator's
// verdict, which the session records (final ring poses, rings placed, collisions, final status)
// and which this test judges by its own geometry from the board file (golden_verdict.hpp: every
// ring threaded on its colour's peg and at rest on the board, no collision, task done), so a
// golden can never bless a failed run; a verdict of a failed run is rejected; the same scenario
// twice gives the same bytes; the core's tick allocates nothing over whole recorded runs; every
// setting that reaches the core is in the session.
#include <gtest/gtest.h>

#include <cmath>
#include <cctype>
#include <functional>
#include <map>

#include "alloc_guard.hpp"
#include "golden_verdict.hpp"
#include "scenario.hpp"
#include "simulation.hpp"
#include "surgauto/io/input_error.hpp"
#include "surgauto/io/settings_text.hpp"
#include "surgauto/session/replay.hpp"
#include "surgauto/session/session.hpp"

using namespace surgauto;
using namespace surgauto::harness;
using session::Session;
namespace st = surgauto::testing;

namespace {

// A golden: "<task>/<name>", the session fixtures/tasks/<task>/sessions/<name>.* of the scenario
// fixtures/tasks/<task>/scenarios/<name>.yaml.
std::string task_of(const std::string& golden) { return golden.substr(0, golden.find('/')); }
std::string name_of(const std::string& golden) { return golden.substr(golden.find('/') + 1); }
std::string task_dir(const std::string& golden) { return std::string(SURGAUTO_FIXTURES_DIR) + "/tasks/" + task_of(golden); }
std::string fixture(const std::string& golden, const std::string& suffix) {
  return task_dir(golden) + "/sessions/" + name_of(golden) + suffix;
}
std::string scenario(const std::string& golden) { return task_dir(golden) + "/scenarios/" + name_of(golden) + ".yaml"; }
const char* const kGoldens[] = {"peg_and_ring/paper", "peg_and_ring/drop", "peg_and_ring/moved",
                                "ring_rotation/rotation", "ring_rotation/rotation-drop", "ring_rotation/rotation-moved",
                                "fls_peg_transfer/transfer"};

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::size_t p = 0;
  while (p < text.size()) {
    std::size_t e = text.find('\n', p);
    if (e == std::string::npos) e = text.size();
    out.push_back(text.substr(p, e - p));
    p = e + 1;
  }
  return out;
}

const LoopSetup& setup(const std::string& golden = "peg_and_ring/paper") {
  static std::map<std::string, LoopSetup> loaded;
  const std::string t = task_of(golden);
  auto it = loaded.find(t);
  if (it == loaded.end()) it = loaded.emplace(t, load_setup(task_dir(golden), SURGAUTO_FIXTURES_DIR)).first;
  return it->second;
}

class Golden : public ::testing::TestWithParam<const char*> {};

TEST_P(Golden, RecordedSessionReplaysBitForBit) {
  const std::string name = GetParam();
  const Session s = session::parse_session(session::read_text(fixture(name, ".session.txt.zst")), name);
  const std::string golden = session::read_text(fixture(name, ".outputs.txt.zst"));
  const auto replayed = session::replay_session(s);
  const session::OutputDiff d = session::compare_outputs(replayed, golden);
  EXPECT_EQ(d.line, 0u) << name << ": " << d.message;
  EXPECT_NE(lines(golden).back().find(" task_done End "), std::string::npos) << lines(golden).back();
}

TEST_P(Golden, RegeneratedFromItsScenarioGivesTheSameBytesAndASuccess) {
  // The regeneration command (fixtures/tasks/peg_and_ring/sessions/README.md):
  //   surgauto run fixtures/tasks/peg_and_ring/scenarios/<name>.yaml --out DIR --compress --quiet
  const std::string name = GetParam();
  const Scenario sc = load_scenario(scenario(name));
  Session s;
  std::vector<std::string> out;
  // The goldens are physics runs (MuJoCo: the verdict from the physics state, docs/sim.md).
  RunOptions opt;
  const RunResult r = run_scenario(setup(name), sc, opt, &s, &out);
  // The simulator's verdict, independent of the core's opinion, as it reports it ...
  EXPECT_TRUE(r.success) << name << ": " << r.reason;
  EXPECT_EQ(r.rings_placed, r.rings);
  EXPECT_EQ(r.collisions, 0) << r.first_collision;
  // ... and as the session records it, judged by the test's own geometry.
  const auto problems = st::verdict_problems(s, st::read_board_geometry(scenario(name)));
  EXPECT_TRUE(problems.empty()) << name << ": " << st::joined(problems);
  EXPECT_EQ(session::format_session(s), session::read_text(fixture(name, ".session.txt.zst")))
      << name << ": the recorded session changed; if on purpose, regenerate it (fixtures/tasks/peg_and_ring/sessions/README.md)";
  const session::OutputDiff d = session::compare_outputs(out, session::read_text(fixture(name, ".outputs.txt.zst")));
  EXPECT_EQ(d.line, 0u) << name << ": " << d.message;
}

TEST_P(Golden, CheckedInVerdictIsASuccessByTheBoardGeometry) {
  const std::string name = GetParam();
  const Session s = session::parse_session(session::read_text(fixture(name, ".session.txt.zst")), name);
  ASSERT_TRUE(s.verdict.has_value()) << name << ": a golden session must record the simulator's verdict (version 4)";
  const auto problems = st::verdict_problems(s, st::read_board_geometry(scenario(name)));
  EXPECT_TRUE(problems.empty()) << name << ": " << st::joined(problems);
}
INSTANTIATE_TEST_SUITE_P(Sessions, Golden, ::testing::ValuesIn(kGoldens), [](const ::testing::TestParamInfo<const char*>& i) {
  std::string n = i.param;
  for (char& c : n) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return n;
});

TEST(GoldenVerdict, ARingOffItsPegACollisionOrAnUnfinishedTaskIsRejected) {
  // The check that backs the goldens must be able to fail: the paper golden's verdict, changed
  // one way at a time and written through the session format, is rejected each time.
  const Session golden = session::parse_session(session::read_text(fixture("peg_and_ring/paper", ".session.txt.zst")), "paper");
  ASSERT_TRUE(golden.verdict.has_value());
  const st::BoardGeometry board = st::read_board_geometry(scenario("peg_and_ring/paper"));
  ASSERT_TRUE(st::verdict_problems(golden, board).empty());
  auto judged = [&](const std::function<void(session::Verdict&)>& change) {
    Session s = golden;
    change(*s.verdict);
    return st::verdict_problems(session::parse_session(session::format_session(s), "changed"), board);
  };
  // A ring whose hole holds the peg (centre within R - r - peg radius = 18 mm of its axis, 0.5 mm
  // more for soft contacts) is on it; 19 mm off is not.
  auto to_peg_offset = [&](session::Verdict& v, double dx) {
    v.rings[0].centre.x() = board.pegs[0].x + dx;  // ring 0 and peg 0: both red on the paper board
    v.rings[0].centre.y() = board.pegs[0].y;
  };
  ASSERT_EQ(st::colour_word(golden.verdict->rings[0].colour), board.pegs[0].colour);
  EXPECT_TRUE(judged([&](session::Verdict& v) { to_peg_offset(v, 0.018); }).empty());
  EXPECT_FALSE(judged([&](session::Verdict& v) { to_peg_offset(v, 0.019); }).empty());
  // Off its peg although the simulator's flag says on: the geometry decides.
  EXPECT_FALSE(judged([](session::Verdict& v) { v.rings[1].centre.x() += 0.05; }).empty());
  // On its peg but lying on the peg's top (not at rest on the board), or tilted.
  EXPECT_FALSE(judged([](session::Verdict& v) { v.rings[2].centre.z() += 0.08; }).empty());
  // Sunk into the table by a soft contact (0.3 mm) is at rest; 2 mm up (on something) is not.
  EXPECT_TRUE(judged([](session::Verdict& v) { v.rings[2].centre.z() -= 0.0003; }).empty());
  EXPECT_FALSE(judged([](session::Verdict& v) { v.rings[2].centre.z() += 0.002; }).empty());
  EXPECT_FALSE(judged([](session::Verdict& v) { v.rings[2].axis = core::Vec3(0.0, 0.6, 0.8); }).empty());
  // On the peg of another colour: swap two rings' colours.
  EXPECT_FALSE(judged([](session::Verdict& v) { std::swap(v.rings[0].colour, v.rings[1].colour); }).empty());
  // The simulator counted it off its peg.
  EXPECT_FALSE(judged([](session::Verdict& v) { v.rings[1].on_peg = false; }).empty());
  EXPECT_FALSE(judged([](session::Verdict& v) { v.rings_placed = 2; }).empty());
  // A ring missing from the verdict.
  EXPECT_FALSE(judged([](session::Verdict& v) {
    v.rings.pop_back();
    v.rings_placed = 2;
  }).empty());
  // One contact.
  EXPECT_FALSE(judged([](session::Verdict& v) { v.collisions = 1; }).empty());
  // The task not complete.
  EXPECT_FALSE(judged([](session::Verdict& v) { v.final_status = core::Status::kPlacementUnseen; }).empty());
  // No verdict at all (a version 3 session).
  Session none = golden;
  none.verdict.reset();
  EXPECT_FALSE(st::verdict_problems(none, board).empty());
}

TEST(GoldenVerdict, InTheRotationTaskARingOnThePegOfItsOwnColourIsOffItsTarget) {
  // The ring-rotation task's goals are its board's `target`s: its golden passes, and the same
  // verdict with the red ring moved onto the red peg (its own colour, not its target) does not.
  const std::string g = "ring_rotation/rotation";
  const Session golden = session::parse_session(session::read_text(fixture(g, ".session.txt.zst")), g);
  const st::BoardGeometry board = st::read_board_geometry(scenario(g));
  ASSERT_TRUE(st::verdict_problems(golden, board).empty()) << st::joined(st::verdict_problems(golden, board));
  Session s = golden;
  for (auto& r : s.verdict->rings)
    if (st::colour_word(r.colour) == "red")
      for (const auto& p : board.pegs)
        if (p.colour == "red") r.centre = core::Vec3(p.x, p.y, r.centre.z());
  EXPECT_FALSE(st::verdict_problems(s, board).empty());
}

TEST(Replay, TickLoopAllocatesNothingOverEveryGoldenSession) {
  if (!surgauto::testing::AllocGuard::active()) GTEST_SKIP() << "allocation counting is off under sanitizers";
  for (const char* name : kGoldens) {
    const Session s = session::parse_session(session::read_text(fixture(name, ".session.txt.zst")), name);
    core::Controller c;
    ASSERT_EQ(c.configure(session::controller_config_from_session(s)), core::Status::kOk);
    std::vector<core::ControllerInput> inputs;
    inputs.reserve(s.ticks.size());
    for (const auto& t : s.ticks) inputs.push_back(session::input_of(s, t));
    core::ControllerOutput out;
    int64_t allocations = 0;
    int done = 0;
    {
      surgauto::testing::AllocGuard guard;
      for (const auto& in : inputs) {
        c.step(in, out);
        done += out.status == core::Status::kTaskDone;
      }
      c.reset();
      for (const auto& in : inputs) c.step(in, out);
      allocations = guard.allocations();
    }
    EXPECT_EQ(allocations, 0) << name;
    EXPECT_GT(done, 0) << name;
  }
}

TEST(Replay, AllocationGuardCanFail) {
  if (!surgauto::testing::AllocGuard::active()) GTEST_SKIP() << "allocation counting is off under sanitizers";
  int64_t n = 0;
  {
    surgauto::testing::AllocGuard guard;
    std::vector<int>* volatile v = new std::vector<int>(100);  // volatile: not optimised away
    delete v;
    n = guard.allocations();
  }
  EXPECT_GT(n, 0);
}

TEST(Replay, SameScenarioTwiceSameBytesAndRecordReplayAgree) {
  Scenario sc = load_scenario(std::string(SURGAUTO_FIXTURES_DIR) + "/tasks/peg_and_ring/scenarios/paper.yaml");
  sc.time_limit = 6.0;  // a prefix of the task is enough to compare
  Session a, b;
  std::vector<std::string> oa, ob;
  run_scenario(setup(), sc, RunOptions{}, &a, &oa);
  run_scenario(setup(), sc, RunOptions{}, &b, &ob);
  EXPECT_EQ(session::format_session(a), session::format_session(b));
  EXPECT_EQ(oa, ob);
  const Session parsed = session::parse_session(session::format_session(a), "a");
  EXPECT_EQ(session::format_session(parsed), session::format_session(a));  // decode-encode round trip
  EXPECT_EQ(session::replay_session(parsed), oa);
  // A run cut short is a failed run, and its recorded verdict says so.
  ASSERT_TRUE(parsed.verdict.has_value());
  EXPECT_NE(parsed.verdict->final_status, core::Status::kTaskDone);
  EXPECT_LT(parsed.verdict->rings_placed, 3);
  EXPECT_FALSE(st::verdict_problems(parsed, st::read_board_geometry(scenario("peg_and_ring/paper"))).empty());
}

TEST(Replay, TheSessionRecordsEverySettingThatReachedTheCore) {
  // The session's settings blob is exactly the configuration the run used: a changed default
  // shows up as a changed session header.
  const Scenario sc = load_scenario(std::string(SURGAUTO_FIXTURES_DIR) + "/tasks/peg_and_ring/scenarios/paper.yaml");
  Scenario shorter = sc;
  shorter.time_limit = 1.0;
  Session s;
  run_scenario(setup(), shorter, RunOptions{}, &s);
  const core::ControllerSettings used = controller_settings(setup(), sc);
  EXPECT_EQ(s.blobs.at("settings"), io::format_settings(used));
  core::ControllerSettings changed = used;
  changed.placement.max_corrections += 1;
  EXPECT_NE(io::format_settings(changed), s.blobs.at("settings"));
  // And the replay's configuration is the recorded one, setting by setting.
  EXPECT_EQ(io::format_settings(session::controller_config_from_session(s).settings), s.blobs.at("settings"));
}

}  // namespace
