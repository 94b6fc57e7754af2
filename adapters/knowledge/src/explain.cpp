// Decisions as JSON and in words (explain.hpp).
#include "surgauto/knowledge/explain.hpp"

#include <cstdio>

namespace surgauto::knowledge {

std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      o += '\\';
      o += ch;
    } else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      o += buf;
    } else {
      o += ch;
    }
  }
  return o + "\"";
}

namespace {

std::string ring_name(const CompiledKnowledge& k, int r) {
  return r >= 0 && r < static_cast<int>(k.ring_names.size()) ? k.ring_names[static_cast<std::size_t>(r)] : "";
}
std::string peg_name(const CompiledKnowledge& k, int p) {
  return p >= 0 && p < static_cast<int>(k.peg_names.size()) ? k.peg_names[static_cast<std::size_t>(p)] : "";
}
// The conclusions the controller reads (core::Conclusion), by their surgautoRole names.
constexpr const char* kConclusionNames[core::kConclusionCount] = {"awaits_sighting", "next_stage", "placement_unseen"};
constexpr const char* kConclusionMeaning[core::kConclusionCount] = {
    "the controller waits for perception, then asks the rules for a look or stops",
    "the controller begins the next stage and decides on its facts",
    "the controller stops: placement_unseen"};
std::string rule_name(const CompiledKnowledge& k, int i) {
  return i >= 0 && i < static_cast<int>(k.rule_names.size()) ? k.rule_names[static_cast<std::size_t>(i)] : "?";
}

}  // namespace

std::string decision_json(const std::string& name, const core::Decision& d, const CompiledKnowledge& k) {
  std::string o = "{\"name\": " + json_string(name) + ", \"action\": " + json_string(action_name(k, d.action));
  o += ", \"target_ring\": " + (d.target_ring >= 0 ? json_string(ring_name(k, d.target_ring)) : std::string("null"));
  o += ", \"target_peg\": " + (d.target_peg >= 0 ? json_string(peg_name(k, d.target_peg)) : std::string("null"));
  o += std::string(", \"open_gripper\": ") + (d.open_gripper ? "true" : "false");
  o += ", \"status\": " + json_string(core::status_name(d.status));
  o += ", \"decided_by\": " + (d.decided_by >= 0 ? json_string(rule_name(k, d.decided_by)) : std::string("null"));
  o += ", \"fired\": [";
  for (int i = 0; i < d.fired_count; ++i) o += (i ? ", " : "") + json_string(rule_name(k, d.fired[static_cast<std::size_t>(i)]));
  o += "], \"concluded\": [";
  bool first = true;
  for (int c = 0; c < core::kConclusionCount; ++c)
    if (core::concluded(k.table, d.facts, static_cast<core::Conclusion>(c))) {
      o += (first ? "" : ", ") + json_string(kConclusionNames[c]);
      first = false;
    }
  return o + "]}";
}

std::string decision_words(const std::string& name, const core::Decision& d, const CompiledKnowledge& k) {
  std::string o = name + ": " + action_name(k, d.action);
  if (d.target_ring >= 0) {
    o.append(" ").append(ring_name(k, d.target_ring));
    if (core::motion_of(k.table, d.action) != core::ActionMotion::kAbort) o.append(" to ").append(peg_name(k, d.target_peg));  // a stop names the ring only
  }
  o += d.open_gripper ? " (gripper open)" : " (gripper closed)";
  if (!core::is_ok(d.status)) o += std::string(" -- error: ") + core::status_name(d.status);
  o += "\n";
  if (d.fired_count == 0) o += "  no rule fired, so the current action continues\n";
  for (int i = 0; i < d.fired_count; ++i) {
    const int r = d.fired[static_cast<std::size_t>(i)];
    const std::string& why = k.rule_comments[static_cast<std::size_t>(r)];
    o.append(r == d.decided_by ? "  chose: " : "  fired: ");
    o.append(rule_name(k, r));
    if (!why.empty()) o.append(": ").append(why);
    o.append("\n");
  }
  for (int c = 0; c < core::kConclusionCount; ++c)
    if (core::concluded(k.table, d.facts, static_cast<core::Conclusion>(c)))
      o.append("  concludes: ").append(kConclusionNames[c]).append(" (").append(kConclusionMeaning[c]).append(")\n");
  if (d.fired_count > 0 && d.decided_by < 0 && core::is_ok(d.status)) o += "  no action rule fired, so the current action continues\n";
  return o;
}

}  // namespace surgauto::knowledge
