#include "surgauto/camera/camera_stage.hpp"

#include <algorithm>

namespace surgauto::camera {

CameraStage::CameraStage(const scene::Board& board, PerceptionParams params, int full_every)
    : perceiver_(board, params), full_every_(std::max(1, full_every)) {}

const core::Percept& CameraStage::calibrate(const Frame& frame, const GripperPose* gripper) {
  scene_ = perceiver_.calibrate(frame, nullptr, gripper);
  percept_ = scene_;
  full_requested_ = false;
  last_full_ = true;
  frames_ = 1;
  return percept_;
}

const core::Percept& CameraStage::step(const Frame& frame, const GripperPose* gripper, int32_t held_colour,
                                       const std::function<const Frame&()>& full_frame) {
  last_full_ = full_due();
  full_requested_ = false;
  ++frames_;
  auto full_source = [&]() -> const Frame& { return full_frame ? full_frame() : frame; };
  // Until every peg is calibrated (one may have been hidden at the start), a full perception also
  // calibrates the pegs it sees.
  if (last_full_)
    scene_ = perceiver_.calibration_complete() ? perceiver_.perceive(full_source(), gripper)
                                               : perceiver_.calibrate(full_source(), nullptr, gripper);
  auto compose = [&] {
    percept_ = scene_;
    percept_.time_ns = frame.time_ns;
    percept_.missing &= ~static_cast<uint32_t>(core::kPerceptTrackingLost);
    percept_.tracked_colour = core::kColourNone;
    percept_.tracking_valid = false;
    percept_.tracking_distance_px = 0.0;
    if (held_colour >= 0 && gripper) perceiver_.track_into(percept_, frame, *gripper, held_colour);
  };
  compose();
  const bool tracking = held_colour >= 0 && percept_.tracking_valid;
  if (was_tracking_ && held_colour >= 0 && !tracking && !last_full_) {
    // The held ring was just lost: find where it went on this very frame.
    scene_ = perceiver_.perceive(full_source(), gripper);
    last_full_ = true;
    compose();
  }
  was_tracking_ = tracking;
  return percept_;
}

}  // namespace surgauto::camera
