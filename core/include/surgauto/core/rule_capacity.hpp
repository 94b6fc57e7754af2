#pragma once
// Compile-time capacities of the task-rule engine (the rest are in capacity.hpp). A compiled
// ontology larger than these is rejected by the loader; raise them here and rebuild if needed.

namespace surgauto::core {

inline constexpr int kMaxFacts = 128;  ///< ground facts of a task (observed + derived)
inline constexpr int kMaxRules = 64;   ///< ground rules after grounding the SWRL rules

}  // namespace surgauto::core
