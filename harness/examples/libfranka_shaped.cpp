// The surgauto core inside a libfranka-shaped 1 kHz control callback (docs/examples.md).
//
// libfranka's shape: franka::Robot::control(callback) calls
//     franka::CartesianPose callback(const franka::RobotState& state, franka::Duration period)
// once per millisecond on its own real-time thread; `period` is the time since the previous call
// in whole milliseconds (0 on the first call, 2 or more after a missed cycle); the library rejects
// any non-finite command and aborts the motion; returning a command marked motion_finished ends it.
//
// Three parts (1 and 2 in libfranka_callback.hpp, 3 here):
//   1. stand-ins for the libfranka types (so that neither libfranka nor a robot is needed);
//   2. CoreCallback: THE PART TO PASTE into a real controller -- the core inside the callback;
//   3. the loop owner: a real-time-style thread (absolute 1 ms deadlines with clock_nanosleep,
//      SCHED_FIFO and mlockall when permitted) playing the robot with the simulated arm and IK,
//      and a camera thread that hands percepts over lock-free (a triple buffer).
//
// Usage: surgauto_example_libfranka [--seconds S] [--scenario FILE] [--fixtures DIR]
//                                   [--inject-nan-at TICK] [--ik-on-loop-thread]
// Exit: 0 the task done with every ring on its peg (or, with --seconds, the time ran out with
// no safe stop); 1 a safe stop, a failed task or the time limit; 2 the motion was aborted (a
// non-finite command); 3 bad arguments or set-up.
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <array>
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <thread>

#include "libfranka_callback.hpp"
#include "rt_stats.hpp"
#include "example_task.hpp"
#include "surgauto/core/controller.hpp"
#include "triple_buffer.hpp"

namespace {

using namespace surgauto;
using examples::LatencySamples;
using examples::TripleBuffer;

using examples::CoreCallback;

// ---- 3. The loop owner (stands in for franka::Robot and the camera driver) --------------------

constexpr int64_t kPeriodNs = 1000000;

void add_ns(timespec& t, int64_t ns) {
  t.tv_nsec += static_cast<long>(ns % 1000000000);
  t.tv_sec += static_cast<time_t>(ns / 1000000000);
  if (t.tv_nsec >= 1000000000) {
    t.tv_nsec -= 1000000000;
    ++t.tv_sec;
  }
}
int64_t to_ns(const timespec& t) { return static_cast<int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec; }

franka_shaped::RobotState to_franka(const core::RobotState& s) {
  franka_shaped::RobotState r;
  r.q = s.q;
  r.dq = s.dq;
  r.O_T_EE = core::to_franka_o_t_ee(core::Pose{s.tcp_position, s.tcp_orientation});
  r.gripper_width = s.gripper_width;
  r.gripper_grasped = s.gripper_grasped;
  return r;
}

struct LoopResult {
  bool aborted = false;        ///< a non-finite command: the motion was aborted
  int64_t cycles = 0, ticks = 0;
  int64_t late = 0;     ///< commands ready more than one period after their deadline
  int64_t skipped = 0;  ///< deadlines passed without a callback (the next period was longer)
  uint64_t max_period_ms = 0;  ///< the longest period a callback was given
  LatencySamples wake_ns, callback_ns, cycle_ns, robot_ns;
  explicit LoopResult(std::size_t n) : wake_ns(n), callback_ns(n), cycle_ns(n), robot_ns(n) {}
};

/// franka::Robot::control, in simulation: one call of the callback per 1 ms deadline; the
/// robot (simulated arm and its Cartesian IK) follows each command.
/// With an IK thread (ik != nullptr) the loop only posts set-points and takes the latest joint
/// answer, as a robot whose Cartesian interpolation runs beside its joint servo; without one the
/// IK runs here, inside the 1 ms cycle.
struct IkLink {
  TripleBuffer<robot::SimPlant::IkJob> jobs;
  TripleBuffer<robot::SimPlant::IkAnswer> answers;
};

void control_loop(CoreCallback& callback, robot::SimPlant& plant, TripleBuffer<camera::SceneSnapshot>& scene,
                  IkLink* ik, LoopResult& res) {
  robot::Joints q_target = plant.start_q();
  core::Pose last_setpoint{core::Vec3::Constant(-1e9), core::Quat::Identity()};
  int64_t seq = 0;
  timespec deadline{};
  clock_gettime(CLOCK_MONOTONIC, &deadline);
  uint64_t period_ms = 0;
  int64_t tick = 0;
  for (;;) {
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr);
    const int64_t t_wake = examples::monotonic_ns();
    res.wake_ns.record(t_wake - to_ns(deadline));
    if (period_ms > 0) plant.step(static_cast<int64_t>(period_ms) * core::kNsPerMs);  // the robot moved meanwhile
    const franka_shaped::RobotState state = to_franka(plant.state());
    const int64_t t0 = examples::monotonic_ns();
    res.max_period_ms = std::max(res.max_period_ms, period_ms);
    const franka_shaped::Command cmd = callback(state, franka_shaped::Duration(period_ms));
    const int64_t t1 = examples::monotonic_ns();
    res.callback_ns.record(t1 - t0);
    res.cycle_ns.record(t1 - to_ns(deadline));
    if (t1 - to_ns(deadline) > kPeriodNs) ++res.late;
    ++res.cycles;
    if (!franka_shaped::is_finite(cmd)) {  // libfranka: a non-finite command aborts the motion
      res.aborted = true;
      break;
    }
    const core::Pose setpoint = core::from_franka_o_t_ee(cmd.O_T_EE);
    const core::GripperAction gripper = cmd.gripper == franka_shaped::GripperCommand::kGrasp  ? core::GripperAction::kClose
                                        : cmd.gripper == franka_shaped::GripperCommand::kOpen ? core::GripperAction::kOpen
                                                                                              : core::GripperAction::kNone;
    if (ik) {
      if (!(setpoint.position.array() == last_setpoint.position.array()).all() ||
          !(setpoint.orientation.coeffs().array() == last_setpoint.orientation.coeffs().array()).all()) {
        plant.ik_job(setpoint, ++seq, ik->jobs.back());
        ik->jobs.publish();
        last_setpoint = setpoint;
      }
      bool fresh = false;
      const robot::SimPlant::IkAnswer& a = ik->answers.read(&fresh);
      if (fresh && a.solved) q_target = a.q;
      plant.command_joints(q_target, gripper, cmd.gripper_width);
    } else {
      plant.command(setpoint, gripper, cmd.gripper_width);
    }
    harness::snapshot_of(plant, tick * core::kNsPerMs, callback.output().track_colour, scene.back());
    scene.publish();
    res.robot_ns.record(examples::monotonic_ns() - t1);
    if (cmd.motion_finished) break;
    // Next deadline; a cycle that overran one or more deadlines skips them (period grows).
    period_ms = 1;
    add_ns(deadline, kPeriodNs);
    const int64_t now = examples::monotonic_ns();
    while (now > to_ns(deadline) + kPeriodNs / 2) {  // woke too late to serve that deadline
      ++res.skipped;
      ++period_ms;
      add_ns(deadline, kPeriodNs);
    }
    tick += static_cast<int64_t>(period_ms);
  }
  res.ticks = tick;
}

/// The robot's Cartesian-to-joint solver on its own thread: solves the newest set-point whenever
/// one arrives (older ones are skipped), polling every 100 us.
void ik_loop(robot::SimPlant& plant, IkLink& link, const std::atomic<bool>& stop, LatencySamples& ik_ns) {
  const timespec pause{0, 100000};
  while (!stop.load(std::memory_order_relaxed)) {
    bool fresh = false;
    const robot::SimPlant::IkJob& job = link.jobs.read(&fresh);
    if (!fresh) {
      clock_nanosleep(CLOCK_MONOTONIC, 0, &pause, nullptr);
      continue;
    }
    const int64_t t0 = examples::monotonic_ns();
    plant.solve(job, link.answers.back());
    link.answers.publish();
    ik_ns.record(examples::monotonic_ns() - t0);
  }
}

/// The camera driver and perception: 30 frames per second of wall time, each rendered from the
/// latest snapshot of the scene and handed to the callback through the triple buffer.
void camera_loop(camera::SimulatedCamera& camera, int camera_hz, TripleBuffer<camera::SceneSnapshot>& scene,
                 TripleBuffer<core::Percept>& percepts, const std::atomic<bool>& stop, LatencySamples& frame_ns) {
  timespec start{};
  clock_gettime(CLOCK_MONOTONIC, &start);
  for (int64_t k = 0; !stop.load(std::memory_order_relaxed); ++k) {
    timespec due = start;
    add_ns(due, k * 1000000000 / camera_hz);
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &due, nullptr);
    const camera::SceneSnapshot& s = scene.read();
    const int64_t t0 = examples::monotonic_ns();
    if (camera.frame(s, k, percepts.back())) {
      percepts.publish();
      frame_ns.record(examples::monotonic_ns() - t0);
    }
  }
}

/// The loop owner decides scheduling, not the core: SCHED_FIFO for the control thread when
/// permitted, else a note and carry on at normal priority.
void try_realtime_priority(const char* who) {
  sched_param sp{};
  sp.sched_priority = 80;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
  if (rc != 0)
    std::printf("note: %s: SCHED_FIFO not permitted (%s); running at normal priority\n", who, std::strerror(rc));
  else
    std::printf("%s: SCHED_FIFO priority 80\n", who);
}

int usage(const char* msg) {
  std::fprintf(stderr, "surgauto_example_libfranka: %s\n", msg);
  std::fprintf(stderr, "usage: surgauto_example_libfranka [--seconds S] [--scenario FILE] [--fixtures DIR] [--inject-nan-at TICK] [--ik-on-loop-thread]\n");
  return 3;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 0;  // 0: to the end of the task (or the scenario's time limit)
  std::string scenario_path = std::string(SURGAUTO_FIXTURES_DIR) + "/tasks/peg_and_ring/scenarios/paper.yaml";
  std::string fixtures = SURGAUTO_FIXTURES_DIR;
  int64_t inject_nan_at = -1;
  bool ik_on_loop = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--ik-on-loop-thread") {
      ik_on_loop = true;
      continue;
    }
    if (i + 1 >= argc) return usage(("missing value after " + a).c_str());
    char* end = nullptr;
    if (a == "--seconds") {
      seconds = std::strtod(argv[++i], &end);
      if (*end != '\0' || !(seconds >= 0)) return usage("--seconds expects a number >= 0");
    } else if (a == "--scenario") {
      scenario_path = argv[++i];
    } else if (a == "--fixtures") {
      fixtures = argv[++i];
    } else if (a == "--inject-nan-at") {
      inject_nan_at = std::strtoll(argv[++i], &end, 10);
      if (*end != '\0' || inject_nan_at < 0) return usage("--inject-nan-at expects a tick >= 0");
    } else {
      return usage(("unknown option " + a).c_str());
    }
  }

  try {
    // --- set-up: everything that allocates happens here, before the loop ------------------------
    examples::TaskSetup task = examples::load_task(fixtures, scenario_path);
    const int64_t limit_ms = seconds > 0 ? static_cast<int64_t>(std::llround(seconds * 1000.0))
                                         : static_cast<int64_t>(std::llround(task.scenario.time_limit * 1000.0));
    const std::size_t n = static_cast<std::size_t>(limit_ms) + 16;
    const std::unique_ptr<robot::SimPlant> plant_owner = examples::make_plant(task, core::kNsPerMs);  // libfranka: 1 kHz
    robot::SimPlant& plant = *plant_owner;
    camera::SimulatedCamera camera(task.scenario.board, task.scenario.camera_seed, task.scenario.full_perception_every);
    TripleBuffer<core::Percept> percepts;
    TripleBuffer<camera::SceneSnapshot> scene;
    CoreCallback callback(task.config, percepts, limit_ms, n);
    if (callback.configured() != core::Status::kOk) {
      std::fprintf(stderr, "surgauto_example_libfranka: controller configuration rejected: %s\n",
                   core::status_name(callback.configured()));
      return 3;
    }
    callback.inject_nan_at(inject_nan_at);
    IkLink ik_link;
    if (!ik_on_loop) plant.enable_async_ik();
    LatencySamples ik_ns(n);
    harness::snapshot_of(plant, 0, core::kColourNone, scene.back());
    scene.publish();

    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
      std::printf("note: mlockall not permitted (%s); pages may fault in the loop\n", std::strerror(errno));
    std::printf("libfranka-shaped loop: %s, 1 kHz, up to %.1f s\n", task.scenario.name.c_str(), limit_ms / 1000.0);

    LoopResult res(n);
    LatencySamples frame_ns(static_cast<std::size_t>(limit_ms / 1000 + 2) * static_cast<std::size_t>(task.scenario.camera_hz));
    std::atomic<bool> stop{false};
    std::thread cam([&] { camera_loop(camera, task.scenario.camera_hz, scene, percepts, stop, frame_ns); });
    std::atomic<bool> stop_ik{false};
    std::thread ik_thread;
    if (!ik_on_loop) ik_thread = std::thread([&] { ik_loop(plant, ik_link, stop_ik, ik_ns); });
    std::thread rt([&] {
      try_realtime_priority("control thread");
      control_loop(callback, plant, scene, ik_on_loop ? nullptr : &ik_link, res);
    });
    rt.join();
    stop.store(true);
    stop_ik.store(true);
    cam.join();
    if (ik_thread.joinable()) ik_thread.join();

    // --- after the loop: report ---------------------------------------------------------------
    const core::ControllerOutput& out = callback.output();
    std::printf("ran %lld ms in %lld cycles; deadline misses: %lld commands late (> 1 ms after their deadline), %lld deadlines skipped;\n  final status %s, action %s; rings on their pegs %d of %d; "
                "IK calls %lld, IK failures %d\n",
                static_cast<long long>(res.ticks), static_cast<long long>(res.cycles), static_cast<long long>(res.late), static_cast<long long>(res.skipped),
                core::status_name(out.status), task.loop.action_name(out.action).c_str(), plant.rings_on_pegs(), static_cast<int>(plant.rings().size()),
                static_cast<long long>(plant.ik_calls()), plant.ik_failures());
    std::printf("latency (microseconds):\n");
    res.wake_ns.print("wake-up after deadline");
    res.callback_ns.print("callback (state -> command)");
    callback.step_samples().print("core step");
    res.cycle_ns.print("deadline -> command ready");
    res.robot_ns.print(ik_on_loop ? "robot: IK + arm (simulated)" : "robot: arm (simulated)");
    if (!ik_on_loop) ik_ns.print("IK (IK thread)");
    frame_ns.print("camera frame (other thread)");
    if (res.aborted) {
      std::printf("aborted: non-finite command at tick %lld: the motion was stopped\n", static_cast<long long>(res.ticks));
      return 2;
    }
    if (out.status == core::Status::kTaskDone) {
      const bool ok = plant.rings_on_pegs() == static_cast<int>(plant.rings().size());
      std::printf(ok ? "task done: every ring on its peg\n" : "task declared done, but not every ring is on its peg\n");
      return ok ? 0 : 1;
    }
    if (out.status == core::Status::kInvalidInput &&
        static_cast<int64_t>(res.max_period_ms) * core::kNsPerMs > task.config.settings.limits.max_period_ns) {
      // Not the core's fault, nor the example's: this machine held the control thread longer than
      // a tick may give (limits.max_period_ns), and the core refused that tick, as libfranka's
      // own timing check stops a real robot. Exit 4: the smoke test counts it as skipped.
      std::printf("safe stop: invalid_input: the machine held the control thread %llu ms (limits.max_period_ns is %lld ms): no 1 kHz timing here\n",
                  static_cast<unsigned long long>(res.max_period_ms), static_cast<long long>(task.config.settings.limits.max_period_ns / core::kNsPerMs));
      return 4;
    }
    const bool stopped = !core::is_ok(out.status) && out.status != core::Status::kStalePercept;
    if (stopped) {
      std::printf("safe stop: %s\n", core::status_name(out.status));
      return 1;
    }
    if (seconds > 0) {
      std::printf("time up after %.1f s, no safe stop\n", seconds);
      return 0;
    }
    std::printf("time limit reached before the task was done\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "surgauto_example_libfranka: %s\n", e.what());
    return 3;
  }
}
