#pragma once
// Grounds an ontology's SWRL rules over its finite set of named individuals and compiles them
// into the core rule table (facts as bit indices; pre-conditions, effects, action, priority),
// plus the names that explain a decision outside the tick. Throws surgauto::io::InputError,
// naming the rule's line, for: a rule set or fact set larger than core's capacity, rules of equal
// priority that can fire together with different decisions, rules that derive each other's
// facts in a cycle, an unknown surgautoRole, entities the roles need that are missing, and a
// maximum of grasp attempts that is not an integer >= 1 (or missing while a rule tests it), and
// actions without what the core needs to run them (data:motion, data:obstacle_radius,
// data:opens_gripper; data:gesture for the ones moved by a learned gesture).
#include <array>
#include <string>
#include <vector>

#include "surgauto/core/rule_table.hpp"
#include "surgauto/core/task_facts.hpp"
#include "surgauto/core/action_spec.hpp"
#include "surgauto/knowledge/ontology.hpp"

namespace surgauto::knowledge {

struct CompiledKnowledge {
  core::RuleTable table;
  /// read from the datatype restrictions of the observed classes, and max_grasp_attempts from the
  /// integer property with surgautoRole "data:max_grasp_attempts" (core's default when absent)
  core::FactThresholds thresholds;
  std::vector<std::string> rule_names;     ///< per table rule: label, with its ring, e.g. "rule-2-move-and-grasp[ring_red]"
  std::vector<std::string> rule_comments;  ///< per table rule: the SWRL rule's rdfs:comment
  std::vector<int> rule_lines;             ///< per table rule: the line of its SWRL rule in the ontology file
  std::vector<std::string> fact_names;     ///< per fact index (table.fact_count), "" when unused
  std::vector<std::string> ring_names;     ///< per ring index (short names of the individuals)
  std::vector<std::string> peg_names;      ///< per peg index
  /// per ring index: short name of its colour individual (object of the property with surgautoRole
  /// "data:colour", hasColor in peg_and_ring.owx), "" when the ontology gives none
  std::vector<std::string> ring_colours;
  /// per peg index: short name of its colour individual (the same property), "" when none: the
  /// colour the camera reports the peg by
  std::vector<std::string> peg_colours;
  /// per action index (table.actions): the name of the class its individual is first asserted in
  /// ("MoveAndGrasp"), what outputs and reports print
  std::vector<std::string> action_names;
  /// per action index: short name of its individual ("move_and_grasp"), what rules and facts name
  std::vector<std::string> action_individuals;
  /// per gesture index (ActionSpec::gesture): its name (data:gesture), the DMP file <name>.dmp.json
  std::vector<std::string> gesture_names;
  OntologyMetrics metrics;
  int ground_rules = 0;  ///< == table.rule_count
};

/// Compiles a parsed ontology.
CompiledKnowledge compile_rules(const Ontology& ontology);

/// read_ontology_file() then compile_rules().
CompiledKnowledge load_knowledge(const std::string& path);

/// The name of an action (its class, e.g. "MoveAndGrasp"); "?" for an index out of range.
const std::string& action_name(const CompiledKnowledge& k, core::ActionId a);
/// Action index of a class or individual short name ("MoveAndGrasp" or "move_and_grasp"), or -1.
int action_index(const CompiledKnowledge& k, const std::string& name);
/// Ring index of a ring's short name, or -1.
int ring_index(const CompiledKnowledge& k, const std::string& name);

}  // namespace surgauto::knowledge
