#pragma once
// The closed loop of one run (run_scenario): set up the controller, the plant, the camera, the
// faults, the record and the verdict, then tick by tick
//   camera -> controller step -> record -> faults -> robot -> verdict
// until the task is done, a stop, or the time limit.
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "camera_feed.hpp"
#include "fault_injector.hpp"
#include "run_record.hpp"
#include "run_verdict.hpp"
#include "scenario.hpp"
#include "simulation.hpp"
#include "surgauto/core/controller.hpp"
#include "surgauto/robot/kinematics.hpp"
#include "surgauto/robot/sim_plant.hpp"

namespace surgauto::sim {
class PhysicsArm;
}

namespace surgauto::harness {

class SimLoop {
 public:
  /// Set-up: throws io::InputError naming the scenario when its goals or the controller's
  /// configuration are refused. setup, opt, session and outputs outlive the loop (session and
  /// outputs may be null).
  SimLoop(const LoopSetup& setup, const Scenario& scenario, const RunOptions& opt, session::Session* session,
          std::vector<std::string>* outputs);
  SimLoop(const SimLoop&) = delete;
  SimLoop& operator=(const SimLoop&) = delete;

  /// Runs to the end. Call it once: the result is moved out.
  RunResult run();

 private:
  using Clock = std::chrono::steady_clock;
  /// What the robot part hands the timing: when the command was sent.
  struct ArmTick {
    Clock::time_point commanded;
  };
  bool cancelled(int64_t cycle) const;
  void trace_rings(int64_t t) const;
  /// The static world of opt.world_trace (the robot's shapes, the pegs, the table, the camera).
  void trace_world_setup();
  /// One sample of opt.world_trace at t: each shape's pose from the measured joints and fingers, the rings.
  void trace_world(int64_t t);
  void step_controller();
  /// After the tick is recorded: true when the run ends here (task done, no fresh percept for
  /// 2 s, a safe stop: res_.reason says why).
  bool stopped(int64_t t);
  /// The set-point to the arm (none on a missed cycle) and the arm one period on; false when the
  /// arm has not followed for 300 ticks (res_.reason says why).
  bool step_robot(int64_t t, bool missed, ArmTick& arm);
  void progress(int64_t t) const;
  void finish();

  const Clock::time_point wall0_;
  const LoopSetup& setup_;
  const RunOptions& opt_;
  session::Session* session_;
  RunResult res_;
  const core::ControllerSettings settings_;
  /// The run's copy of the scenario, its rings' targets the task's (apply_task_goals): the
  /// simulator judges by them.
  Scenario sc_;
  const core::ControllerConfig cfg_;
  const int64_t period_;
  core::Controller controller_;
  FaultInjector faults_;
  RunRecorder record_;
  std::vector<robot::LinkPair> skip_;
  std::unique_ptr<robot::SimPlant> plant_;
  const sim::PhysicsArm* physics_ = nullptr;  ///< the plant's physics world
  std::unique_ptr<CameraFeed> camera_;
  std::unique_ptr<RunVerdict> verdict_;
  std::unique_ptr<robot::Kinematics> trace_kin_;  ///< the world trace's forward kinematics (only with opt.world_trace)
  core::ControllerInput in_;
  core::ControllerOutput out_;
  int64_t pending_period_ = 0;  ///< time since the controller last ran (missed cycles)
  int64_t stale_since_ = -1;
  bool first_ = true;
};

}  // namespace surgauto::harness
