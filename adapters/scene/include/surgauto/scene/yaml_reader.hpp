#pragma once
// Reading YAML with errors that name the file, line, column and key (io::InputError): the
// helper shared by the scene and scenario readers. Unknown keys list what is expected.
#include <cmath>
#include <set>
#include <string>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include "surgauto/io/input_error.hpp"
#include "surgauto/scene/board.hpp"

namespace surgauto::scene {

struct YamlReader {
  const std::string& file;

  [[noreturn]] void fail(const YAML::Node& n, const std::string& what) const {
    const auto m = n.Mark();
    throw io::InputError(file, m.line >= 0 ? m.line + 1 : 0, m.column >= 0 ? m.column + 1 : 0, what);
  }
  /// Every key of the mapping must be one of `allowed`.
  void keys(const YAML::Node& map, const std::string& where, const std::set<std::string>& allowed) const {
    if (!map.IsMap()) fail(map, where + ": expected a mapping");
    for (const auto& kv : map) {
      const std::string k = kv.first.as<std::string>();
      if (!allowed.count(k)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(kv.first, where + ": unknown key '" + k + "' (expected one of: " + list + ")");
      }
    }
  }
  /// A finite number.
  double number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key + ": expected a number");
    double v = 0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, key + ": '" + n.Scalar() + "' is not a number");
    }
    if (!std::isfinite(v)) fail(n, key + ": must be finite, got '" + n.Scalar() + "'");
    return v;
  }
  /// A finite number in [lo, hi].
  double number(const YAML::Node& n, const std::string& key, double lo, double hi) const {
    const double v = number(n, key);
    if (v < lo || v > hi)
      fail(n, key + ": " + n.Scalar() + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
  }
  int integer(const YAML::Node& n, const std::string& key, int lo, int hi) const {
    const double v = number(n, key, lo, hi);
    if (v != std::floor(v)) fail(n, key + ": expected an integer, got " + n.Scalar());
    return static_cast<int>(v);
  }
  double positive(const YAML::Node& n, const std::string& key) const {
    const double v = number(n, key);
    if (!(v > 0)) fail(n, key + ": must be > 0, got " + n.Scalar());
    return v;
  }
  Eigen::Vector3d vec(const YAML::Node& n, const std::string& key, bool allow2, double z_default) const {
    if (!n.IsSequence() || !(n.size() == 3 || (allow2 && n.size() == 2)))
      fail(n, key + (allow2 ? ": expected [x, y] or [x, y, z]" : ": expected [x, y, z]"));
    return {number(n[0], key), number(n[1], key), n.size() == 3 ? number(n[2], key) : z_default};
  }
  Colour colour(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key + ": expected a colour name");
    const auto c = colour_from_name(n.Scalar());
    if (!c) fail(n, key + ": unknown colour '" + n.Scalar() + "' (expected red, green, blue, yellow, cyan, magenta or purple)");
    return *c;
  }
};

}  // namespace surgauto::scene
