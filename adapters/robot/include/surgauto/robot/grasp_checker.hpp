#pragma once
// The robot side of choosing where to grasp: for each ring's grasp candidates (perception's, in
// its order), whether the arm reaches the pre-grasp pose and descends straight to the grasp pose
// without collision (collision-free IK at both, tool down, the straight joint move between them
// free), and, holding the ring there, reaches the place over its peg the same way (the release
// pose and the one prerelease_height above it: a grasp that leaves the hand against the base or a
// neighbouring peg at the release is no grasp), against the table and the pegs as perception calibrated them, fingers open,
// and with the fingers (opened to open_finger, descending and closing on the tube) clear of every other ring perception found
// lying there (a ring not found in this frame, hidden by the arm, is where it was last found). Of the two
// equivalent finger headings, the one that keeps the wrist near the middle of its range is tried
// first; when neither passes, each turned by oblique_heading to either side (a ring beside a tall
// peg: the hand's long axis past the peg, not at it); the one that passes is written into the candidate. Candidates are checked in order until
// `want_reachable` passed (the rest stay unchecked). A ring seen again within `reuse_distance` of
// where it was checked reuses the answers (matched by angle around the ring, each for a grasp point
// within `point_reuse_distance` of its own), so the check runs when a ring appears, moves or tilts,
// not on every frame. Deterministic: the same percepts in the same
// order give the same answers.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "surgauto/core/percept.hpp"
#include "surgauto/robot/collision_world.hpp"
#include "surgauto/robot/ik.hpp"
#include "surgauto/robot/kinematics.hpp"
#include "surgauto/robot/robot_model.hpp"
#include "surgauto/scene/board.hpp"

namespace surgauto::robot {

struct GraspCheckOptions {
  double pregrasp_height = 0.03;   ///< m above the grasp point (the controller's motion.pregrasp_height)
  double min_grasp_height = 0.008; ///< m above the table (the controller's motion.min_grasp_height)
  double finger = 0.04;            ///< one finger's opening, m (open)
  double heading_reference = 3.9269908169872414;  ///< the controller's motion.heading_reference (the Panda's: 5 pi / 4)
  int want_reachable = 4;          ///< stop checking a ring's candidates after this many passed
  double reuse_distance = 0.003;   ///< m
  /// m: an answer is for a grasp point: one is reused only for a candidate within this of the point
  /// it was found for (matched by angle). The ring's centre alone is not enough: a ring checked while
  /// it still rocked after a fall had its grasp point 8 mm higher than where it came to rest, 1 mm
  /// from that centre, and the answer (the fingertips above the neighbour it lay against) was reused
  /// for the lower point: a pad came down on the neighbour (Monte Carlo seed 24122030, episode 432).
  double point_reuse_distance = 0.005;
  uint64_t seed = 1;
  /// m: the arm and hand at the pre-grasp and grasp poses keep this far from the pegs and the table
  /// (so the DMP's potentials on the hand do not push it off a goal it could reach).
  double clearance = 0.012;
  /// The place: the ring's bottom release_clearance above its peg's top (the controller's
  /// motion.release_clearance), the DMP's end prerelease_height above that (motion.prerelease_height).
  /// m: no grasp or release pose whose TCP is closer than this to the robot's base axis (tool-down
  /// poses that close fold the arm against its own base: the IK may answer, following there does not).
  double min_reach = 0.30;
  double release_clearance = 0.015;
  double prerelease_height = 0.05;
  /// rad: when neither radial heading passes, the closing axis turned this far to either side of
  /// the radius is tried (the fingers still straddle the tube, across it at that angle): the hand's
  /// long axis then points past a peg beside the ring instead of at it. 0: radial headings only.
  /// Keep it within what the gripper holds (the simulator's grasp_max_misalignment, 45 degrees).
  double oblique_heading = 0.5235987755982988;
  /// m: one finger's opening when the controller opens the hand before a grasp (half of
  /// task.gripper_open_width). The fingers' footprint, from this opening in to the tube, is checked
  /// against the other rings (below).
  double open_finger = 0.0225;
  /// m: the fingers, descending to the grasp and closing, keep this far from every other ring
  /// perception found (its tube, in plan view, when the fingertips come down below its top): a pad
  /// that lands on a neighbouring ring presses it into the table or shoves it. Covers the fit's
  /// error of a ring's centre (about 1 mm), the pads' compliance and the ring being squeezed (3 mm let
  /// a pad graze the neighbour: Monte Carlo seed 271828, episode 38). Negative: not checked.
  double neighbour_clearance = 0.005;
  /// m: the fingers, closing from open_finger onto the tube, keep this far from every peg in plan view
  /// where they are below its top. The IK checks the hand at the grasp pose opened wide (`finger`) and
  /// closed is where the pads meet the tube; a peg between the two is struck as they close: a ring
  /// dropped onto a neighbour, its tube 12 mm from that ring's peg, had the outer pad close through the
  /// peg (FLS board, Monte Carlo seed 24122033, episode 137). Negative: not checked.
  double peg_sweep_clearance = 0.002;
  /// m: a finger whose lowest point stays this far above a neighbour's top passes over it (the
  /// vertical margin: the height of a ring's fit is good to about 1 mm, and the descent ends at its
  /// goal, slowly; the horizontal one, neighbour_clearance, also covers the ring being squeezed).
  double neighbour_top_clearance = 0.003;
  /// m: the answers are checked again when a neighbour moved farther than this (appeared, went, or
  /// tilted), not on its fit's frame-to-frame wander; a smaller move eats into neighbour_clearance.
  double neighbour_reuse_distance = 0.01;
  /// Of the ring's own tube radius, the part a pad (opened to open_finger) may come down over at the
  /// grasp pose: the pad inside the ring keeps within R - (1 - own_tube_overlap) r of its centre, the
  /// pad outside beyond R + (1 - own_tube_overlap) r, in plan view. A pad over the tube's edge meets
  /// its inner or outer slope and shoves the ring aside; one nearer its crest lands on it, and the
  /// fingers close above the tube's middle and lose the ring at the lift (a thick tube on a small
  /// ring at a turned heading: Monte Carlo seed 24122026, episodes 371 and 859). Negative: not checked.
  double own_tube_overlap = 0.5;
  /// Of the ring's own tube radius, how far below the tube's centre the fingers' lowest point must
  /// still reach when a grasp is raised over a neighbour. A finger whose footprint comes over a
  /// neighbour's tube below its top (and neighbour_top_clearance) does not refuse the grasp at once:
  /// the grasp is raised until every finger clears that height, as long as the pads still reach this
  /// far below the tube's centre (their faces then meet it where it is widest). A ring lying on
  /// another ring has no grasp whose fingers do not come over the ring beneath; held from above
  /// that ring's top it is taken (Monte Carlo seed 24122030, episodes 178 and 486). Negative: no raise.
  double raised_grip_depth = 0.33;
  /// Of the larger tube radius: two rings whose centre circles cross in plan view (their tubes
  /// overlap, so neither lies flat on the table beside the other) with their centres within this of
  /// each other's height are tangled: each lies partly on the other and neither is on top (a ring
  /// on top is held above the lower one, raised_grip_depth; the core takes it first). Lifting one
  /// drags the other with it: its grasps are refused (the ring is out of reach, and the rules push
  /// it or stop naming it). Two rings dropped onto each other, tilted 11-13 degrees, centres 3.8 cm
  /// apart at the same height: lifting one flipped the other over, a pad on it as the fingers closed
  /// (Monte Carlo seed 24122031, episode 218). Negative: not checked.
  double tangle_height = 0.5;
};

class GraspChecker {
 public:
  /// The project's Panda; `board` gives the table and the peg models (radius), `seed_q` the
  /// configuration IK starts from (the arm's start configuration).
  GraspChecker(const scene::Board& board, const Joints& seed_q, GraspCheckOptions options = {});
  GraspChecker(const RobotModel& model, const std::vector<LinkPair>& skip, const scene::Board& board, const Joints& seed_q,
               GraspCheckOptions options = {});
  ~GraspChecker();

  /// Marks the candidates of every found ring (checked, reachable, heading). Allocates nothing
  /// after the pegs are known; may take milliseconds when a ring is new or moved.
  void check(core::Percept& percept);
  /// The peg slot each ring slot is placed on (ring of colour c: peg_of_ring[c]); until set, the
  /// slot of the ring's own colour. A task of stages sets it again when the stage changes (the
  /// answers checked against the other pegs are forgotten).
  void set_targets(const std::array<int32_t, core::kMaxRings>& peg_of_ring);
  int64_t ik_checks() const noexcept { return ik_checks_; }
  /// The ring slot that ring `slot`'s grasps were last refused for being tangled with (-1: none).
  int tangled_with(int slot) const noexcept {
    return slot >= 0 && slot < core::kMaxRings ? tangled_with_[static_cast<std::size_t>(slot)] : -1;
  }

 private:
  /// Another ring the fingers must keep clear of (as perceived).
  struct Neighbour {
    int slot = -1;
    core::Vec3 centre = core::Vec3::Zero(), axis = core::Vec3::UnitZ();
    double major = 0, minor = 0;
  };
  struct Cached {
    bool valid = false;
    core::Vec3 centre = core::Vec3::Zero();
    /// The neighbours the answers were found with (a neighbour that appears, goes or moves: checked again).
    int neighbour_count = 0;
    std::array<Neighbour, core::kMaxRings> neighbours{};
    int count = 0;
    std::array<double, core::kMaxGraspCandidates> angle{}, heading{};
    std::array<core::Vec3, core::kMaxGraspCandidates> point{};  ///< the grasp point each answer is for
    std::array<double, core::kMaxGraspCandidates> raise{};      ///< m: the passed grasp raised over a neighbour
    std::array<bool, core::kMaxGraspCandidates> checked{}, reachable{};
  };
  bool reachable(const core::Vec3& point, const core::Vec3& centre, int colour, double radial_heading, double& heading_out,
                 double& raise_out);
  bool placeable(const core::Vec3& offset, int colour, double heading, const Joints& from);
  /// m: how far the grasp pose must rise for every finger to clear every neighbour (0: clear as it is).
  double neighbour_raise(const Frames& grasp_frames, double minor) const;
  /// m: the lowest point of the finger shapes at the grasp pose.
  double fingers_bottom(const Frames& grasp_frames) const;
  /// Whether a finger closing from open_finger onto a tube of radius `minor` sweeps within
  /// peg_sweep_clearance of a peg below its top, at the grasp pose.
  bool closing_meets_peg(const Frames& grasp_frames, double minor) const;
  bool straddles_own_tube(const Frames& grasp_frames, const core::Vec3& centre, int colour) const;
  int neighbours_of(const core::Percept& p, int slot, std::array<Neighbour, core::kMaxRings>& out) const;
  double minor_of(int colour) const;
  double ring_major(int colour) const;
  void init_fingers();
  bool pose_free(const core::Vec3& p, double heading, const Joints& from, Joints& q);
  void update_pegs(const core::Percept& percept);

  scene::Board board_;
  RobotModel model_;
  GraspCheckOptions options_;
  std::unique_ptr<CollisionWorld> world_;
  std::unique_ptr<IkSolver> ik_;
  std::unique_ptr<Kinematics> kin_;
  std::vector<int> finger_shapes_;  ///< indices in model_.shapes of the shapes the finger joints carry
  int neighbour_count_ = 0;  ///< the neighbours of the ring being checked
  std::array<Neighbour, core::kMaxRings> neighbours_{};
  Joints seed_q_;
  RngState rng_;
  bool pegs_set_ = false;
  int peg_count_ = 0;  ///< pegs in the collision world (perception calibrates them over frames)
  std::array<bool, core::kMaxPegs> peg_known_{};
  std::array<core::Vec3, core::kMaxPegs> peg_top_{};
  std::array<Cached, core::kMaxRings> cache_{};
  /// Each ring slot's last fit (a ring the arm hides from the camera is still there).
  struct LastSeen {
    bool valid = false;
    bool whole = false;  ///< from a whole sighting (not a partial fit)
    core::Vec3 centre = core::Vec3::Zero(), axis = core::Vec3::UnitZ();
  };
  std::array<LastSeen, core::kMaxRings> last_seen_{};
  std::array<int, core::kMaxRings> tangled_with_{};  ///< set in the constructor to -1
  /// The neighbour (of neighbours_) ring `slot`, seen at `centre`, is tangled with, or -1.
  int tangled_neighbour(int slot, const core::Vec3& centre) const;
  std::array<int32_t, core::kMaxRings> target_{};  ///< peg slot of each ring slot
  int64_t ik_checks_ = 0;
};

}  // namespace surgauto::robot
