#pragma once
// Compile-time capacities of surgauto::core. Everything sized by these lives in fixed arrays,
// so nothing called per tick allocates. Raise a capacity here and rebuild if a task needs more;
// a compiled ontology or a configuration larger than these is rejected at set-up.

namespace surgauto::core {

inline constexpr int kDims = 3;          ///< Cartesian dimensions of a DMP (x, y, z)
inline constexpr int kMaxBasis = 100;    ///< Gaussian basis functions of one forcing term
inline constexpr int kMaxObstacles = 16; ///< superquadric obstacles in one field
inline constexpr int kMaxActions = 8;    ///< actions of a task (per-action obstacle radii)
inline constexpr int kMaxGestures = 4;   ///< learned gestures (DMPs) of a task
inline constexpr int kMaxRings = 8;      ///< objects (rings) of a task
inline constexpr int kMaxPegs = 12;      ///< places (pegs) of a board
inline constexpr int kMaxStages = 4;     ///< stages of a task (each ring to a peg per stage: over, then back)
inline constexpr int kJoints = 7;        ///< joints of the arm (Panda)
inline constexpr int kMaxFacts = 128;    ///< ground facts of a task (observed + derived)
inline constexpr int kMaxRules = 96;     ///< ground rules after grounding the SWRL rules (the FLS board: 78)
inline constexpr int kMaxGraspCandidates = 8;  ///< grasp points offered per ring (percept)
inline constexpr int kMaxControlPoints = 4;    ///< points of the tool the obstacle potentials act on

}  // namespace surgauto::core
