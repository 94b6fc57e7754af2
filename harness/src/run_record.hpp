#pragma once
// What a closed-loop run records of the controller each tick it runs: the session's tick and
// output line, the timeline of actions (with the rule that chose each), the segments the pictures
// draw, drops and regrasps, and when each ring's grasp began (its transfer's start).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "simulation.hpp"

namespace surgauto::harness {

/// When the current transfer of each task ring began: its first MoveAndGrasp start in the
/// stage it was taken in (-1: none yet).
struct GraspClock {
  std::array<int64_t, core::kMaxRings> start;
  std::array<int, core::kMaxRings> stage;
  GraspClock() {
    start.fill(-1);
    stage.fill(-1);
  }
};

class RunRecorder {
 public:
  /// session and outputs may be null (not recorded); res receives the timeline, segments, drops,
  /// regrasps and ticks.
  RunRecorder(const LoopSetup& setup, const core::RuleTable& rules, RunResult& res, session::Session* session,
              std::vector<std::string>* outputs);

  /// The tick at t that ran the controller on `in` and gave `out` (percept_index: the session's
  /// index of in.percept, -1 for none; stage and goal: the controller's).
  void tick(int64_t t, int64_t period, const core::ControllerInput& in, const core::ControllerOutput& out, int32_t percept_index,
            int32_t stage, const core::Vec3& goal);

  /// When the current action (or its ring) began.
  int64_t action_start() const noexcept { return action_start_; }
  const GraspClock& grasps() const noexcept { return clock_; }

 private:
  const LoopSetup& setup_;
  const core::RuleTable& rules_;
  RunResult& res_;
  session::Session* session_;
  std::vector<std::string>* outputs_;
  core::ActionId prev_action_;
  int prev_ring_ = -2;
  int64_t action_start_ = 0;
  GraspClock clock_;
  std::array<int, core::kMaxRings> grasps_{};  ///< grasps of each ring in its current stage
};

}  // namespace surgauto::harness
