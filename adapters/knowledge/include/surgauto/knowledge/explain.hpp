#pragma once
// Decisions in words and as JSON, with the names of the compiled ontology (outside the tick).
#include <string>

#include "surgauto/core/rule_engine.hpp"
#include "surgauto/knowledge/rule_compiler.hpp"

namespace surgauto::knowledge {

/// One JSON object on one line: name, action, target_ring, target_peg, open_gripper, status, fired.
std::string decision_json(const std::string& name, const core::Decision& d, const CompiledKnowledge& k);

/// A few lines of English: the decision, then each fired rule with its rdfs:comment.
std::string decision_words(const std::string& name, const core::Decision& d, const CompiledKnowledge& k);

/// A string as a JSON string literal (quotes and escapes).
std::string json_string(const std::string& s);

}  // namespace surgauto::knowledge
