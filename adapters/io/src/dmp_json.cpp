#include "surgauto/io/dmp_json.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "surgauto/io/input_error.hpp"

namespace surgauto::io {
namespace {

using nlohmann::json;

json vec(const core::Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

struct Reader {
  const std::string& name;
  [[noreturn]] void fail(const std::string& what) const { throw InputError(name, 0, 0, what); }
  const json& at(const json& j, const char* key) const {
    const auto it = j.find(key);
    if (it == j.end()) fail(std::string("missing key '") + key + "'");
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
};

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
  json w = json::array();
  for (int i = 0; i < m.params.basis_count; ++i) w.push_back(json::array({m.weights(i, 0), m.weights(i, 1), m.weights(i, 2)}));
  j["weights"] = std::move(w);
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
  static const std::set<std::string> kKeys = {"format", "version", "gesture", "alpha", "stiffness", "tolerance",
                                              "basis_count", "invariance", "reference_direction", "mean_start",
                                              "mean_goal", "mean_duration", "demo_count", "fit_rms", "weights"};
  for (const auto& [k, v] : j.items())
    if (!kKeys.count(k)) r.fail("unknown key '" + k + "'");
  if (r.at(j, "format") != "surgauto.dmp") r.fail("'format' must be \"surgauto.dmp\"");
  const json& ver = r.at(j, "version");
  if (!ver.is_number_integer() || ver.get<int>() != kDmpFormatVersion)
    r.fail("unsupported version " + ver.dump() + " (this program reads version " + std::to_string(kDmpFormatVersion) + ")");
  DmpFile f;
  if (j.contains("gesture")) {
    if (!j["gesture"].is_string()) r.fail("'gesture' must be a string");
    f.gesture = j["gesture"].get<std::string>();
  }
  core::DmpParams p;
  p.alpha = r.number(r.at(j, "alpha"), "alpha");
  p.stiffness = r.vec3(r.at(j, "stiffness"), "stiffness");
  p.tolerance = r.number(r.at(j, "tolerance"), "tolerance");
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
           "): alpha > 0, stiffness > 0 (isotropic for similarity), 0 < tolerance < 1");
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
  const json& w = r.at(j, "weights");
  if (!w.is_array() || static_cast<int64_t>(w.size()) != count)
    r.fail("'weights' must be an array of basis_count (" + std::to_string(count) + ") rows");
  for (int i = 0; i < p.basis_count; ++i) {
    const core::Vec3 row = r.vec3(w[i], "weights[" + std::to_string(i) + "]");
    f.model.weights.row(i) = row.transpose();
  }
  return f;
}

DmpFile read_dmp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, 0, "cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_dmp(ss.str(), path);
}

void write_dmp(const std::string& path, const DmpFile& file) {
  std::ofstream out(path, std::ios::binary);
  if (!out || !(out << format_dmp(file))) throw InputError(path, 0, 0, "cannot write file");
}

}  // namespace surgauto::io
