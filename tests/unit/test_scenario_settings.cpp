// The scenario's settings: key and --set: overrides of the controller settings, checked on reading
// with the file and line, applied over the board's settings, kept through format_scenario (what a
// failed Monte Carlo episode writes), and nothing written without them.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "scenario.hpp"
#include "surgauto/io/input_error.hpp"

namespace {

using namespace surgauto;

std::string paper_text() {
  std::ifstream in(std::string(SURGAUTO_FIXTURES_DIR) + "/tasks/peg_and_ring/scenes/paper.yaml");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int lines_of(const std::string& t) {
  int n = 0;
  for (char c : t) n += c == '\n';
  return n;
}

TEST(ScenarioSettings, OverridesApplyAndRoundTrip) {
  const std::string text = paper_text() + "settings:\n  obstacles.hand_radius: 0\n  motion.start_position: [0.41, 0.02, 0.31]\n";
  const harness::Scenario s = harness::parse_scenario(text, "s.yaml");
  ASSERT_EQ(s.settings.size(), 2u);
  EXPECT_EQ(s.settings[0].name, "obstacles.hand_radius");
  EXPECT_EQ(s.settings[0].line, lines_of(paper_text()) + 2);
  core::ControllerSettings cs{};
  ASSERT_GT(cs.obstacles.hand_radius, 0.0);
  harness::apply_settings(s.settings, cs, "s.yaml");
  EXPECT_EQ(cs.obstacles.hand_radius, 0.0);
  EXPECT_EQ(cs.motion.start_position, core::Vec3(0.41, 0.02, 0.31));
  // Everything else as it was.
  core::ControllerSettings d{};
  EXPECT_EQ(cs.obstacles.hand_half_span, d.obstacles.hand_half_span);
  EXPECT_EQ(cs.limits.max_speed, d.limits.max_speed);
  // Written and read back: the same overrides.
  const std::string written = harness::format_scenario(s);
  const harness::Scenario back = harness::parse_scenario(written, "again.yaml");
  ASSERT_EQ(back.settings.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back.settings[i].name, s.settings[i].name);
    EXPECT_EQ(back.settings[i].value, s.settings[i].value);
  }
  EXPECT_EQ(harness::format_scenario(harness::parse_scenario(paper_text(), "p.yaml")).find("settings:"), std::string::npos);
}

TEST(ScenarioSettings, BadOverridesNameTheFileAndLine) {
  const int base = lines_of(paper_text());
  auto error_of = [](const std::string& text) -> std::string {
    try {
      harness::parse_scenario(text, "bad.yaml");
    } catch (const io::InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error_of(paper_text() + "settings:\n  motion.nope: 1\n"),
            "bad.yaml:" + std::to_string(base + 2) +
                ": settings: unknown setting 'motion.nope' (the names are those of a session's settings, e.g. obstacles.hand_radius)");
  const std::string kind = error_of(paper_text() + "settings:\n  obstacles.hand_radius: wide\n");
  EXPECT_EQ(kind.rfind("bad.yaml:" + std::to_string(base + 2) + ": settings (obstacles.hand_radius): ", 0), 0u) << kind;
  EXPECT_NE(kind.find("'wide' is not a number"), std::string::npos) << kind;
  EXPECT_NE(error_of(paper_text() + "settings: [1, 2]\n").find("settings: expected a mapping"), std::string::npos);
  EXPECT_NE(error_of(paper_text() + "settings:\n  motion.start_position: [0.4, 0.1]\n").find("motion.start_position"), std::string::npos);
}

TEST(ScenarioSettings, CommandLineOverrides) {
  const harness::SettingOverride o = harness::parse_setting_override("motion.start_position=0.4,0.1,0.3");
  EXPECT_EQ(o.name, "motion.start_position");
  EXPECT_EQ(o.value, "0.4 0.1 0.3");
  core::ControllerSettings cs{};
  harness::apply_settings({o}, cs, "--set");
  EXPECT_EQ(cs.motion.start_position, core::Vec3(0.4, 0.1, 0.3));
  for (const char* bad : {"motion.start_position", "=1", "x="}) EXPECT_THROW(harness::parse_setting_override(bad), io::InputError) << bad;
}

}  // namespace
