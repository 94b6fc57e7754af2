// Recorded sessions replay bit for bit; the same scenario twice gives the same bytes; the core's
// tick allocates nothing over a whole recorded run; the controller's safety holds.
#include <gtest/gtest.h>

#include <cmath>

#include "alloc_guard.hpp"
#include "replay.hpp"
#include "scenario.hpp"
#include "session.hpp"
#include "simulation.hpp"
#include "surgauto/io/input_error.hpp"

using namespace surgauto;
using namespace surgauto::harness;

namespace {

std::string fixture(const std::string& name) { return std::string(SURGAUTO_FIXTURES_DIR) + "/sessions/" + name; }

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

class Golden : public ::testing::TestWithParam<const char*> {};

TEST_P(Golden, RecordedSessionReplaysBitForBit) {
  const std::string name = GetParam();
  const Session s = parse_session(read_text(fixture(name + ".session.txt.zst")), name);
  const auto golden = lines(read_text(fixture(name + ".outputs.txt.zst")));
  const auto replayed = replay_session(s);
  ASSERT_EQ(replayed.size(), golden.size());
  for (std::size_t i = 0; i < golden.size(); ++i) ASSERT_EQ(replayed[i], golden[i]) << name << " line " << i + 1;
  // The golden run succeeded by the simulator's own account; its last output says the task is done.
  EXPECT_NE(golden.back().find(" task_done End "), std::string::npos) << golden.back();
}
INSTANTIATE_TEST_SUITE_P(Sessions, Golden, ::testing::Values("paper", "drop", "moved"));

TEST(Replay, TickLoopAllocatesNothing) {
  if (!surgauto::testing::AllocGuard::active()) GTEST_SKIP() << "allocation counting is off under sanitizers";
  const Session s = parse_session(read_text(fixture("drop.session.txt.zst")), "drop");
  core::Controller c;
  ASSERT_EQ(c.configure(controller_config_from_session(s)), core::Status::kOk);
  std::vector<core::ControllerInput> inputs(s.ticks.size());
  for (std::size_t i = 0; i < s.ticks.size(); ++i) {
    const auto& t = s.ticks[i];
    inputs[i].tick = t.tick;
    inputs[i].robot.tcp_position = t.tcp;
    inputs[i].robot.gripper_width = t.gripper_width;
    inputs[i].robot.gripper_grasped = t.grasped;
    if (t.percept >= 0) inputs[i].percept = s.percepts[static_cast<std::size_t>(t.percept)];
  }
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
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(done, 0);
}

TEST(Replay, SameScenarioTwiceSameBytesAndRecordReplayAgree) {
  const LoopSetup setup = load_setup(SURGAUTO_FIXTURES_DIR);
  Scenario sc = load_scenario(std::string(SURGAUTO_FIXTURES_DIR) + "/scenarios/paper.yaml");
  sc.time_limit = 6.0;  // a prefix of the task is enough to compare
  Session a, b;
  std::vector<std::string> oa, ob;
  run_scenario(setup, sc, RunOptions{}, &a, &oa);
  run_scenario(setup, sc, RunOptions{}, &b, &ob);
  EXPECT_EQ(format_session(a), format_session(b));
  EXPECT_EQ(oa, ob);
  const Session parsed = parse_session(format_session(a), "a");
  EXPECT_EQ(format_session(parsed), format_session(a));  // decode-encode round trip
  EXPECT_EQ(replay_session(parsed), oa);
}

TEST(Session, MalformedFilesNameTheLine) {
  EXPECT_THROW(parse_session("not a session\n", "x"), io::InputError);
  try {
    parse_session("surgauto-session 1\nT 0 -1 0.1 0.2 0.3 0.08\n", "bad.txt");
    FAIL();
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.txt:2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("grasped"), std::string::npos) << e.what();
  }
  try {
    parse_session("surgauto-session 1\nT 5 -1 0.1 0.2 0.3 0.08 0\nT 5 -1 0.1 0.2 0.3 0.08 0\n", "bad.txt");
    FAIL();
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.txt:3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_session("surgauto-session 1\nT 0 7 0.1 0.2 0.3 0.08 0\n", "x"), io::InputError);  // unknown percept
  EXPECT_THROW(parse_session("surgauto-session 1\nblob a 100\nshort\n", "x"), io::InputError);
}

// --- the controller's safety holds, driven directly ---------------------------------------------

core::ControllerConfig paper_config() {
  const LoopSetup setup = load_setup(SURGAUTO_FIXTURES_DIR);
  return controller_config(setup, load_scenario(std::string(SURGAUTO_FIXTURES_DIR) + "/scenarios/paper.yaml"));
}

core::Percept first_percept() {
  const Session s = parse_session(read_text(fixture("paper.session.txt.zst")), "paper");
  return s.percepts.front();
}

// The inputs of the first tick: the arm at the standard location, gripper open, the first percept.
core::ControllerInput at_start() {
  core::ControllerInput in;
  in.percept = first_percept();
  in.robot.tcp_position = core::Vec3(0.40, 0.0, 0.30);
  in.robot.gripper_width = 0.08;
  return in;
}

bool finite(const core::ControllerOutput& o) {
  return core::all_finite(o.setpoint) && std::isfinite(o.yaw) && std::isfinite(o.gripper_width);
}

TEST(ControllerSafety, NanRobotStateHoldsWithAReason) {
  core::Controller c;
  ASSERT_EQ(c.configure(paper_config()), core::Status::kOk);
  core::ControllerInput in = at_start();
  core::ControllerOutput out;
  for (int t = 0; t < 50; ++t) {
    in.tick = t;
    c.step(in, out);
    ASSERT_TRUE(core::is_ok(out.status)) << core::status_name(out.status);
  }
  const core::Vec3 held = out.setpoint;
  in.tick = 50;
  in.robot.tcp_position.x() = std::nan("");
  EXPECT_EQ(c.step(in, out), core::Status::kInvalidInput);
  EXPECT_TRUE(finite(out));
  EXPECT_EQ(out.setpoint, held);
  EXPECT_EQ(out.gripper, core::GripperAction::kNone);  // opens nothing, closes nothing
  in.robot.tcp_position.x() = 0.40;                     // latched until reset
  in.tick = 51;
  EXPECT_EQ(c.step(in, out), core::Status::kInvalidInput);
}

TEST(ControllerSafety, NanPerceptAndPerceptFromTheFuture) {
  core::Controller c;
  ASSERT_EQ(c.configure(paper_config()), core::Status::kOk);
  core::ControllerInput in = at_start();
  in.percept.rings[0].grasp.y() = std::nan("");
  core::ControllerOutput out;
  EXPECT_EQ(c.step(in, out), core::Status::kInvalidInput);
  EXPECT_TRUE(finite(out));
  core::Controller d;
  ASSERT_EQ(d.configure(paper_config()), core::Status::kOk);
  in.percept = first_percept();
  in.percept.time_ms = 500;
  in.tick = 10;
  EXPECT_EQ(d.step(in, out), core::Status::kInvalidInput);
}

TEST(ControllerSafety, StalePerceptHoldsThenResumes) {
  core::Controller c;
  ASSERT_EQ(c.configure(paper_config()), core::Status::kOk);
  core::ControllerInput in = at_start();
  core::ControllerOutput out;
  for (int t = 0; t <= 300; ++t) {
    in.tick = t;
    c.step(in, out);
    ASSERT_TRUE(core::is_ok(out.status)) << t;
  }
  in.tick = 301;  // the percept is now 301 ms old
  EXPECT_EQ(c.step(in, out), core::Status::kStalePercept);
  EXPECT_TRUE(finite(out));
  in.percept.time_ms = 301;
  in.tick = 302;
  EXPECT_TRUE(core::is_ok(c.step(in, out))) << core::status_name(out.status);
}

TEST(ControllerSafety, SetpointNeverLeavesTheWorkspace) {
  core::ControllerConfig cfg = paper_config();
  cfg.workspace_max.y() = 0.05;  // the red ring (y = 0.12) is now outside
  core::Controller c;
  ASSERT_EQ(c.configure(cfg), core::Status::kOk);
  core::ControllerInput in = at_start();
  core::ControllerOutput out;
  core::Status last = core::Status::kOk;
  for (int t = 0; t < 100 && core::is_ok(last); ++t) {
    in.tick = t;
    last = c.step(in, out);
    EXPECT_LE(out.setpoint.y(), 0.05);
  }
  EXPECT_EQ(last, core::Status::kOutOfWorkspace);
}

}  // namespace

namespace {

void expect_scenario_error(const std::string& yaml, const std::string& where, const std::string& what) {
  try {
    parse_scenario(yaml, "s.yaml");
    FAIL() << "no error for: " << yaml;
  } catch (const io::InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(where, 0), 0u) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

const char* const kBoard =
    "board:\n"
    "  pegs: [{colour: red, base: [0.5, 0.2]}, {colour: blue, base: [0.6, -0.2]}]\n"
    "  rings: [{colour: red, centre: [0.4, 0.1]}, {colour: blue, centre: [0.4, -0.1]}]\n";

TEST(Scenario, BadFilesNameFileLineAndKey) {
  const std::string b = kBoard;
  EXPECT_NO_THROW(parse_scenario(b + "sequence: [blue, red]\n", "s.yaml"));
  expect_scenario_error(b + "sequence: [blue, red]\nspeed: 3\n", "s.yaml:5:1:", "unknown key 'speed'");
  expect_scenario_error(b + "sequence: [blue, green]\n", "s.yaml:4:", "no green ring");
  expect_scenario_error(b + "sequence: [blue]\n", "s.yaml:4:", "every ring once");
  expect_scenario_error(b + "rates: {camera_hz: 500}\n", "s.yaml:4:", "out of range");
  expect_scenario_error(b + "faults:\n  - {type: teleport}\n", "s.yaml:5:", "unknown type 'teleport'");
  expect_scenario_error(b + "faults:\n  - {type: move_ring, at: 1}\n", "s.yaml:5:", "by: expected [dx, dy]");
  expect_scenario_error(b + "time_limit: .nan\n", "s.yaml:4:", "finite");
  expect_scenario_error("board:\n  rings: [{colour: red, centre: [0.4, 0.1]}]\n", "s.yaml:", "has no peg");
  expect_scenario_error("board: [1, 2\n", "s.yaml:", "YAML syntax");
}

}  // namespace
