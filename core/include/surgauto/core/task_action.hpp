#pragma once
// The actions of the peg-and-ring task (paper, section III-A), plus End for the final state and
// Stop for a task that cannot go on (a ring not grasped within the ontology's maximum of attempts).
// The ontology's action individuals map onto these by their class (MoveToStart, MoveAndGrasp,
// CarryAndLeave, Drop, End, Stop); the index is also the fact offset of "current action".
#include <cstdint>

#include "surgauto/core/capacity.hpp"

namespace surgauto::core {

enum class TaskAction : int8_t {
  kMoveToStart = 0,    ///< move to the standard start configuration, gripper open
  kMoveAndGrasp = 1,   ///< go to the next ring of the sequence and grasp it
  kCarryAndLeave = 2,  ///< carry the grasped ring to its peg and release it
  kDrop = 3,           ///< failure: the ring fell or the grasp failed; open the gripper
  kEnd = 4,            ///< every ring is on its peg
  kStop = 5,           ///< stop the task with a reason: a ring cannot be grasped within the
                       ///< ontology's maximum of attempts (terminal: no rule leaves it)
};

inline constexpr int kTaskActionCount = 6;
static_assert(kTaskActionCount <= kMaxActions, "task actions exceed kMaxActions");

constexpr bool is_valid(TaskAction a) noexcept {
  return static_cast<int>(a) >= 0 && static_cast<int>(a) < kTaskActionCount;
}

/// The paper's name of an action, e.g. "MoveAndGrasp". Never null ("?" when out of range).
constexpr const char* action_name(TaskAction a) noexcept {
  switch (a) {
    case TaskAction::kMoveToStart: return "MoveToStart";
    case TaskAction::kMoveAndGrasp: return "MoveAndGrasp";
    case TaskAction::kCarryAndLeave: return "CarryAndLeave";
    case TaskAction::kDrop: return "Drop";
    case TaskAction::kEnd: return "End";
    case TaskAction::kStop: return "Stop";
  }
  return "?";
}

}  // namespace surgauto::core
