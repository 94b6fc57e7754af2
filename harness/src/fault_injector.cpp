// The scenario's faults in the closed loop (fault_injector.hpp).
#include "fault_injector.hpp"

#include <algorithm>
#include <cmath>

#include "ring_lookup.hpp"

namespace surgauto::harness {
namespace {
// The mean duration of the gesture of the first action that runs `motion` (0 when none has one).
double gesture_duration(const core::ControllerConfig& c, core::ActionMotion motion) {
  for (int a = 0; a < c.rules.action_count; ++a) {
    const core::ActionSpec& x = c.rules.actions[static_cast<std::size_t>(a)];
    if (x.motion == motion && x.gesture >= 0) return c.gestures[static_cast<std::size_t>(x.gesture)].mean_duration;
  }
  return 0.0;
}
// A missed grasp is the fingers closing off the tube, this far above it (the pads
// reach 3 cm above the tool centre point, the tips 5 mm below it: 4 cm clears the 6 mm tube).
constexpr double kMissLift_m = 0.04;
constexpr int64_t kMissHold_ns = 5 * core::kNsPerS;
constexpr double kMendSpeed_m_s = 0.02;
}  // namespace

FaultInjector::FaultInjector(const std::vector<Fault>& faults, const core::ControllerConfig& config)
    : faults_(faults),
      config_(config),
      grasp_duration_(gesture_duration(config, core::ActionMotion::kGrasp)),
      carry_duration_(gesture_duration(config, core::ActionMotion::kPlace)) {
  for (const auto& f : faults_) left_.push_back(f.count);
}

FaultInjector::FrameFault FaultInjector::frame_fault(int64_t t) const noexcept {
  FrameFault ff;
  const double ts = core::seconds(t);
  for (const auto& f : faults_) {
    if (f.kind == FaultKind::kDropFrames && ts >= f.from && ts < f.to) ff.dropped = true;
    if (f.kind == FaultKind::kLateFrames && ts >= f.from && ts < f.to) ff.delay_ns = f.delay_ms * core::kNsPerMs;
  }
  return ff;
}

bool FaultInjector::cycle_missed(int64_t t, int64_t cycle) const noexcept {
  bool missed = false;
  for (const auto& f : faults_)
    if (f.kind == FaultKind::kMissedCycles && core::seconds(t) >= f.from && core::seconds(t) < f.to && f.every > 0)
      missed = missed || (cycle % f.every) < f.length;
  return missed;
}

void FaultInjector::apply(int64_t t, int64_t period, int64_t action_start, const core::ControllerOutput& out, robot::SimPlant& plant,
                          RunResult& res) {
  const core::ActionMotion motion = core::motion_of(config_.rules, out.action);
  // The slip is mended once the hand has backed away from the missed ring: the next grasp's or a
  // place's motion begins (mended at the release, the tool would come down 4 cm toward the ring it
  // has just missed).
  const bool moved_on = (motion == core::ActionMotion::kGrasp && out.phase == core::MotionPhase::kDmp) ||
                        (motion != core::ActionMotion::kGrasp && motion != core::ActionMotion::kRelease);
  // Mended gradually (kMendSpeed): mended at once, the arm dropped 4 cm in a jerk and struck the
  // table with a pad when the next grasp began from the grasp height.
  if (miss_since_ >= 0 && (moved_on || t - miss_since_ > kMissHold_ns)) mending_ = true;
  if (mending_) {
    miss_offset_ = std::max(0.0, miss_offset_ - kMendSpeed_m_s * core::seconds(period));
    plant.set_tool_offset(Eigen::Vector3d(0.0, 0.0, miss_offset_));
    if (miss_offset_ <= 0.0) {
      mending_ = false;
      miss_since_ = -1;
    }
  }
  for (std::size_t fi = 0; fi < faults_.size(); ++fi) {
    const Fault& f = faults_[fi];
    if (left_[fi] <= 0) continue;
    const int target_colour = out.target_ring >= 0 ? config_.settings.task.ring_colour[static_cast<std::size_t>(out.target_ring)] : -1;
    const bool ring_ok = f.ring < 0 || f.ring == target_colour;
    const double since = core::seconds(t - action_start);
    const bool at_due = f.at >= 0 && t <= std::llround(f.at * 1e9) && std::llround(f.at * 1e9) < t + period;
    if (f.kind == FaultKind::kDropRing) {
      const bool carrying = motion == core::ActionMotion::kPlace && plant.held_ring() >= 0 && ring_ok;
      const bool due = f.at >= 0 ? at_due : (carrying && since >= f.carry_fraction * carry_duration_);
      if (due && carrying) {
        plant.drop_ring();
        --left_[fi];
        ++res.faults_applied;
        res.fault_marks.push_back({t, "ring dropped"});
      }
    } else if (f.kind == FaultKind::kMoveRing) {
      const bool approaching = motion == core::ActionMotion::kGrasp && ring_ok && out.target_ring >= 0 && out.phase == core::MotionPhase::kDmp;
      const bool due = f.at >= 0 ? at_due : (approaching && since >= f.approach_fraction * grasp_duration_);
      const int colour = f.ring >= 0 ? f.ring : target_colour;
      if (due && colour >= 0) {
        const int idx = plant_ring_of_colour(plant.rings(), colour);
        if (idx >= 0) {
          Eigen::Vector3d c = plant.rings()[static_cast<std::size_t>(idx)].centre;
          c.x() += f.by.x();
          c.y() += f.by.y();
          if (plant.move_ring(idx, c)) {
            --left_[fi];
            ++res.faults_applied;
            ++res.goal_changes;
            res.fault_marks.push_back({t, "ring moved"});
          }
        }
      }
    } else if (f.kind == FaultKind::kMissGrasp) {
      // The fingers close off the tube: the calibration slips as the descent begins, so the hand comes
      // down short of the tube and closes on air where the robot believes the tube is (a slip at the
      // close made the arm jump 4 cm up and 1.5 cm aside with its pads on the table: FLS regression
      // unchecked-candidate-after-a-miss, 24.7 N on the table).
      const bool descending = motion == core::ActionMotion::kGrasp && out.phase == core::MotionPhase::kDescend && miss_since_ < 0;
      if (descending && ring_ok && target_colour >= 0) {
        miss_offset_ = kMissLift_m;
        mending_ = false;
        plant.set_tool_offset(Eigen::Vector3d(0.0, 0.0, miss_offset_));
        miss_since_ = t;
        --left_[fi];
        ++res.faults_applied;
        res.fault_marks.push_back({t, "grasp missed"});
      }
    }
  }
}

}  // namespace surgauto::harness
