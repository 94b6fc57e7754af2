// Situations JSON reader (situations.hpp).
#include "surgauto/knowledge/situations.hpp"

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "surgauto/io/input_error.hpp"
#include "surgauto/io/read_file.hpp"

namespace surgauto::knowledge {

namespace {

using nlohmann::json;

int64_t line_at(const std::string& text, std::size_t byte) {
  byte = std::min(byte, text.size());
  return 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(byte), '\n');
}

}  // namespace

std::vector<Situation> parse_situations(const std::string& text, const std::string& file, const CompiledKnowledge& k) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    const std::string what = e.what();
    const auto colon = what.find("syntax error");
    throw io::InputError(file, line_at(text, e.byte > 0 ? e.byte - 1 : 0), 0,
                         "not valid JSON: " + (colon == std::string::npos ? what : what.substr(colon)));
  } catch (const json::exception& e) {  // out_of_range: a number beyond a double, no offset given
    throw io::InputError(file, io::line_of(text, io::quoted_token(e.what())), 0, std::string("not valid JSON: ") + e.what());
  }
  const auto fail = [&](const std::string& where, const std::string& what) -> void {
    throw io::InputError(file, 0, 0, where + ": " + what);
  };
  if (!doc.is_object() || !doc.contains("situations") || !doc["situations"].is_array())
    fail("top level", "expected an object with an array \"situations\"");
  std::vector<Situation> out;
  const int rings = static_cast<int>(k.ring_names.size());
  int index = 0;
  for (const json& s : doc["situations"]) {
    ++index;
    std::string where = "situation " + std::to_string(index);
    if (!s.is_object()) fail(where, "expected an object");
    Situation sit;
    sit.name = s.contains("name") && s["name"].is_string() ? s["name"].get<std::string>() : "situation-" + std::to_string(index);
    where += " ('" + sit.name + "')";
    static const std::set<std::string> kKeys = {"name", "current_action", "target_ring", "ee_at_start", "gripper",
                                                "gripper_moving", "tracking_valid", "rings_on_pegs", "attempts_exhausted",
                                                "sequence", "unseen_rings", "pegs_known", "final_stage", "placements_seen"};
    for (auto it = s.begin(); it != s.end(); ++it)
      if (!kKeys.count(it.key())) fail(where, "unknown field \"" + it.key() + "\"");
    const auto boolean = [&](const char* key, bool absent = false) {
      if (!s.contains(key)) return absent;
      if (!s[key].is_boolean()) fail(where, std::string("\"") + key + "\" must be true or false");
      return s[key].get<bool>();
    };
    const auto ring = [&](const json& v, const char* key) {
      if (!v.is_string()) fail(where, std::string("\"") + key + "\" must name rings as strings");
      const int r = ring_index(k, v.get<std::string>());
      if (r < 0) fail(where, std::string("\"") + key + "\": unknown ring '" + v.get<std::string>() + "'");
      return r;
    };
    core::TaskFacts& f = sit.facts;
    f.ring_count = static_cast<int8_t>(rings);
    // Current action: its name (the class, MoveToStart, ...) or the ontology's individual.
    if (!s.contains("current_action") || !s["current_action"].is_string()) fail(where, "\"current_action\" (a string) is required");
    const std::string act = s["current_action"].get<std::string>();
    const int a = action_index(k, act);
    if (a < 0) fail(where, "unknown current_action '" + act + "'");
    f.current_action = static_cast<core::ActionId>(a);
    f.bits.set(core::kFactCurrentAction + a);
    if (s.contains("target_ring") && !s["target_ring"].is_null()) {
      f.target_ring = static_cast<int8_t>(ring(s["target_ring"], "target_ring"));
      f.bits.set(core::kFactTargetRing + f.target_ring);
    }
    f.bits.set(core::kFactEeAtStart, boolean("ee_at_start"));
    f.bits.set(core::kFactGripperMoving, boolean("gripper_moving"));
    f.bits.set(core::kFactTrackingValid, boolean("tracking_valid"));
    if (!s.contains("gripper") || !s["gripper"].is_string()) fail(where, "\"gripper\" (open, holding or empty) is required");
    const std::string g = s["gripper"].get<std::string>();
    if (g == "open") f.bits.set(core::kFactGripperOpen);
    else if (g == "holding") f.bits.set(core::kFactGripperHoldsRing);
    else if (g != "empty") fail(where, "\"gripper\" must be open, holding or empty, not '" + g + "'");
    std::vector<bool> on(static_cast<std::size_t>(rings), false);
    if (s.contains("rings_on_pegs")) {
      if (!s["rings_on_pegs"].is_array()) fail(where, "\"rings_on_pegs\" must be an array of ring names");
      for (const json& r : s["rings_on_pegs"]) on[static_cast<std::size_t>(ring(r, "rings_on_pegs"))] = true;
    }
    if (!s.contains("sequence") || !s["sequence"].is_array()) fail(where, "\"sequence\" (the perceived ring order) is required");
    std::vector<int> seq;
    for (const json& r : s["sequence"]) {
      const int i = ring(r, "sequence");
      if (std::find(seq.begin(), seq.end(), i) != seq.end()) fail(where, "\"sequence\" names a ring twice");
      seq.push_back(i);
    }
    if (static_cast<int>(seq.size()) != rings) fail(where, "\"sequence\" must name each of the " + std::to_string(rings) + " rings once");
    bool all = true;
    for (int r = 0; r < rings; ++r) {
      f.bits.set(core::kFactRingOnPeg + r, on[static_cast<std::size_t>(r)]);
      all = all && on[static_cast<std::size_t>(r)];
    }
    // The stage (optional: the last by default): every ring on its peg ends the task only in the
    // last stage; before it, the rules latch the next stage once every place was seen.
    const bool final_stage = boolean("final_stage", true);
    f.bits.set(core::kFactStageRingsPlaced, all);
    f.bits.set(core::kFactFinalStage, final_stage);
    f.bits.set(core::kFactAllRingsPlaced, all && final_stage);
    f.bits.set(core::kFactPlacementsSeen, boolean("placements_seen", true));
    // What perception found (optional: the pegs known and every ring seen recently by default).
    f.bits.set(core::kFactPegsKnown, boolean("pegs_known", true));
    for (int r = 0; r < rings; ++r) f.bits.set(core::kFactRingSeenRecently + r);
    if (s.contains("unseen_rings")) {
      if (!s["unseen_rings"].is_array()) fail(where, "\"unseen_rings\" must be an array of ring names");
      for (const json& r : s["unseen_rings"]) f.bits.set(core::kFactRingSeenRecently + ring(r, "unseen_rings"), false);
    }
    // The rings whose grasp attempts reached the ontology's maximum (optional, none by default).
    if (s.contains("attempts_exhausted")) {
      if (!s["attempts_exhausted"].is_array()) fail(where, "\"attempts_exhausted\" must be an array of ring names");
      for (const json& r : s["attempts_exhausted"]) f.bits.set(core::kFactRingExhausted + ring(r, "attempts_exhausted"));
    }
    for (int r : seq)
      if (!on[static_cast<std::size_t>(r)]) {
        f.bits.set(core::kFactNextRing + r);
        break;
      }
    out.push_back(std::move(sit));
  }
  return out;
}

std::vector<Situation> read_situations(const std::string& path, const CompiledKnowledge& k) {
  return parse_situations(io::read_input_file(path, "cannot open the situations file"), path, k);
}

}  // namespace surgauto::knowledge
