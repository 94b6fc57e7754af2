#pragma once
// The verdict of a run, from the physics state alone (never from the controller's or the IK's
// models): which rings are threaded on their pegs, which are at rest, which left the table.
#include <vector>

#include "surgauto/scene/board.hpp"
#include "surgauto/sim/sim_world.hpp"

namespace surgauto::sim {

/// A ring whose centre is this far below the table top has left the table (fallen off its edge).
inline constexpr double kOffTableDrop_m = 0.01;

struct RingVerdict {
  int around_peg = -1;     ///< board index of the peg whose axis passes through its hole, or -1
  bool at_rest = false;    ///< at rest for RestRule::min_rest_s
  bool threaded = false;   ///< around its goal peg (Ring::goal()) and at rest
  bool off_table = false;  ///< centre more than kOffTableDrop_m below the table top
};

struct Verdict {
  std::vector<RingVerdict> rings;  ///< board order
  int threaded = 0;
  int off_table = 0;
  bool all_threaded() const noexcept { return threaded == static_cast<int>(rings.size()); }
};

/// True when the peg's axis passes through the ring's hole: the axis line meets the ring's plane
/// within major - minor of the centre, between the table top and the peg's top. The peg's radius
/// is left out on purpose: the solid peg already keeps the tube off its axis, and with it a ring
/// resting against its peg (penetration of a fraction of a mm) would fail the test.
bool hole_around_peg_axis(const RingState& ring, const scene::Ring& geometry, const scene::Peg& peg,
                          double table_height) noexcept;

/// The verdict over the world's state. `state.rings` is in the board's ring order.
Verdict judge(const WorldState& state, const scene::Board& board, const RestRule& rest = {});

}  // namespace surgauto::sim
