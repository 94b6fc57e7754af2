#pragma once
// Situations for `surgauto rules --situations S.json`: the facts of one tick and the current
// action, written by hand (fixtures/tasks/peg_and_ring/rules/*.json). Format (docs/knowledge.md):
//   {"situations": [{"name": "start", "current_action": "MoveToStart", "target_ring": null,
//     "ee_at_start": true, "gripper": "open", "gripper_moving": false, "tracking_valid": false,
//     "rings_on_pegs": [], "sequence": ["ring_green", "ring_red", "ring_blue"]}]}
// "gripper" is "open", "holding" (closed on a ring) or "empty" (closed on nothing); the next
// ring (first of the sequence off its peg) and "all rings placed" follow from the lists.
// Optional "attempts_exhausted": the rings whose grasp attempts reached the ontology's maximum
// (default none).
// Throws surgauto::io::InputError: syntax errors with their line, other errors naming the
// situation and the field.
#include <string>
#include <vector>

#include "surgauto/core/task_facts.hpp"
#include "surgauto/knowledge/rule_compiler.hpp"

namespace surgauto::knowledge {

struct Situation {
  std::string name;
  core::TaskFacts facts;
};

/// Parses situations text against the ring names of a compiled ontology.
std::vector<Situation> parse_situations(const std::string& text, const std::string& file, const CompiledKnowledge& k);

/// Reads the file at `path`.
std::vector<Situation> read_situations(const std::string& path, const CompiledKnowledge& k);

}  // namespace surgauto::knowledge
