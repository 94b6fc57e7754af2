// The controller's settings as text (io/settings_text.hpp): every setting of visit_settings()
// round-trips exactly, a change of any one of them changes the text (so a changed default shows as
// a changed session header), and malformed text names the line and the setting.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <type_traits>

#include "surgauto/io/input_error.hpp"
#include "surgauto/io/settings_text.hpp"

using namespace surgauto;

namespace {

// Changes one value of any setting kind to something else that round-trips.
template <class T>
void perturb(T& v) {
  using U = std::remove_cv_t<T>;
  if constexpr (std::is_same_v<U, double>) v = v * 1.5 + 0.1234567890123;
  else if constexpr (std::is_same_v<U, bool>) v = !v;
  else if constexpr (std::is_enum_v<U>) v = static_cast<U>(static_cast<int>(v) + 1);
  else if constexpr (std::is_integral_v<U>) v = v + 7;
  else if constexpr (std::is_same_v<U, core::Vec3>) v.y() += 1.0 / 3.0;
  else v[1] += 1;  // ring arrays (ids, lengths)
}

TEST(Settings, DefaultsRoundTripExactly) {
  const core::ControllerSettings s;
  const std::string text = io::format_settings(s);
  EXPECT_EQ(io::format_settings(io::parse_settings(text, "settings")), text);
  // One line per setting, each name once.
  std::set<std::string> names;
  int n = 0;
  core::visit_settings(s, [&](const char* name, const auto&) {
    names.insert(name);
    ++n;
  });
  EXPECT_EQ(static_cast<int>(names.size()), n);
  EXPECT_EQ(static_cast<int>(std::count(text.begin(), text.end(), '\n')), n);
}

TEST(Settings, EverySettingChangesTheTextAndRoundTrips) {
  const core::ControllerSettings base;
  const std::string base_text = io::format_settings(base);
  int index = 0, total = 0;
  core::visit_settings(base, [&](const char*, const auto&) { ++total; });
  for (int k = 0; k < total; ++k) {
    core::ControllerSettings s = base;
    std::string name;
    index = 0;
    core::visit_settings(s, [&](const char* n, auto& v) {
      if (index++ == k) {
        perturb(v);
        name = n;
      }
    });
    const std::string text = io::format_settings(s);
    EXPECT_NE(text, base_text) << name << ": a change of this setting would not show in a session";
    EXPECT_EQ(io::format_settings(io::parse_settings(text, "settings")), text) << name;
  }
}

void expect_error(const std::string& text, const std::string& where, const std::string& what) {
  try {
    io::parse_settings(text, "s.txt");
    FAIL() << "no error";
  } catch (const io::InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(where, 0), 0u) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

TEST(Settings, MalformedTextNamesTheLineAndTheSetting) {
  const std::string good = io::format_settings(core::ControllerSettings{});
  const std::string first = good.substr(0, good.find('\n') + 1);  // control_period_ns 1000000
  const std::string rest = good.substr(first.size());
  expect_error(rest, "s.txt:", "'control_period_ns' is missing");
  expect_error(good + "speed 3\n", "s.txt:", "unknown setting 'speed'");
  expect_error(good + first, "s.txt:", "given twice");
  expect_error("control_period_ns 1.5\n" + rest, "s.txt:1:", "control_period_ns: '1.5' is not an integer");
  expect_error("control_period_ns\n" + rest, "s.txt:1:", "expected 1 value(s), found 0");
  std::string bad_vec = good;
  const std::size_t at = bad_vec.find("motion.start_position ");
  bad_vec.replace(at, bad_vec.find('\n', at) - at, "motion.start_position 0.4 x 0.3");
  expect_error(bad_vec, "s.txt:", "'x' is not a number");
}


TEST(Settings, APerRingArrayTakesOneToCapacityValuesAndKeepsTheRest) {
  const std::string good = io::format_settings(core::ControllerSettings{});
  auto with_line = [&](const std::string& key, const std::string& values) {
    std::string t = good;
    const std::size_t at = t.find("\n" + key + " ") + 1;
    t.replace(at, t.find('\n', at) - at, key + values);
    return t;
  };
  // Four values (a settings file written when the capacity was 4 rings): the rest keep the defaults.
  const core::ControllerSettings s = io::parse_settings(with_line("task.ring_major_radius", " 0.02 0.025 0.03 0.035"), "s.txt");
  EXPECT_EQ(s.task.ring_major_radius[0], 0.02);
  EXPECT_EQ(s.task.ring_major_radius[3], 0.035);
  EXPECT_EQ(s.task.ring_major_radius[core::kMaxRings - 1], core::ControllerSettings{}.task.ring_major_radius[core::kMaxRings - 1]);
  EXPECT_EQ(io::parse_settings(with_line("task.sequence", " 2 0 1"), "s.txt").task.sequence[0], 2);
  // None, or more than kMaxRings, is refused with the line.
  expect_error(with_line("task.sequence", ""), "s.txt:", "task.sequence: expected 1 .. 8 value(s), found 0");
  expect_error(with_line("task.sequence", " 0 1 2 3 4 5 6 7 8"), "s.txt:", "task.sequence: expected 1 .. 8 value(s), found 9");
}
TEST(Settings, TextWithoutTheStageSettingsReadsAsOneStage) {
  // Sessions of format 4 were recorded before the stages: their settings lack those lines.
  const std::string good = io::format_settings(core::ControllerSettings{});
  std::string old;
  std::istringstream in(good);
  int dropped = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("task.stage_count ", 0) == 0 || line.rfind("task.peg_colour_stage", 0) == 0) {
      ++dropped;
      continue;
    }
    old += line + "\n";
  }
  EXPECT_EQ(dropped, 4);
  const core::ControllerSettings s = io::parse_settings(old, "old.txt");
  EXPECT_EQ(s.task.stage_count, 1);
  EXPECT_EQ(io::format_settings(s), good);
  // Any other missing setting is still an error.
  expect_error(old.substr(old.find('\n') + 1), "s.txt:", "'control_period_ns' is missing");
}

TEST(Settings, TextWithoutTheHandMarginReadsAsNone) {
  // Sessions recorded before obstacles.hand_margin ran with none: absent, it is 0, not the default.
  const std::string good = io::format_settings(core::ControllerSettings{});
  const std::size_t at = good.find("obstacles.hand_margin ");
  ASSERT_NE(at, std::string::npos);
  const std::string old = good.substr(0, at) + good.substr(good.find('\n', at) + 1);
  ASSERT_GT(core::ControllerSettings{}.obstacles.hand_margin, 0.0);
  const core::ControllerSettings s = io::parse_settings(old, "old.txt");
  EXPECT_EQ(s.obstacles.hand_margin, 0.0);
  core::ControllerSettings expected;
  expected.obstacles.hand_margin = 0.0;
  EXPECT_EQ(io::format_settings(s), io::format_settings(expected));
  // Given, it is read.
  EXPECT_EQ(io::parse_settings(good, "new.txt").obstacles.hand_margin, core::ControllerSettings{}.obstacles.hand_margin);
}

}  // namespace
