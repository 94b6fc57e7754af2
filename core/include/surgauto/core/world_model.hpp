#pragma once
// The controller's picture of the board, fused from the percepts: where each ring was last seen
// (centre, grasp point, when), whether it sits on its own peg, the pegs calibrated once (the paper
// calibrates them at the start and keeps them), the placing order when it comes from perception,
// and whether the camera still tracks the ring in the gripper.
// ingest() is real-time safe: no allocation, no I/O, no throw.
#include <array>
#include <cstdint>

#include "surgauto/core/controller_config.hpp"
#include "surgauto/core/obstacle_field.hpp"
#include "surgauto/core/percept.hpp"
#include "surgauto/core/status.hpp"

namespace surgauto::core {

class WorldModel {
 public:
  /// Set-up: the settings and the rules' actions (their obstacle radii) are kept by reference.
  void configure(const ControllerSettings& settings, const RuleTable& rules) noexcept;
  void reset() noexcept;

  /// Takes a percept in when it is new (its time differs from the last one's). kInvalidInput for
  /// a percept from the future (time > now) or with non-finite numbers; kOk otherwise.
  /// target_ring: the ring the controller works on (its colour is the one tracking must report).
  Status ingest(const Percept& percept, int64_t now_ns, int8_t target_ring) noexcept;
  /// The controller released the ring centred over its peg (a fresh percept showed it): on its
  /// peg until the next percept of it says otherwise. Real-time safe.
  void assume_on_peg(int ring) noexcept {
    if (ring >= 0 && ring < kMaxRings) ring_on_peg_[static_cast<std::size_t>(ring)] = assumed_[static_cast<std::size_t>(ring)] = true;
  }
  /// Every ring's place rests on a percept of it, none on assume_on_peg() alone.
  bool placements_seen() const noexcept {
    for (bool a : assumed_)
      if (a) return false;
    return true;
  }
  /// True once, on the ingest() that calibrated the pegs.
  bool pegs_calibrated_now() const noexcept { return calibrated_now_; }
  /// The latest percept is at most max_percept_age_ns old.
  bool fresh(int64_t now_ns) const noexcept;
  /// The pegs of the task as obstacles (radius by action: grasp / carry). Call once calibrated.
  Status peg_obstacles(ObstacleField& field) const noexcept;

  bool pegs_calibrated() const noexcept { return pegs_calibrated_; }
  /// The top of ring `ring`'s peg in the current stage.
  const Vec3& peg_top(int ring) const noexcept { return peg_top_[static_cast<std::size_t>(ring)]; }
  /// Every peg of the task (of any stage), each once: stage 0's in ring order, then the later
  /// stages' new ones. The obstacles, and what a move must clear.
  int32_t place_count() const noexcept { return place_count_; }
  const Vec3& place_top(int j) const noexcept { return place_top_[static_cast<std::size_t>(j)]; }
  /// The stage (0 .. task.stage_count - 1): latched, it only advances.
  int32_t stage() const noexcept { return stage_; }
  bool final_stage() const noexcept { return s_ == nullptr || stage_ >= s_->task.stage_count - 1; }
  /// Every ring of the task on its peg of the current stage.
  bool all_on_peg() const noexcept {
    if (s_ == nullptr) return false;
    for (int i = 0; i < s_->task.ring_count; ++i)
      if (!ring_on_peg_[static_cast<std::size_t>(i)]) return false;
    return true;
  }
  /// The next stage: each ring's peg becomes its peg of that stage, and whether a ring is on it is
  /// judged again from where the ring was last seen. Nothing once in the final stage. Real-time safe.
  void advance_stage() noexcept;
  bool ring_seen(int ring) const noexcept { return ring >= 0 && ring_seen_[static_cast<std::size_t>(ring)]; }
  const Vec3& ring_centre(int ring) const noexcept { return ring_centre_[static_cast<std::size_t>(ring)]; }
  const Vec3& ring_grasp(int ring) const noexcept { return ring_grasp_[static_cast<std::size_t>(ring)]; }
  /// Time of the frame the ring was last perceived in (Percept::scene_time_ns), ns.
  int64_t ring_time(int ring) const noexcept { return ring_time_[static_cast<std::size_t>(ring)]; }
  /// The ring's latest data came from a sighting of it whole (RingPercept::partial unset).
  bool ring_seen_whole(int ring) const noexcept { return ring_whole_[static_cast<std::size_t>(ring)]; }
  bool ring_on_peg(int ring) const noexcept { return ring_on_peg_[static_cast<std::size_t>(ring)]; }
  /// Horizontal offset of the ring's centre from its peg's axis, m (valid once calibrated and seen).
  Vec3 ring_peg_offset(int ring) const noexcept;
  /// Whether a ring centred there is on its own peg (within its major radius of the axis, below the top).
  bool on_its_peg(int ring, const Vec3& centre) const noexcept;
  /// The grasp candidates perception offered for the ring (in its order), from the latest percept.
  int32_t candidate_count(int ring) const noexcept { return candidate_count_[static_cast<std::size_t>(ring)]; }
  const GraspCandidate& candidate(int ring, int k) const noexcept {
    return candidates_[static_cast<std::size_t>(ring)][static_cast<std::size_t>(k)];
  }
  bool sequence_known() const noexcept { return sequence_known_; }
  const std::array<int8_t, kMaxRings>& sequence() const noexcept { return sequence_; }
  bool tracking_valid() const noexcept { return tracking_valid_; }
  bool have_percept() const noexcept { return have_percept_; }
  int64_t percept_time() const noexcept { return percept_time_; }

 private:
  const ControllerSettings* s_ = nullptr;
  const RuleTable* actions_ = nullptr;
  bool have_percept_ = false;
  int64_t percept_time_ = 0;
  bool pegs_calibrated_ = false, calibrated_now_ = false;
  bool sequence_known_ = false;
  std::array<int8_t, kMaxRings> sequence_{};
  std::array<Vec3, kMaxRings> peg_top_{};
  std::array<Vec3, kMaxPegs> slot_top_{};  ///< calibrated top of each peg slot (percept order, by colour)
  std::array<Vec3, kMaxPegs> place_top_{};
  int32_t place_count_ = 0;
  int32_t stage_ = 0;
  std::array<Vec3, kMaxRings> ring_centre_{};
  std::array<Vec3, kMaxRings> ring_grasp_{};
  std::array<std::array<GraspCandidate, kMaxGraspCandidates>, kMaxRings> candidates_{};
  std::array<int32_t, kMaxRings> candidate_count_{};
  std::array<bool, kMaxRings> ring_seen_{};
  std::array<int64_t, kMaxRings> ring_time_{};
  std::array<bool, kMaxRings> ring_whole_{};
  std::array<bool, kMaxRings> ring_on_peg_{};
  // A ring on its peg seen off it once: where and when (scene time), until a second percept agrees.
  std::array<bool, kMaxRings> leaving_{};
  std::array<Vec3, kMaxRings> leaving_centre_{};
  std::array<int64_t, kMaxRings> leaving_time_{};
  std::array<bool, kMaxRings> assumed_{};  ///< on its peg by the release, not seen there yet
  bool tracking_valid_ = false;
};

}  // namespace surgauto::core
