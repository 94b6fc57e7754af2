#pragma once
// What the camera saw in one frame, as the core consumes it: rings (colour, pose, grasp point),
// pegs (colour, top), whether the held ring is still tracked, the frame time, and flags that say
// what is missing. A plain value type of fixed size (std::array, Eigen fixed-size): header-only,
// no allocation, so a simulated frame and a real one look the same to the core.
// Frame: the robot base frame (x forward, y left, z up), metres. Time: integer nanoseconds on the controller's clock (Controller::time_ns()).
#include <array>
#include <cstdint>

#include "surgauto/core/capacity.hpp"
#include "surgauto/core/types.hpp"

namespace surgauto::core {

/// Colour ids, the same order as scene::Colour: red 0, green 1, blue 2, yellow 3, cyan 4,
/// magenta 5, purple 6.
inline constexpr int32_t kColourRed = 0;
inline constexpr int32_t kColourGreen = 1;
inline constexpr int32_t kColourBlue = 2;
inline constexpr int32_t kColourYellow = 3;
inline constexpr int32_t kColourCount = 7;
inline constexpr int32_t kColourNone = -1;  ///< no colour (slot unused, or tracking nothing)

/// Bits of Percept::missing: what the frame could not give. 0 means everything expected was seen.
/// Fixed values (documented in docs/camera.md); new bits are appended.
enum PerceptFlag : uint32_t {
  kPerceptNoDepth = 1u << 0,         ///< too few valid depth pixels to perceive anything
  kPerceptNoTable = 1u << 1,         ///< no table plane found (nothing below is reliable)
  kPerceptRingMissing = 1u << 2,     ///< an expected ring was not found (see rings[i].found)
  kPerceptPegMissing = 1u << 3,      ///< an expected peg was not found / not calibrated
  kPerceptUnknownObject = 1u << 4,   ///< a cluster that is neither a known ring nor a peg
  kPerceptRingsTouching = 1u << 5,   ///< two rings of different colours formed one cluster
  kPerceptRingPartial = 1u << 6,     ///< a ring was found from a partial (occluded) view
  kPerceptTrackingLost = 1u << 7,    ///< tracking was asked for and the held ring is not there
  kPerceptNoColour = 1u << 8,        ///< the colour image holds no usable colour
  kPerceptPegsNotCalibrated = 1u << 9,  ///< pegs were never calibrated (pegs[] is empty)
  kPerceptObjectAtImageEdge = 1u << 10,  ///< a ring or peg runs off the image (not reported: its fit would be off)
};

/// The robot side's verdict on a grasp candidate (collision-free IK at pre-grasp and grasp).
/// Fixed values (a session records them as two flags: checked, and passed).
enum class Verdict : int8_t {
  kUnchecked = 0,  ///< no check ran on it (perception offers it; the check stops once enough passed)
  kPassed = 1,     ///< the arm reaches it, free of collision; `heading` is the one it passed with
  kRefused = 2,    ///< the check found no collision-free reach
};

/// A place the fingers may take the ring at: a point of the tube's centre circle, with the heading of
/// the fingers' closing axis there (radial: across the tube). Perception offers them in order (the
/// paper's point first, then others by clearance); a robot-side check gives its verdict on them.
struct GraspCandidate {
  Vec3 point = Vec3::Zero();  ///< base frame, m
  double heading = 0.0;       ///< of the closing axis, rad (either of the two equivalent ones until checked)
  Verdict verdict = Verdict::kUnchecked;
  bool passed() const noexcept { return verdict == Verdict::kPassed; }
  bool refused() const noexcept { return verdict == Verdict::kRefused; }
  bool checked() const noexcept { return verdict != Verdict::kUnchecked; }
};

/// The verdict of a check that ran (`checked`) and passed or not; `passed` alone is no check.
constexpr Verdict make_verdict(bool checked, bool passed) noexcept {
  return !checked ? Verdict::kUnchecked : passed ? Verdict::kPassed : Verdict::kRefused;
}

/// One ring slot. Slot i holds the ring of colour i (rings[kColourBlue] is the blue ring).
struct RingPercept {
  bool found = false;
  int32_t colour = kColourNone;
  Vec3 centre = Vec3::Zero();  ///< centre of the torus (base frame)
  Vec3 axis = Vec3::UnitZ();   ///< unit axis of the torus (lying flat: +z)
  Vec3 grasp = Vec3::Zero();   ///< grasp point on the tube's centre circle (paper's rule)
  int32_t points = 0;          ///< cloud points the fit used
  double fit_rms = 0.0;        ///< rms distance of those points to the fitted torus surface, m
  bool partial = false;         ///< seen in part (its points cover too little of its circle): the fit may be cm off
  int32_t candidate_count = 0; ///< grasp candidates offered (0: only `grasp`)
  std::array<GraspCandidate, kMaxGraspCandidates> candidates{};
};

/// One peg slot. On a board of one peg per colour slot i holds the peg of colour i; pegs that share
/// a colour take the free slots in the board's order (scene::peg_slots), told apart by position.
struct PegPercept {
  bool found = false;
  int32_t colour = kColourNone;  ///< its colour (not always its slot)
  Vec3 top = Vec3::Zero();  ///< centre of the peg's top face (base frame)
};

static_assert(kMaxRings >= kColourCount && kMaxPegs >= kColourCount,
              "rings are stored one slot per colour, and so are pegs of a colour of their own");

struct Percept {
  int64_t time_ns = 0;   ///< time of the frame, ns
  /// Time of the frame rings and pegs were perceived in (the same as time_ns after a full
  /// perception; older when only tracking ran on this frame, see camera::CameraStage).
  int64_t scene_time_ns = 0;
  uint32_t missing = 0;  ///< PerceptFlag bits
  std::array<RingPercept, kMaxRings> rings{};
  std::array<PegPercept, kMaxPegs> pegs{};
  // Tracking of the ring held by the gripper (colour image).
  int32_t tracked_colour = kColourNone;  ///< colour asked for; kColourNone: no tracking asked
  bool tracking_valid = false;           ///< blob centroid within the threshold of the projected TCP
  double tracking_distance_px = 0.0;     ///< centroid to projected TCP, pixels (0 when no blob)

  int32_t ring_count() const noexcept {
    int32_t n = 0;
    for (const auto& r : rings) n += r.found ? 1 : 0;
    return n;
  }
  int32_t peg_count() const noexcept {
    int32_t n = 0;
    for (const auto& p : pegs) n += p.found ? 1 : 0;
    return n;
  }
  bool has(uint32_t flag) const noexcept { return (missing & flag) != 0; }
};

}  // namespace surgauto::core
