#pragma once
// The camera stage of a closed loop: full point-cloud perception on every full_every-th frame (and
// on the frame where tracking of the held ring is lost, so that the fallen ring is found at once),
// colour tracking of the held ring on every frame. Rings and pegs between full perceptions are the
// latest ones (Percept::scene_time_ns says how old). At 30 Hz with full_every = 5 this costs about
// 1 ms per frame on average here (docs/camera.md, Benchmarks).
#include <cstdint>
#include <functional>

#include "surgauto/camera/perceiver.hpp"

namespace surgauto::camera {

class CameraStage {
 public:
  CameraStage(const scene::Board& board, PerceptionParams params = {}, int full_every = 5);

  /// Calibrates the pegs on a frame of the board (the start of the task) and perceives it.
  const core::Percept& calibrate(const Frame& frame, const GripperPose* gripper = nullptr);

  /// One frame. gripper: the gripper's pose (self-filter; its TCP for tracking), or null.
  /// held_colour: colour id of the ring in the gripper, or core::kColourNone. full_frame, when
  /// given, supplies the frame full perception reads whenever one runs (for a `frame` that holds
  /// only the tracking window: a simulated camera renders only what is read); without it full
  /// perception reads `frame`.
  const core::Percept& step(const Frame& frame, const GripperPose* gripper, int32_t held_colour,
                            const std::function<const Frame&()>& full_frame = nullptr);
  /// A frame nobody reads (no full perception due, nothing to track): the schedule moves on.
  void skip() noexcept { ++frames_; }
  /// Whether the schedule (or a request) runs the full perception on the next step().
  bool full_due() const noexcept { return full_requested_ || frames_ % full_every_ == 0; }

  /// The next step() runs the full perception whatever the schedule.
  void request_full() noexcept { full_requested_ = true; }

  const core::Percept& percept() const noexcept { return percept_; }
  const Perceiver& perceiver() const noexcept { return perceiver_; }
  /// Whether the last step() ran the full perception.
  bool last_was_full() const noexcept { return last_full_; }

 private:
  Perceiver perceiver_;
  int full_every_;
  int64_t frames_ = 0;
  bool full_requested_ = true;
  bool last_full_ = false;
  bool was_tracking_ = false;
  core::Percept scene_{};
  core::Percept percept_{};
};

}  // namespace surgauto::camera
