#pragma once
// The scenario's faults as events in the closed loop: camera frames lost or late, control cycles
// missed, and the physical ones (a carried ring dropped, a ring moved while the arm approaches it,
// a grasp that closes on nothing), each applied to the plant when it is due.
#include <cstdint>
#include <vector>

#include "scenario.hpp"
#include "simulation.hpp"
#include "surgauto/core/controller.hpp"
#include "surgauto/robot/sim_plant.hpp"

namespace surgauto::harness {

class FaultInjector {
 public:
  /// faults and config outlive the injector.
  FaultInjector(const std::vector<Fault>& faults, const core::ControllerConfig& config);

  /// The camera's faults for a frame taken at t: lost, or delivered delay_ns late.
  struct FrameFault {
    bool dropped = false;
    int64_t delay_ns = 0;
  };
  FrameFault frame_fault(int64_t t) const noexcept;
  /// Whether the controller misses control cycle `cycle` (at t).
  bool cycle_missed(int64_t t, int64_t cycle) const noexcept;

  /// The physical faults due in the tick [t, t + period) given the controller's last output and
  /// when its action began: applied to the plant, counted and marked in `res` (faults_applied,
  /// goal_changes, fault_marks).
  void apply(int64_t t, int64_t period, int64_t action_start, const core::ControllerOutput& out, robot::SimPlant& plant,
             RunResult& res);

 private:
  const std::vector<Fault>& faults_;
  const core::ControllerConfig& config_;
  double grasp_duration_ = 0, carry_duration_ = 0;  ///< s: the mean grasp and carry gestures
  std::vector<int> left_;  ///< how many times each fault may still happen
  /// A missed grasp lifts the tool by kMissLift_m (a calibration slip from the descent's start),
  /// mended once the next grasp's approach or a place begins (at most kMissHold_ns); -1: no miss.
  int64_t miss_since_ = -1;
  double miss_offset_ = 0;  ///< m: the calibration slip now (mended gradually, kMendSpeed)
  bool mending_ = false;
};

}  // namespace surgauto::harness
