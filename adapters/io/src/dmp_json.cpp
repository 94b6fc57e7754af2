#include "surgauto/io/dmp_json.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "surgauto/io/input_error.hpp"
#include "surgauto/io/read_file.hpp"

namespace surgauto::io {
namespace {

using nlohmann::json;

json vec(const core::Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

struct Reader {
  const std::string& name;
  [[noreturn]] void fail(const std::string& what) const { throw InputError(name, 0, 0, what); }
  const json& at(const json& j, const char* key, const char* where = "") const {
    const auto it = j.find(key);
    if (it == j.end()) fail(std::string("missing key '") + where + key + "'");
    return *it;
  }
  double number(const json& j, const std::string& key) const {
    if (!j.is_number()) fail("'" + key + "' must be a number");
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail("'" + key + "' must be finite");
    return v;
  }
  core::Vec3 vec3(const json& j, const std::string& key) const {
    if (!j.is_array() || j.size() != 3) fail("'" + key + "' must be an array of 3 numbers");
    return {number(j[0], key), number(j[1], key), number(j[2], key)};
  }
  /// [w, x, y, z], finite, norm >= 1e-6; kept as written (not normalised: the round trip is exact).
  core::Quat quat(const json& j, const std::string& key) const {
    if (!j.is_array() || j.size() != 4) fail("'" + key + "' must be an array of 4 numbers (w, x, y, z)");
    const core::Quat q(number(j[0], key), number(j[1], key), number(j[2], key), number(j[3], key));
    if (!(q.norm() >= 1e-6)) fail("'" + key + "' is a zero quaternion (norm below 1e-6): it names no orientation");
    return q;
  }
  /// basis_count rows of 3 numbers.
  void weights(const json& w, const std::string& key, int64_t count, core::DmpWeights& out) const {
    if (!w.is_array() || static_cast<int64_t>(w.size()) != count)
      fail("'" + key + "' must be an array of basis_count (" + std::to_string(count) + ") rows");
    for (int64_t i = 0; i < count; ++i) {
      const core::Vec3 row = vec3(w[static_cast<std::size_t>(i)], key + "[" + std::to_string(i) + "]");
      out.row(static_cast<Eigen::Index>(i)) = row.transpose();
    }
  }
  void only_keys(const json& j, const std::set<std::string>& keys, const std::string& where) const {
    for (const auto& [k, v] : j.items())
      if (!keys.count(k)) fail("unknown key '" + where + k + "'");
  }
};

json quat(const core::Quat& q) { return json::array({q.w(), q.x(), q.y(), q.z()}); }

json weight_rows(const core::DmpWeights& w, int count) {
  json rows = json::array();
  for (int i = 0; i < count; ++i) rows.push_back(json::array({w(i, 0), w(i, 1), w(i, 2)}));
  return rows;
}

}  // namespace

std::string format_dmp(const DmpFile& f) {
  const core::DmpModel& m = f.model;
  json j;
  j["format"] = "surgauto.dmp";
  j["version"] = kDmpFormatVersion;
  j["gesture"] = f.gesture;
  j["alpha"] = m.params.alpha;
  j["stiffness"] = vec(m.params.stiffness);
  j["tolerance"] = m.params.tolerance;
  j["orientation_stiffness"] = m.params.orientation_stiffness;
  j["orientation_tolerance"] = m.params.orientation_tolerance;
  j["orientation_floor"] = m.params.orientation_floor;
  j["goal_alpha"] = m.params.goal_alpha;
  j["basis_count"] = m.params.basis_count;
  j["invariance"] = m.params.invariance == core::Invariance::kSimilarity ? "similarity"
                    : m.params.invariance == core::Invariance::kHeading  ? "heading"
                                                                         : "none";
  j["reference_direction"] = vec(m.reference_direction);
  j["mean_start"] = vec(m.mean_start);
  j["mean_goal"] = vec(m.mean_goal);
  j["mean_duration"] = m.mean_duration;
  j["demo_count"] = m.demo_count;
  j["fit_rms"] = f.fit_rms;
  j["weights"] = weight_rows(m.weights, m.params.basis_count);
  if (m.has_orientation) {
    json o;
    o["mean_start"] = quat(m.mean_start_orientation);
    o["mean_goal"] = quat(m.mean_goal_orientation);
    o["fit_rms"] = f.orientation_fit_rms;
    o["weights"] = weight_rows(m.orientation_weights, m.params.basis_count);
    j["orientation"] = std::move(o);
  }
  return j.dump(1) + "\n";
}

DmpFile parse_dmp(const std::string& text, const std::string& name) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    // Place the error by the byte offset nlohmann reports (1-based, just past the culprit).
    int64_t line = 1, col = 1;
    for (std::size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') { ++line; col = 1; } else { ++col; }
    }
    throw InputError(name, line, col, std::string("not valid JSON: ") + e.what());
  } catch (const json::exception& e) {  // out_of_range: a number beyond a double, no offset given
    throw InputError(name, io::line_of(text, io::quoted_token(e.what())), 0, std::string("not valid JSON: ") + e.what());
  }
  const Reader r{name};
  if (!j.is_object()) r.fail("expected a JSON object");
  static const std::set<std::string> kKeysV1 = {"format", "version", "gesture", "alpha", "stiffness", "tolerance",
                                                "basis_count", "invariance", "reference_direction", "mean_start",
                                                "mean_goal", "mean_duration", "demo_count", "fit_rms", "weights"};
  static const std::set<std::string> kKeysV2 = [] {
    std::set<std::string> k = kKeysV1;
    k.insert({"orientation_stiffness", "orientation_tolerance", "orientation_floor", "goal_alpha", "orientation"});
    return k;
  }();
  if (!j.contains("version")) r.fail("missing key 'version'");
  const json& ver = j["version"];
  // Compare as JSON numbers: get<int>() of 4294967297 would wrap to 1.
  const bool v1 = ver.is_number_integer() && ver == 1, v2 = ver.is_number_integer() && ver == 2;
  if (!v1 && !v2)
    r.fail("unsupported version " + ver.dump() + " (this program reads versions 1 and 2)");
  for (const auto& [k, v] : j.items())
    if (!(v2 ? kKeysV2 : kKeysV1).count(k))
      r.fail("unknown key '" + k + "'" + (v1 && kKeysV2.count(k) ? " (a version 2 key in a version 1 file)" : ""));
  if (r.at(j, "format") != "surgauto.dmp") r.fail("'format' must be \"surgauto.dmp\"");
  DmpFile f;
  if (j.contains("gesture")) {
    if (!j["gesture"].is_string()) r.fail("'gesture' must be a string");
    f.gesture = j["gesture"].get<std::string>();
  }
  core::DmpParams p;
  p.alpha = r.number(r.at(j, "alpha"), "alpha");
  p.stiffness = r.vec3(r.at(j, "stiffness"), "stiffness");
  p.tolerance = r.number(r.at(j, "tolerance"), "tolerance");
  // Version 2's orientation parameters: optional (DmpParams' defaults).
  for (auto [key, field] : {std::pair{"orientation_stiffness", &p.orientation_stiffness},
                            std::pair{"orientation_tolerance", &p.orientation_tolerance},
                            std::pair{"orientation_floor", &p.orientation_floor}, std::pair{"goal_alpha", &p.goal_alpha}})
    if (j.contains(key)) *field = r.number(j[key], key);
  const json& bc = r.at(j, "basis_count");
  if (!bc.is_number_integer()) r.fail("'basis_count' must be an integer");
  const auto count = bc.get<int64_t>();
  if (count > core::kMaxBasis)
    r.fail("'basis_count' " + std::to_string(count) + " exceeds the capacity of " + std::to_string(core::kMaxBasis));
  if (count < 2) r.fail("'basis_count' must be at least 2");
  p.basis_count = static_cast<int>(count);
  const json& inv = r.at(j, "invariance");
  if (inv == "similarity") p.invariance = core::Invariance::kSimilarity;
  else if (inv == "heading") p.invariance = core::Invariance::kHeading;
  else if (inv == "none") p.invariance = core::Invariance::kNone;
  else r.fail("'invariance' must be \"heading\", \"similarity\" or \"none\"");
  const core::Status s = f.model.configure(p);
  if (s != core::Status::kOk)
    r.fail(std::string("parameters rejected (") + core::status_name(s) +
           "): alpha > 0, stiffness > 0 (isotropic for similarity and heading), 0 < tolerance < 1, "
           "orientation_stiffness > 0, 0 < orientation_tolerance < 1, orientation_floor > 0, goal_alpha >= 0");
  f.model.reference_direction = r.vec3(r.at(j, "reference_direction"), "reference_direction");
  if (std::abs(f.model.reference_direction.norm() - 1.0) > 1e-9) r.fail("'reference_direction' must be a unit vector");
  f.model.mean_start = r.vec3(r.at(j, "mean_start"), "mean_start");
  f.model.mean_goal = r.vec3(r.at(j, "mean_goal"), "mean_goal");
  f.model.mean_duration = r.number(r.at(j, "mean_duration"), "mean_duration");
  if (!(f.model.mean_duration > 0)) r.fail("'mean_duration' must be > 0");
  const json& dc = r.at(j, "demo_count");
  if (!dc.is_number_integer() || dc.get<int64_t>() < 0) r.fail("'demo_count' must be a non-negative integer");
  f.model.demo_count = static_cast<int>(dc.get<int64_t>());
  if (j.contains("fit_rms")) f.fit_rms = r.number(j["fit_rms"], "fit_rms");
  r.weights(r.at(j, "weights"), "weights", count, f.model.weights);
  if (j.contains("orientation")) {
    const json& o = j["orientation"];
    if (!o.is_object()) r.fail("'orientation' must be an object");
    r.only_keys(o, {"mean_start", "mean_goal", "fit_rms", "weights"}, "orientation.");
    f.model.mean_start_orientation = r.quat(r.at(o, "mean_start", "orientation."), "orientation.mean_start");
    f.model.mean_goal_orientation = r.quat(r.at(o, "mean_goal", "orientation."), "orientation.mean_goal");
    if (o.contains("fit_rms")) f.orientation_fit_rms = r.number(o["fit_rms"], "orientation.fit_rms");
    r.weights(r.at(o, "weights", "orientation."), "orientation.weights", count, f.model.orientation_weights);
    f.model.has_orientation = true;
  }
  return f;
}

DmpFile read_dmp(const std::string& path) {
  return parse_dmp(io::read_input_file(path), path);
}

void write_dmp(const std::string& path, const DmpFile& file) {
  std::ofstream out(path, std::ios::binary);
  if (!out || !(out << format_dmp(file))) throw InputError(path, 0, 0, "cannot write file");
}

}  // namespace surgauto::io
