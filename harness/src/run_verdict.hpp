#pragma once
// The simulator's verdict of a closed-loop run, read from the plant's state alone (never the
// controller's models): rings threaded on their pegs and when (transfer times), the pegs each ring
// was on in turn (a task of stages), the physics world's contacts of the arm and gripper, clearance
// to each peg, and at the end success and the one-line reason.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "run_record.hpp"
#include "scenario.hpp"
#include "simulation.hpp"
#include "surgauto/robot/collision_world.hpp"
#include "surgauto/robot/robot_model.hpp"
#include "surgauto/robot/sim_plant.hpp"

namespace surgauto::sim {
class PhysicsArm;
}

namespace surgauto::harness {

/// A robot geom pressing the table harder than this is a collision (a fingertip touching it at a
/// grasp, lighter, is reported with its force, not counted), N.
inline constexpr double kTableContactLimit_n = 5.0;

/// Per-peg clearance (the report's "smallest arm-to-peg distance"): one collision world per peg,
/// the table far away and every self pair skipped, so only the arm against that peg counts. Each
/// world is given a board of its one peg (CollisionWorld::set_board reads only the pegs and the
/// table height), not a copy of the whole board.
class PegClearance {
 public:
  PegClearance(const robot::RobotModel& model, const scene::Board& board);
  /// Lowers out[colour] to the arm's distance to each peg of that colour at q.
  void update(const robot::Joints& q, double finger, std::array<double, core::kMaxPegs>& out) const;

 private:
  std::vector<std::unique_ptr<robot::CollisionWorld>> worlds_;
  std::vector<int> colours_;
};

class RunVerdict {
 public:
  /// Before the first tick: where the rings begin, res's counters and clearances (rings,
  /// transfer_times, min_clearance, peg_clearance). sc, task and res outlive the verdict.
  /// Throws std::logic_error when the plant's world is not the physics world.
  RunVerdict(const Scenario& sc, const core::TaskSettings& task, const robot::SimPlant& plant, RunResult& res);

  /// After the plant stepped the tick [t, t + period): rings newly threaded (transfer times from
  /// `grasps`), stage visits, the physics world's contacts and the clearance to each peg.
  /// target_colour: the colour of the ring the controller works on (-1: none); the robot touching
  /// it is not a collision.
  void after_tick(const robot::SimPlant& plant, int64_t t, int64_t period, const GraspClock& grasps, int target_colour);

  /// The run ended with `final_status` during `action`: rings placed and where they are, the
  /// session's verdict (when session is given), success and the reason (one a stop gave is kept).
  void finish(const robot::SimPlant& plant, core::Status final_status, const std::string& action, session::Session* session);

 private:
  void note_visits(const robot::SimPlant& plant, int64_t t, const GraspClock& grasps);
  /// The physics world's verdict: MuJoCo's contacts of a robot geom with a peg, with a ring other
  /// than the held one and the one worked on (or one of those still touched since, without a
  /// break), or with the table beyond kTableContactLimit_n.
  void physics_contacts(const robot::SimPlant& plant, int64_t t, int target_colour);
  /// A task of stages: the first ring that was never on its peg of some stage, in turn ("" : none).
  std::string stage_missed(const robot::SimPlant& plant) const;

  const Scenario& sc_;
  const core::TaskSettings& task_;
  RunResult& res_;
  const PegClearance clearance_;
  const std::vector<int> peg_slot_;       ///< scene::peg_slots of the board
  std::vector<std::vector<int>> visits_;  ///< per plant ring: the peg slots it was threaded on, in order
  std::vector<bool> placed_;              ///< per plant ring: on its own peg after the last tick
  const sim::PhysicsArm* physics_ = nullptr;  ///< the plant's physics world (the constructor refuses any other)
  /// Per plant ring: the robot has been touching it without a break since it was held or worked
  /// on (the fingers letting it go, or leaving it as the next action begins): not a collision.
  std::vector<bool> handled_;
};

}  // namespace surgauto::harness
