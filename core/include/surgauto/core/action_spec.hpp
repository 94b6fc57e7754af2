#pragma once
// The actions of a task, as its ontology declares them. The core knows no task's actions by name:
// an action is an index (0 .. RuleTable::action_count - 1, the order the ontology declares them
// in; the index is also the fact offset of "current action") and an ActionSpec that binds it to
// one motion of the core's repertoire (ActionMotion), the learned gesture (DMP) that moves the
// tool, the obstacle radius while it runs and the gripper command. The knowledge adapter reads
// these from each action individual's data properties (surgautoRole data:motion, data:gesture,
// data:obstacle_radius, data:opens_gripper; docs/knowledge.md).
#include <cstdint>

#include "surgauto/core/capacity.hpp"

namespace surgauto::core {

/// An action's index into the task's action table; kNoActionId for none.
using ActionId = int8_t;
inline constexpr ActionId kNoActionId = -1;

/// The motions the core can run, each a sequence of MotionPhase (action_executor.hpp). Fixed
/// values; the names (motion_name) are what an ontology writes in data:motion.
enum class ActionMotion : int8_t {
  kToStart = 0,  ///< "to_start": straight (the zero-forcing DMP) to the start pose, gripper open; holds there
  kGrasp = 1,    ///< "grasp": its gesture to above the target object's grasp point, straight down, close
  kPlace = 2,    ///< "place": lift the held object, its gesture to above its place, down, settle, correct, open
  kRelease = 3,  ///< "release": open the gripper on the object (held or missed), back straight up, hold
  kFinish = 4,   ///< "finish": back to the start pose and hold; the task is done once every place was seen
  kAbort = 5,    ///< "abort": stop the task with a reason (terminal: hold, gripper open)
  /// "look_aside": look from the side for what perception has not seen. Chosen by the rules only when
  /// a wait for perception ran out; it runs beside the current action (which stays current) and keeps
  /// that action's gripper command and potentials.
  kLookAside = 6,
  /// "push": a ring no grasp reaches (beside a peg, on another ring) is pushed clear. Its gesture to
  /// above the far side of the ring's hole (away from what is in the way), the closed fingers straight
  /// down into the hole, a straight drag of motion.push_distance away, straight up, then open.
  kPush = 7,
};
inline constexpr int kActionMotionCount = 8;

constexpr bool is_valid(ActionMotion m) noexcept {
  return static_cast<int>(m) >= 0 && static_cast<int>(m) < kActionMotionCount;
}
/// Whether the motion is aimed at an object (it needs a target).
constexpr bool is_targeted(ActionMotion m) noexcept {
  return m == ActionMotion::kGrasp || m == ActionMotion::kPlace || m == ActionMotion::kPush;
}

/// The ontology's word for a motion, e.g. "grasp". Never null ("?" when out of range).
constexpr const char* motion_name(ActionMotion m) noexcept {
  switch (m) {
    case ActionMotion::kToStart: return "to_start";
    case ActionMotion::kGrasp: return "grasp";
    case ActionMotion::kPlace: return "place";
    case ActionMotion::kRelease: return "release";
    case ActionMotion::kFinish: return "finish";
    case ActionMotion::kAbort: return "abort";
    case ActionMotion::kLookAside: return "look_aside";
    case ActionMotion::kPush: return "push";
  }
  return "?";
}

/// What the core needs to run one action.
struct ActionSpec {
  ActionMotion motion = ActionMotion::kToStart;
  /// Index of the learned gesture that moves the tool (ControllerConfig::gestures); kNoGesture: the
  /// straight, zero-forcing DMP. Only grasp, place and push motions use one.
  int8_t gesture = -1;
  double obstacle_radius = 0.03;  ///< m: the radius of the places' potentials while it runs
  bool opens_gripper = true;      ///< the action commands an open gripper
};
inline constexpr int8_t kNoGesture = -1;

}  // namespace surgauto::core
