// Session replay (replay.hpp).
#include "surgauto/session/replay.hpp"

#include "surgauto/io/input_error.hpp"
#include "surgauto/io/settings_text.hpp"
#include "surgauto/knowledge/ontology_reader.hpp"
#include "surgauto/knowledge/rule_compiler.hpp"

namespace surgauto::session {

namespace {
constexpr const char* kDmpSuffix = ".dmp.json";
bool is_gesture_blob(const std::string& key) {
  const std::string suffix = kDmpSuffix;
  return key.size() > suffix.size() && key.compare(key.size() - suffix.size(), suffix.size(), suffix) == 0;
}
}  // namespace

void put_config_blobs(Session& s, const config::ControllerTexts& t, const core::ControllerSettings& settings) {
  for (const auto& [name, text] : t.gestures) s.blobs[name + kDmpSuffix] = text;
  s.blobs["ontology.owx"] = t.ontology;
  s.blobs["settings"] = io::format_settings(settings);
}

config::ControllerTexts controller_texts_from_session(const Session& s) {
  for (const char* k : {"ontology.owx", "settings"})
    if (!s.blobs.count(k)) throw io::InputError("session", 0, 0, std::string("the session has no '") + k + "' blob");
  config::ControllerTexts t;
  t.ontology = s.blobs.at("ontology.owx");
  for (const auto& [key, text] : s.blobs)
    if (is_gesture_blob(key)) {
      const std::string name = key.substr(0, key.size() - std::string(kDmpSuffix).size());
      t.gestures[name] = text;
      t.gesture_files[name] = "session blob '" + key + "'";
    }
  return t;
}

core::ControllerConfig controller_config_from_session(const Session& s) {
  return config::config_from_texts(controller_texts_from_session(s), s.blobs.at("settings"));
}

std::vector<std::string> session_action_names(const Session& s) {
  const config::ControllerTexts t = controller_texts_from_session(s);
  return knowledge::compile_rules(knowledge::read_ontology_text(t.ontology, "session blob 'ontology.owx'")).action_names;
}

void replay_session(const Session& session,
                    const std::function<void(std::size_t tick, const core::Controller& controller, const core::ControllerOutput& out)>& each) {
  const core::ControllerConfig cfg = controller_config_from_session(session);
  core::Controller controller;
  const core::Status s = controller.configure(cfg);
  if (s != core::Status::kOk)
    throw io::InputError("session", 0, 0, std::string("controller configuration rejected: ") + core::status_name(s) + " (" +
                                              controller.config_error().field + ": " + controller.config_error().reason + ")");
  core::ControllerOutput o;
  for (std::size_t k = 0; k < session.ticks.size(); ++k) {
    controller.step(input_of(session, session.ticks[k]), o);
    each(k, controller, o);
  }
}

std::vector<std::string> replay_session(const Session& session) {
  const std::vector<std::string> actions = session_action_names(session);
  std::vector<std::string> out;
  out.reserve(session.ticks.size());
  replay_session(session, [&](std::size_t, const core::Controller&, const core::ControllerOutput& o) { out.push_back(format_output(o, actions)); });
  return out;
}

OutputDiff compare_outputs(const std::vector<std::string>& lines, const std::string& golden) {
  OutputDiff d;
  const auto& names = output_field_names();
  std::size_t pos = 0, line = 0;
  for (const auto& l : lines) {
    ++line;
    if (pos >= golden.size()) {
      d.line = line;
      d.message = "the golden outputs end at line " + std::to_string(line - 1) + "; the replay has " + std::to_string(lines.size()) + " ticks";
      return d;
    }
    std::size_t e = golden.find('\n', pos);
    if (e == std::string::npos) e = golden.size();
    const std::string g = golden.substr(pos, e - pos);
    pos = e + 1;
    if (g == l) continue;
    std::size_t a = 0, b = 0, field = 0;
    std::string fa, fb;
    while (true) {
      const std::size_t ea = l.find(' ', a), eb = g.find(' ', b);
      fa = l.substr(a, ea == std::string::npos ? std::string::npos : ea - a);
      fb = g.substr(b, eb == std::string::npos ? std::string::npos : eb - b);
      if (fa != fb || ea == std::string::npos || eb == std::string::npos) break;
      a = ea + 1;
      b = eb + 1;
      ++field;
    }
    d.line = line;
    d.field = field < names.size() ? names[field] : "?";
    d.replay_value = fa;
    d.golden_value = fb;
    d.tick = l.substr(0, l.find(' '));
    d.message = "differs at line " + std::to_string(line) + " (time " + d.tick + " ns), field " + d.field + ": replay '" + fa +
                "', golden '" + fb + "'";
    return d;
  }
  if (pos < golden.size()) {
    d.line = line + 1;
    d.message = "the golden outputs have more lines than the " + std::to_string(lines.size()) + " replayed ticks";
  }
  return d;
}

}  // namespace surgauto::session
