#pragma once
// Synthetic, human-like demonstrations of the task's two gestures. There is no recorded human
// data in this project: these stand in for the paper's 15 manual executions per gesture.
//
// MoveAndGrasp: from near the standard location above the board down to a ring's grasp point;
//   the hand travels forward first and descends later, finishing with a near-vertical approach.
// CarryAndLeave: from a grasp point up, over and down to just above a peg's top; the lift
//   comes first, the descent last (an arc, the paper's Fig. 6).
// Variability: start and goal positions, duration, arc height, lateral bulge, timing skew of
// the horizontal and vertical profiles, and a small smooth tremor. All from a SplitMix64 seed,
// so the same seed gives the same files on every platform.
#include <cstdint>
#include <string>
#include <vector>

#include "surgauto/io/csv.hpp"

namespace surgauto::harness {

enum class Gesture { kMoveAndGrasp, kCarryAndLeave };
const char* gesture_name(Gesture g);

struct DemoOptions {
  uint64_t seed = 1;
  double rate_hz = 100.0;      ///< sampling rate
  double tremor_sigma = 2e-4;  ///< m, smooth hand tremor amplitude
};

/// Demonstration number `index` of a gesture (independent of how many others are generated).
io::Demonstration generate_demonstration(Gesture g, int index, const DemoOptions& opt);

}  // namespace surgauto::harness
