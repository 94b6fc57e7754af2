// The pieces of harness/examples that a user pastes: the wait-free triple buffer and the
// libfranka-shaped CoreCallback (docs/examples.md).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "alloc_guard.hpp"
#include "libfranka_callback.hpp"
#include "ros2_controller.hpp"
#include "surgauto/session/replay.hpp"
#include "surgauto/session/session.hpp"
#include "triple_buffer.hpp"

namespace {

using namespace surgauto;
using examples::TripleBuffer;

// The bare core over a session whose measured orientations went through a conversion first (as a
// libfranka matrix or a ROS message arrives): what the shims must reproduce exactly.
std::vector<std::string> bare_core(const session::Session& s, core::Quat (*convert)(const core::Quat&)) {
  core::Controller c;
  EXPECT_EQ(c.configure(session::controller_config_from_session(s)), core::Status::kOk);
  const std::vector<std::string> action_names = session::session_action_names(s);
  std::vector<std::string> out;
  core::ControllerOutput o;
  for (const auto& t : s.ticks) {
    core::ControllerInput in = session::input_of(s, t);
    in.robot.tcp_orientation = convert(in.robot.tcp_orientation);
    c.step(in, o);
    out.push_back(session::format_output(o, action_names));
  }
  return out;
}
core::Quat via_franka(const core::Quat& q) { return core::from_franka_o_t_ee(core::to_franka_o_t_ee(core::Pose{core::Vec3::Zero(), q})).orientation; }
core::Quat via_pose_msg(const core::Quat& q) { return core::from_pose_msg(core::to_pose_msg(core::Pose{core::Vec3::Zero(), q})).orientation; }

TEST(TripleBuffer, ReaderSeesTheLatestPublishedValueAndWhetherItIsFresh) {
  TripleBuffer<int> b(7);
  bool fresh = true;
  EXPECT_EQ(b.read(&fresh), 7);
  EXPECT_FALSE(fresh);
  b.write(1);
  b.write(2);  // the reader skips 1: only the newest matters
  EXPECT_EQ(b.read(&fresh), 2);
  EXPECT_TRUE(fresh);
  EXPECT_EQ(b.read(&fresh), 2);
  EXPECT_FALSE(fresh);
  b.back() = 3;  // filled but not published: invisible
  EXPECT_EQ(b.read(&fresh), 2);
  EXPECT_FALSE(fresh);
  b.publish();
  EXPECT_EQ(b.read(&fresh), 3);
  EXPECT_TRUE(fresh);
}

// A value whose every field is the sequence number: a torn read would mix two numbers.
struct Wide {
  std::array<int64_t, 64> v{};
};

TEST(TripleBuffer, NoTornOrOutOfOrderReadsAcrossThreads) {
  TripleBuffer<Wide> b;
  constexpr int64_t kCount = 200000;
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (int64_t k = 1; k <= kCount; ++k) {
      Wide& w = b.back();
      w.v.fill(k);
      b.publish();
    }
    done.store(true);
  });
  int64_t last = 0, torn = 0, backwards = 0, reads = 0;
  for (;;) {
    const bool finished = done.load();
    const Wide& w = b.read();
    const int64_t k = w.v[0];
    for (int64_t x : w.v) torn += x != k;
    backwards += k < last;
    last = k;
    ++reads;
    if (finished && k == kCount) break;
    if (finished && reads > 10 * kCount) break;  // never hang
  }
  writer.join();
  EXPECT_EQ(torn, 0);
  EXPECT_EQ(backwards, 0);
  EXPECT_EQ(last, kCount);  // the last value published is seen
}

TEST(TripleBuffer, ReadAndPublishDoNotAllocate) {
  if (!surgauto::testing::AllocGuard::active()) GTEST_SKIP() << "allocation counting is off under sanitizers";
  TripleBuffer<core::Percept> b;
  core::Percept p;
  surgauto::testing::AllocGuard guard;
  for (int i = 0; i < 1000; ++i) {
    p.time_ns = i;
    b.write(p);
    EXPECT_EQ(b.read().time_ns, i);
  }
  EXPECT_EQ(guard.allocations(), 0);
}

// The recorded paper session through the callback: the same outputs as the core called directly
// (the callback adds nothing), finite commands, and no heap allocation in any tick.
TEST(CoreCallback, ReplaysThePaperSessionLikeTheBareCoreWithoutAllocating) {
  const std::string path = std::string(SURGAUTO_FIXTURES_DIR) + "/tasks/peg_and_ring/sessions/paper.session.txt.zst";
  const session::Session s = session::parse_session(session::read_text(path), path);
  const std::vector<std::string> action_names = session::session_action_names(s);
  const core::ControllerConfig cfg = session::controller_config_from_session(s);
  const std::vector<std::string> expected = bare_core(s, via_franka);
  ASSERT_EQ(expected.size(), s.ticks.size());

  TripleBuffer<core::Percept> percepts;
  examples::CoreCallback callback(cfg, percepts, 0, s.ticks.size() + 1);
  ASSERT_EQ(callback.configured(), core::Status::kOk);
  std::vector<core::ControllerOutput> outs(s.ticks.size());
  std::vector<franka_shaped::Command> cmds(s.ticks.size());
  int32_t published = -1;
  int64_t non_finite = 0, finished_at = -1;
  franka_shaped::RobotState state;
  {
    const bool counting = surgauto::testing::AllocGuard::active();
    surgauto::testing::AllocGuard guard;
    for (std::size_t i = 0; i < s.ticks.size(); ++i) {
      const session::SessionTick& t = s.ticks[i];
      if (t.percept != published && t.percept >= 0) {  // the camera thread's side, here in line
        percepts.write(s.percepts[static_cast<std::size_t>(t.percept)]);
        published = t.percept;
      }
      state.O_T_EE = core::to_franka_o_t_ee(core::Pose{t.tcp, t.orientation});
      state.gripper_width = t.gripper_width;
      state.gripper_grasped = t.grasped;
      const auto period = static_cast<uint64_t>(t.period_ns / core::kNsPerMs);  // 0 on the first call
      const franka_shaped::Command cmd = callback(state, franka_shaped::Duration(period));
      non_finite += franka_shaped::is_finite(cmd) ? 0 : 1;
      if (cmd.motion_finished && finished_at < 0) finished_at = t.time_ns;
      outs[i] = callback.output();
      cmds[i] = cmd;
    }
    if (counting) {
      EXPECT_EQ(guard.allocations(), 0);
    }
  }
  EXPECT_EQ(non_finite, 0);
  for (std::size_t i = 0; i < s.ticks.size(); ++i) {
    const franka_shaped::Command& cmd = cmds[i];
    ASSERT_EQ(cmd.O_T_EE, core::to_franka_o_t_ee(outs[i].setpoint));
    const auto want = outs[i].gripper_event == core::GripperAction::kClose  ? franka_shaped::GripperCommand::kGrasp
                      : outs[i].gripper_event == core::GripperAction::kOpen ? franka_shaped::GripperCommand::kOpen
                                                                            : franka_shaped::GripperCommand::kNone;
    ASSERT_EQ(cmd.gripper, want);
    ASSERT_EQ(session::format_output(outs[i], action_names), expected[i]) << "time " << s.ticks[i].time_ns;
  }
  EXPECT_EQ(outs.back().status, core::Status::kTaskDone);
  EXPECT_EQ(finished_at, s.ticks.back().time_ns);  // motion_finished exactly when the task is done
}

}  // namespace

namespace {

// The ros2_control shape: the recorded paper session through the loaned interfaces and update():
// the bare core's outputs, finite commands, zero heap allocations in update().
TEST(SurgautoController, UpdateReplaysThePaperSessionWithoutAllocating) {
  using namespace ros2_shaped;
  const std::string path = std::string(SURGAUTO_FIXTURES_DIR) + "/tasks/peg_and_ring/sessions/paper.session.txt.zst";
  const session::Session s = session::parse_session(session::read_text(path), path);
  const std::vector<std::string> action_names = session::session_action_names(s);
  const std::vector<std::string> expected = bare_core(s, via_pose_msg);

  examples::SurgautoController controller;
  ASSERT_EQ(controller.on_configure(session::controller_config_from_session(s)), CallbackReturn::SUCCESS);
  std::array<double, 9> state{};
  std::array<double, 9> command{};
  std::vector<StateInterface> si;
  std::vector<CommandInterface> ci;
  for (std::size_t i = 0; i < state.size(); ++i) si.push_back({examples::kStateNames[i], &state[i]});
  for (std::size_t i = 0; i < command.size(); ++i) ci.push_back({examples::kCommandNames[i], &command[i]});
  const Time t0{123456789000LL};
  ASSERT_EQ(controller.on_activate(si, ci, t0), CallbackReturn::SUCCESS);

  std::vector<core::ControllerOutput> outs(s.ticks.size());
  std::vector<std::array<double, 9>> commands(s.ticks.size());
  std::vector<return_type> results(s.ticks.size());
  int32_t published = -1;
  {
    const bool counting = surgauto::testing::AllocGuard::active();
    surgauto::testing::AllocGuard guard;
    for (std::size_t i = 0; i < s.ticks.size(); ++i) {
      const session::SessionTick& t = s.ticks[i];
      if (t.percept != published && t.percept >= 0) {
        core::Percept p = s.percepts[static_cast<std::size_t>(t.percept)];  // stamped in ROS time, as a topic would be
        p.time_ns += t0.ns;
        p.scene_time_ns += t0.ns;
        controller.percept_callback(p);
        published = t.percept;
      }
      state = {t.tcp.x(), t.tcp.y(), t.tcp.z(), t.orientation.x(), t.orientation.y(), t.orientation.z(), t.orientation.w(),
               t.gripper_width, t.grasped ? 1.0 : 0.0};
      results[i] = controller.update(Time{t0.ns + t.time_ns}, Duration{t.period_ns});
      outs[i] = controller.output();
      commands[i] = command;
    }
    if (counting) {
      EXPECT_EQ(guard.allocations(), 0);
    }
  }
  for (std::size_t i = 0; i < s.ticks.size(); ++i) {
    ASSERT_EQ(session::format_output(outs[i], action_names), expected[i]) << "time " << s.ticks[i].time_ns;
    ASSERT_EQ(results[i], return_type::OK) << "time " << s.ticks[i].time_ns;
    for (double v : commands[i]) ASSERT_TRUE(std::isfinite(v)) << "time " << s.ticks[i].time_ns;
    const core::PoseMsg m = core::to_pose_msg(outs[i].setpoint);
    ASSERT_EQ(commands[i][examples::kCx], m.position.x);
    ASSERT_EQ(commands[i][examples::kCz], m.position.z);
    ASSERT_EQ(commands[i][examples::kCqw], m.orientation.w);
    ASSERT_EQ(commands[i][examples::kCGripper], static_cast<double>(static_cast<int>(outs[i].gripper_event)));
  }
  EXPECT_EQ(outs.back().status, core::Status::kTaskDone);
}

}  // namespace
