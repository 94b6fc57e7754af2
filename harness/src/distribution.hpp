#pragma once
// The randomised episodes of the Monte Carlo: a scenario drawn from a named distribution by
// (seed, index) alone, so that episode k is the same whichever worker, shard or machine runs it.
//
//   wide  (the default): pegs and rings anywhere on the reachable board (rings beyond, beside or
//         between the pegs), ring-peg >= 8 cm, ring-ring >= 7 cm, peg-peg >= 8 cm apart; the
//         camera anywhere on a sector of the hemisphere over the board (front, left, right,
//         above: azimuth -120 .. 120 deg from the far side, elevation 25 .. 88 deg, 0.5 .. 1.0 m
//         from the board centre, looking at it); ring major radius 3 cm +-15 %, tube 6 mm +-20 %,
//         peg height 6 .. 10 cm; every peg and ring wholly in the image (the layout is drawn by
//         rejection after the camera); a random order; faults alone and combined: a drop while
//         carrying, a ring moved during the approach, a missed grasp, late or dropped frames;
//         the control rate (250, 500, 1000 or 2000 Hz) and the camera's (15, 30 or 60 fps);
//         the table -8 .. +5 cm from the robot's base plane (board, camera and workspace floor with it).
//   paper: the earlier distribution (pegs along the far side, rings in the near half, the
//         paper's camera, drops and moves only).
//   board: the task's own board (its scenes/, e.g. a board of twelve named pegs the wide
//         distribution cannot draw), put down by hand: moved rigidly up to 2 cm in x and y and
//         turned up to 6 degrees about its middle (no peg or ring beyond 0.74 m of the base
//         axis); the camera, the order, the faults, the rates and the table height drawn as
//         for wide (a moved ring stays around the peg it was around, and clear of the others).
#include <cstdint>
#include <optional>
#include <string>

#include "scenario.hpp"

namespace surgauto::harness {

enum class Distribution { kWide, kPaper, kBoard };
const char* distribution_name(Distribution d) noexcept;
std::optional<Distribution> distribution_from_name(const std::string& name);

/// Probabilities of the faults of an episode (each drawn on its own, so they combine).
struct FaultRates {
  double drop = 0.3;    ///< the carried ring falls
  double move = 0.3;    ///< a ring is moved while the arm approaches it
  double miss = 0.15;   ///< the ring slides away as the fingers close
  double frames = 0.15; ///< a window of late or dropped camera frames
};

/// Where the wide distribution puts pegs and ring centres (the board's reachable part), base frame.
struct PlacementRegion {
  double x_min = 0.30, x_max = 0.70, y_min = -0.30, y_max = 0.30;
  double r_min = 0.30, r_max = 0.72;  ///< distance from the robot's base axis
};

/// Episode `index` of the distribution for `seed`: the same (distribution, seed, index, rates),
/// the same scenario, bit for bit.
Scenario random_scenario(Distribution d, uint64_t seed, int index, const FaultRates& rates);
/// The same for the board distribution: episodes of the task's board `base` (its rings' targets
/// kept), `stages` the task's stage count (the time limit grows with the transfers).
Scenario board_scenario(const scene::Board& base, int stages, uint64_t seed, int index, const FaultRates& rates);

/// What of a board the camera does not wholly see, margin_px inside the image: its pegs (foot to
/// top), its rings where they lie, and each ring where it will be on its peg (at the foot and
/// over the top), e.g. "green peg, red ring on its peg"; empty when all is in view. The wide
/// distribution draws only boards that are wholly in view; `surgauto run` warns about others.
std::string out_of_view(const scene::Board& board, double margin_px = 12.0);

}  // namespace surgauto::harness
