#pragma once
// Where the fingers may take each ring: the paper's grasp point (the point of the tube's centre
// circle nearest the robot's x axis) first, then other points around the circle ranked by how much
// room the hand has there. The hand spans hand_half_span to either side of the grasp point along
// the fingers' closing axis (radial at the point), so the room of a candidate is the smallest
// planar distance from that span to a peg (its axis, less its radius) or another ring (its tube);
// a candidate whose span sweeps over a peg ranks last. Geometry only: a robot-side check
// (robot::GraspChecker) says which are reachable without collision.
#include "surgauto/core/percept.hpp"

namespace surgauto::camera {

struct GraspCandidateParams {
  int count = core::kMaxGraspCandidates;  ///< candidates per ring, 1 .. kMaxGraspCandidates
  double hand_half_span = 0.10;  ///< m: the Panda hand (0.2 m wide with its capsules) from the grasp point
  double peg_radius = 0.006;     ///< m
};

/// Fills candidates of every found ring of the percept (pegs from the percept's pegs).
void add_grasp_candidates(core::Percept& percept, const GraspCandidateParams& params = {});

/// The room the hand has at a grasp point with the given closing axis heading (see above), m.
double hand_clearance(const core::Percept& percept, int ring_slot, const core::Vec3& point, double heading,
                      const GraspCandidateParams& params = {});

}  // namespace surgauto::camera
