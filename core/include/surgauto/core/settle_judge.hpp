#pragma once
// The settle judge: at the release point, is the held ring centred over its peg? It reads the
// fresh percepts taken after the arm settled and answers wait, correct (by how much) or release
// (settled, or given up on: the timeout, the corrections used up, an error no slip makes).
//
// Guarantees: a correction rests on two fresh percepts that agree within kAgreement and is
// smaller than placement.max_correction; at most placement.max_corrections are asked for; the
// judge answers release at the latest placement.settle_timeout_ns after start().
// Real-time safe: no allocation, no I/O, no throw.
#include <cstdint>

#include "surgauto/core/controller_config.hpp"
#include "surgauto/core/types.hpp"
#include "surgauto/core/world_model.hpp"

namespace surgauto::core {

/// What the judge answers on a tick.
enum class SettleAnswer : int8_t {
  kWait = 0,     ///< no fresh percept to judge by yet
  kCorrect = 1,  ///< move by correction() and judge again
  kSettled = 2,  ///< release: a fresh percept (or the corrections' end, or disagreeing percepts) says so
  kTimeout = 3,  ///< release: no fresh percepts settled it in time
};

class SettleJudge {
 public:
  /// The settings are kept by reference and must outlive the judge.
  void configure(const PlacementSettings& settings, double on_peg_radius) noexcept {
    p_ = &settings;
    on_peg_radius_ = on_peg_radius;
  }
  /// Arrived at the release point: no correction yet, no percept judged.
  void reset() noexcept;
  /// The arm arrived at the release point at now_ns (fresh percepts are those after settle_ns).
  void start(int64_t now_ns) noexcept;
  /// A correction's move arrived at now_ns: judge afresh from there (its percepts start over).
  void restart(int64_t now_ns) noexcept { start_ns_ = now_ns; }
  /// The answer at now_ns for `ring`, perceived at world.ring_time(ring).
  SettleAnswer judge(int64_t now_ns, const WorldModel& world, int ring) noexcept;
  /// After kCorrect: the move that centres the ring (minus the agreed error), m.
  const Vec3& correction() const noexcept { return correction_; }
  /// After kSettled or kTimeout: whether the ring was let go where it threads onto its peg (no
  /// fresh percept showed it further off the axis than a threaded ring can be).
  bool release_confirmed() const noexcept { return confirmed_; }
  int32_t corrections() const noexcept { return corrections_; }

  /// m: two fresh percepts agree on the error when this close.
  static constexpr double kAgreement = 0.003;
  /// Percepts that disagree: released as it is after this many.
  static constexpr int32_t kSamples = 3;

 private:
  const PlacementSettings* p_ = nullptr;
  double on_peg_radius_ = 0.0;
  int64_t start_ns_ = 0;
  int32_t corrections_ = 0;
  int32_t samples_ = 0;              ///< fresh percepts judged since the last correction
  int64_t sample_time_ = -1;         ///< scene time of the last one
  Vec3 sample_error_ = Vec3::Zero(); ///< its error (ring centre minus peg axis)
  Vec3 correction_ = Vec3::Zero();
  bool confirmed_ = false;
};

}  // namespace surgauto::core
