// Controller settings as text (settings_text.hpp).
#include "surgauto/io/settings_text.hpp"

#include <charconv>
#include <map>
#include <type_traits>
#include <vector>

#include "surgauto/io/input_error.hpp"
#include "surgauto/io/number_format.hpp"

namespace surgauto::io {
namespace {

template <class T>
constexpr bool kIsRingArray = std::is_same_v<std::remove_cv_t<T>, std::array<int32_t, core::kMaxRings>>;
template <class T>
constexpr bool kIsRingLengths = std::is_same_v<std::remove_cv_t<T>, std::array<double, core::kMaxRings>>;

template <class T>
void append_value(std::string& out, const T& v) {
  using U = std::remove_cv_t<T>;
  if constexpr (std::is_same_v<U, double>) {
    out += ' ';
    append_double(out, v);
  } else if constexpr (std::is_same_v<U, bool>) {
    out += v ? " 1" : " 0";
  } else if constexpr (std::is_enum_v<U>) {
    out += ' ' + std::to_string(static_cast<int64_t>(v));
  } else if constexpr (std::is_integral_v<U>) {
    out += ' ' + std::to_string(v);
  } else if constexpr (std::is_same_v<U, core::Vec3>) {
    for (int i = 0; i < 3; ++i) append_value(out, v[i]);
  } else {
    static_assert(kIsRingArray<U> || kIsRingLengths<U>, "a setting of a kind settings_text does not know");
    for (const auto x : v) append_value(out, x);
  }
}

bool parse_integer(const std::string& s, int64_t& v) {
  const char* b = s.data();
  const auto r = std::from_chars(b, b + s.size(), v);
  return r.ec == std::errc() && r.ptr == b + s.size();
}

struct Line {
  int64_t number = 0;
  std::vector<std::string> fields;  ///< the values after the name
};

template <class T>
void read_value(T& v, const Line& line, const std::string& name, const std::string& key) {
  using U = std::remove_cv_t<T>;
  std::size_t want = 1;
  if constexpr (std::is_same_v<U, core::Vec3>) want = 3;
  // A per-ring array takes 1 .. kMaxRings values; the entries not given keep their value.
  constexpr bool per_ring = kIsRingArray<U> || kIsRingLengths<U>;
  if constexpr (per_ring) want = core::kMaxRings;
  if (per_ring ? (line.fields.empty() || line.fields.size() > want) : line.fields.size() != want)
    throw InputError(name, line.number, 0, key + (per_ring ? ": expected 1 .. " : ": expected ") + std::to_string(want) + " value(s), found " +
                                               std::to_string(line.fields.size()));
  auto integer = [&](const std::string& s, int64_t lo, int64_t hi) {
    int64_t x = 0;
    if (!parse_integer(s, x) || x < lo || x > hi) throw InputError(name, line.number, 0, key + ": '" + s + "' is not an integer in range");
    return x;
  };
  auto number = [&](const std::string& s) {
    double x = 0;
    if (!parse_double(s, x)) throw InputError(name, line.number, 0, key + ": '" + s + "' is not a number");
    return x;
  };
  if constexpr (std::is_same_v<U, double>) {
    v = number(line.fields[0]);
  } else if constexpr (std::is_same_v<U, bool>) {
    v = integer(line.fields[0], 0, 1) != 0;
  } else if constexpr (std::is_enum_v<U>) {
    v = static_cast<U>(integer(line.fields[0], INT32_MIN, INT32_MAX));
  } else if constexpr (std::is_same_v<U, int32_t>) {
    v = static_cast<int32_t>(integer(line.fields[0], INT32_MIN, INT32_MAX));
  } else if constexpr (std::is_same_v<U, int64_t>) {
    v = integer(line.fields[0], INT64_MIN, INT64_MAX);
  } else if constexpr (std::is_same_v<U, core::Vec3>) {
    for (int i = 0; i < 3; ++i) v[i] = number(line.fields[static_cast<std::size_t>(i)]);
  } else if constexpr (kIsRingLengths<U>) {
    for (std::size_t i = 0; i < line.fields.size(); ++i) v[i] = number(line.fields[i]);
  } else {
    for (std::size_t i = 0; i < line.fields.size(); ++i) v[i] = static_cast<int32_t>(integer(line.fields[i], INT32_MIN, INT32_MAX));
  }
}

}  // namespace

std::string format_settings(const core::ControllerSettings& settings) {
  std::string out;
  core::visit_settings(settings, [&](const char* key, const auto& value) {
    out += key;
    append_value(out, value);
    out += '\n';
  });
  return out;
}

core::ControllerSettings parse_settings(const std::string& text, const std::string& name) {
  std::map<std::string, Line> lines;
  int64_t number = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t e = text.find('\n', pos);
    if (e == std::string::npos) e = text.size();
    const std::string raw = text.substr(pos, e - pos);
    pos = e + 1;
    ++number;
    std::vector<std::string> f;
    std::size_t p = 0;
    while (p < raw.size()) {
      while (p < raw.size() && raw[p] == ' ') ++p;
      std::size_t q = raw.find(' ', p);
      if (q == std::string::npos) q = raw.size();
      if (q > p) f.push_back(raw.substr(p, q - p));
      p = q;
    }
    if (f.empty()) continue;
    const std::string key = f.front();
    if (lines.count(key)) throw InputError(name, number, 0, "setting '" + key + "' given twice (first on line " +
                                                                std::to_string(lines[key].number) + ")");
    lines[key] = Line{number, std::vector<std::string>(f.begin() + 1, f.end())};
  }
  core::ControllerSettings s;
  std::size_t used = 0;
  core::visit_settings(s, [&](const char* key, auto& value) {
    const auto it = lines.find(key);
    // The stages came after sessions of format 4 were recorded: absent, they keep their defaults
    // (one stage), which is what those sessions ran with.
    const std::string k = key;
    if (it == lines.end() && (k == "task.stage_count" || k.rfind("task.peg_colour_stage", 0) == 0)) return;
    // The hand's margin came later still: absent, it is 0, what those sessions ran with.
    if (it == lines.end() && k == "obstacles.hand_margin") {
      s.obstacles.hand_margin = 0.0;
      return;
    }
    if (it == lines.end()) throw InputError(name, 0, 0, std::string("setting '") + key + "' is missing");
    read_value(value, it->second, name, key);
    ++used;
  });
  if (used != lines.size()) {
    std::map<std::string, bool> known;
    core::visit_settings(s, [&](const char* key, auto&) { known[key] = true; });
    for (const auto& [key, line] : lines)
      if (!known.count(key)) throw InputError(name, line.number, 0, "unknown setting '" + key + "'");
  }
  return s;
}

}  // namespace surgauto::io
