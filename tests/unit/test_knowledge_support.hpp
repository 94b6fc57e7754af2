#pragma once
// Shared helpers of the knowledge tests: the shipped ontology compiled once, and observations
// built from a few words.
#include <array>
#include <map>
#include <string>

#include "surgauto/core/rule_engine.hpp"
#include "surgauto/core/task_facts.hpp"
#include "surgauto/knowledge/rule_compiler.hpp"

namespace surgauto::testing {

inline const char* shipped_ontology_path() { return SURGAUTO_FIXTURES_DIR "/tasks/peg_and_ring/ontology.owx"; }

inline const knowledge::CompiledKnowledge& shipped() {
  static const knowledge::CompiledKnowledge k = knowledge::load_knowledge(shipped_ontology_path());
  return k;
}

/// The tasks whose ontologies the cross-checks run on (fixtures/tasks/<task>/ontology.owx); all
/// have peg-and-ring's actions and rules (ring_rotation other goals; fls_peg_transfer six rings,
/// twelve pegs and two stages). The parameterised tests take the ring count, thresholds and
/// targeted actions from the task's own compiled knowledge (task_observation(), decide(k, ...)).
inline const char* const kTasks[] = {"peg_and_ring", "ring_rotation", "fls_peg_transfer"};
inline std::string task_ontology_path(const std::string& task) { return SURGAUTO_FIXTURES_DIR "/tasks/" + task + "/ontology.owx"; }
inline const knowledge::CompiledKnowledge& task_knowledge(const std::string& task) {
  static std::map<std::string, knowledge::CompiledKnowledge> loaded;
  auto it = loaded.find(task);
  if (it == loaded.end()) it = loaded.emplace(task, knowledge::load_knowledge(task_ontology_path(task))).first;
  return it->second;
}
inline core::RuleEngine task_engine(const std::string& task) {
  core::RuleEngine e;
  (void)e.configure(task_knowledge(task).table);
  return e;
}

inline core::RuleEngine shipped_engine() {
  core::RuleEngine e;
  (void)e.configure(shipped().table);
  return e;
}

/// The shipped task's actions by index: the order of its ontology's hasMotion assertions
/// (KnowledgeLoader.ShippedActionsHaveTheirMotionsInTheirOrder checks each against the compiled
/// ontology). The core knows none of them by name.
enum TaskAction : int8_t {
  kMoveToStart = 0,
  kMoveAndGrasp = 1,
  kCarryAndLeave = 2,
  kDrop = 3,
  kEnd = 4,
  kStop = 5,
  kLookAside = 6,  ///< chosen only when a wait for perception ran out; never the current action
  kPushAway = 7,   ///< a ring no grasp reaches, pushed clear
};
inline constexpr int kTaskActionCount = 8;
/// The actions the controller makes current before the push came: 0 .. 5 (the draws of the random
/// situations were made over these; the push is drawn on its own).
inline constexpr int kCurrentActionCount = 6;
/// Every action the controller makes current: all but LookAside (a look runs beside the current one).
inline constexpr std::array<TaskAction, 7> kCurrentActions = {kMoveToStart, kMoveAndGrasp, kCarryAndLeave, kDrop,
                                                              kEnd,        kStop,         kPushAway};

/// The shipped ontology's name of an action ("MoveAndGrasp").
inline const char* action_name(int a) { return knowledge::action_name(shipped(), static_cast<core::ActionId>(a)).c_str(); }

/// The task's actions are the shipped task's, in the same order: TaskAction indexes them.
inline bool has_shipped_actions(const knowledge::CompiledKnowledge& k) {
  return k.table.action_count == shipped().table.action_count && k.action_names == shipped().action_names &&
         k.action_individuals == shipped().action_individuals;
}

/// An empty hand-made table with the shipped task's actions (tests fill its rules).
inline core::RuleTable table_with_shipped_actions() {
  core::RuleTable t;
  t.action_count = shipped().table.action_count;
  t.actions = shipped().table.actions;
  t.initial_action = shipped().table.initial_action;
  return t;
}

enum class Grip { kOpen, kHolding, kEmpty };

inline double grip_width(Grip g) {
  switch (g) {
    case Grip::kOpen: return 0.080;
    case Grip::kHolding: return 0.008;
    case Grip::kEmpty: return 0.0;
  }
  return 0.0;
}

/// Per ring index (the first ring_count entries are read).
using RingFlags = std::array<bool, core::kMaxRings>;
using RingOrder = std::array<int8_t, core::kMaxRings>;

/// An observation of the task `k`: its ring count (rings 0 .. k.table.ring_count - 1 of `on_peg`
/// and `sequence`) and its targeted actions.
inline core::TaskObservation task_observation(const knowledge::CompiledKnowledge& k, TaskAction current, int target, Grip grip,
                                              bool tracking, const RingFlags& on_peg, bool at_start, bool moving,
                                              const RingOrder& sequence) {
  core::TaskObservation o;
  o.start_position = core::Vec3(0.4, 0.0, 0.3);
  o.ee_position = at_start ? o.start_position + core::Vec3(0.001, 0.0, 0.0) : core::Vec3(0.5, 0.1, 0.05);
  o.gripper_width = grip_width(grip);
  o.gripper_moving = moving;
  o.tracking_valid = tracking;
  o.ring_count = k.table.ring_count;
  for (int i = 0; i < o.ring_count; ++i) {
    o.ring_on_peg[static_cast<std::size_t>(i)] = on_peg[static_cast<std::size_t>(i)];
    o.sequence[static_cast<std::size_t>(i)] = sequence[static_cast<std::size_t>(i)];
  }
  // Perception has found every ring just now and knows the pegs (the waits' facts: a test of a
  // wait clears them).
  o.pegs_known = true;
  for (int i = 0; i < o.ring_count; ++i) o.ring_sighting_age_ns[static_cast<std::size_t>(i)] = 0;
  o.current_action = current;
  o.targeted_actions = core::targeted_actions(k.table);
  o.target_ring = static_cast<int8_t>(target);
  return o;
}

/// Three rings of the shipped task in the perceived order green, red, blue unless told otherwise.
inline core::TaskObservation observation(TaskAction current, int target, Grip grip, bool tracking,
                                         std::array<bool, 3> on_peg, bool at_start = false,
                                         bool moving = false, std::array<int8_t, 3> sequence = {1, 0, 2}) {
  RingFlags flags{};
  RingOrder order{};
  for (std::size_t i = 0; i < 3; ++i) {
    flags[i] = on_peg[i];
    order[i] = sequence[i];
  }
  return task_observation(shipped(), current, target, grip, tracking, flags, at_start, moving, order);
}

/// The facts of `o` by the thresholds of `k`, then the engine's decision.
inline core::Decision decide(const knowledge::CompiledKnowledge& k, const core::RuleEngine& e, const core::TaskObservation& o) {
  core::TaskFacts f;
  const core::Status s = core::compute_facts(o, k.thresholds, f);
  if (!core::is_ok(s)) {
    core::Decision d;
    d.status = s;
    return d;
  }
  return e.evaluate(f);
}

inline core::Decision decide(const core::RuleEngine& e, const core::TaskObservation& o) { return decide(shipped(), e, o); }

/// Name of the rule that chose the action ("" when the action was kept).
inline std::string decided_by(const core::Decision& d) {
  return d.decided_by < 0 ? std::string() : shipped().rule_names[static_cast<std::size_t>(d.decided_by)];
}

inline bool fired(const core::Decision& d, const std::string& name) {
  for (int i = 0; i < d.fired_count; ++i)
    if (shipped().rule_names[d.fired[static_cast<std::size_t>(i)]] == name) return true;
  return false;
}

/// One line of text holding every field of a decision (for determinism and golden checks), the
/// action named by the task `k`.
inline std::string to_text(const knowledge::CompiledKnowledge& k, const core::Decision& d) {
  std::string s = knowledge::action_name(k, d.action) + " t" + std::to_string(d.target_ring) + " p" +
                  std::to_string(d.target_peg) + " o" + std::to_string(d.open_gripper) + " by" +
                  std::to_string(d.decided_by) + " " + core::status_name(d.status) + " fired";
  for (int i = 0; i < d.fired_count; ++i) s.append(" ").append(std::to_string(d.fired[static_cast<std::size_t>(i)]));
  s += " facts " + std::to_string(d.facts.word(0)) + "," + std::to_string(d.facts.word(1));
  return s;
}

inline std::string to_text(const core::Decision& d) { return to_text(shipped(), d); }

}  // namespace surgauto::testing
