// Scenario files (harness/src/scenario.hpp): bad files name the file, line and key.
#include <gtest/gtest.h>

#include "scenario.hpp"
#include "simulation.hpp"
#include "surgauto/io/input_error.hpp"

using namespace surgauto;
using namespace surgauto::harness;

namespace {

void expect_scenario_error(const std::string& yaml, const std::string& where, const std::string& what) {
  try {
    parse_scenario(yaml, "s.yaml");
    FAIL() << "no error for: " << yaml;
  } catch (const io::InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(where, 0), 0u) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

const char* const kBoard =
    "board:\n"
    "  pegs: [{colour: red, base: [0.5, 0.2]}, {colour: blue, base: [0.6, -0.2]}]\n"
    "  rings: [{colour: red, centre: [0.4, 0.1]}, {colour: blue, centre: [0.4, -0.1]}]\n";

TEST(Scenario, BadFilesNameFileLineAndKey) {
  const std::string b = kBoard;
  EXPECT_NO_THROW(parse_scenario(b + "sequence: [blue, red]\n", "s.yaml"));
  expect_scenario_error(b + "sequence: [blue, red]\nspeed: 3\n", "s.yaml:5:1:", "unknown key 'speed'");
  expect_scenario_error(b + "sequence: [blue, green]\n", "s.yaml:4:", "no green ring");
  expect_scenario_error(b + "sequence: [blue]\n", "s.yaml:4:", "every ring once");
  expect_scenario_error(b + "rates: {camera_hz: 500}\n", "s.yaml:4:", "out of range");
  expect_scenario_error(b + "rates: {robot_hz: 100}\n", "s.yaml:4:", "out of range");
  expect_scenario_error(b + "faults:\n  - {type: teleport}\n", "s.yaml:5:", "unknown type 'teleport'");
  expect_scenario_error(b + "faults:\n  - {type: move_ring, at: 1}\n", "s.yaml:5:", "by: expected [dx, dy]");
  expect_scenario_error(b + "faults:\n  - {type: missed_cycles, from: 1, to: 2, every: 3, length: 3}\n", "s.yaml:5:",
                        "length must be below every");
  expect_scenario_error(b + "faults:\n  - {type: missed_cycles, from: 1, to: 2}\n", "s.yaml:5:", "needs from, to and every");
  expect_scenario_error(b + "time_limit: .nan\n", "s.yaml:4:", "finite");
  expect_scenario_error("board:\n  rings: [{colour: red, centre: [0.4, 0.1]}]\n", "s.yaml:", "has no peg");
  expect_scenario_error("board: [1, 2\n", "s.yaml:", "YAML syntax");
}

TEST(Scenario, AnyFileThatParsesFormatsToAFixedPoint) {
  // Found by fuzz_scenario: an axis normalised on every read moved by an ulp per round trip.
  const std::string b = std::string(kBoard) + "sequence: [blue, red]\n";
  const std::string tilted = b.substr(0, b.find("centre: [0.4, 0.1]}")) + "centre: [0.4, 0.1], axis: [0, 1, 1]}" +
                             b.substr(b.find("centre: [0.4, 0.1]}") + 19);
  const std::string once = format_scenario(parse_scenario(tilted, "s.yaml"));
  EXPECT_EQ(format_scenario(parse_scenario(once, "s.yaml")), once);
  // Errors other than syntax (a key that is not a scalar) are InputErrors too, with the line.
  expect_scenario_error(b + "rates: {[1]: 2}\n", "s.yaml:5:", "");
  expect_scenario_error("", "s.yaml:1:", "expected a mapping at the top level");
}

TEST(Scenario, APhysicsStepIsReadCheckedAndWrittenBackOnlyWhenGiven) {
  const std::string b = std::string(kBoard) + "sequence: [blue, red]\n";
  const Scenario plain = parse_scenario(b, "s.yaml");
  EXPECT_EQ(plain.physics_step_s, 0.0);
  EXPECT_EQ(format_scenario(plain).find("physics_step_s"), std::string::npos);
  const Scenario pinned = parse_scenario(b + "rates: {robot_hz: 2000, physics_step_s: 0.0005}\n", "s.yaml");
  EXPECT_EQ(pinned.physics_step_s, 0.0005);
  EXPECT_EQ(parse_scenario(format_scenario(pinned), "s.yaml").physics_step_s, 0.0005);
  expect_scenario_error(b + "rates: {physics_step_s: 0.05}\n", "s.yaml:5:", "out of range");
  expect_scenario_error(b + "rates: {physics_step_s: 0}\n", "s.yaml:5:", "out of range");
  expect_scenario_error(b + "rates: {physics_step_s: .nan}\n", "s.yaml:5:", "finite");
}

TEST(Scenario, MissedCyclesParse) {
  const Scenario s = parse_scenario(std::string(kBoard) + "faults:\n  - {type: missed_cycles, from: 1, to: 2, every: 5, length: 2}\n", "s.yaml");
  ASSERT_EQ(s.faults.size(), 1u);
  EXPECT_EQ(s.faults[0].kind, FaultKind::kMissedCycles);
  EXPECT_EQ(s.faults[0].every, 5);
  EXPECT_EQ(s.faults[0].length, 2);
}

}  // namespace

TEST(Scenario, RingTargetsComeFromTheTaskAndAContraryOneIsRefused) {
  // The simulator judges a ring by its target peg: a ring without `target` takes the task's
  // (settings.task.peg_colour, from the ontology's hasTargetPeg); one that says otherwise is an
  // error naming the scenario, the ring and both pegs.
  Scenario sc = paper_scenario();
  core::ControllerSettings s;
  s.task.ring_count = 3;
  s.task.ring_colour = {core::kColourRed, core::kColourGreen, core::kColourBlue, core::kColourYellow};
  s.task.peg_colour = {core::kColourGreen, core::kColourBlue, core::kColourRed, core::kColourYellow};
  Scenario filled = sc;
  apply_task_goals(filled, s);
  for (const scene::Ring& r : filled.board.rings) {
    ASSERT_TRUE(r.target.has_value());
    const scene::Colour want = r.colour == scene::Colour::kRed ? scene::Colour::kGreen
                               : r.colour == scene::Colour::kGreen ? scene::Colour::kBlue : scene::Colour::kRed;
    EXPECT_EQ(*r.target, static_cast<int>(want)) << scene::colour_name(r.colour);
  }
  // The same targets again are accepted; a contrary one is not.
  EXPECT_NO_THROW(apply_task_goals(filled, s));
  Scenario contrary = sc;
  for (scene::Ring& r : contrary.board.rings)
    if (r.colour == scene::Colour::kRed) r.target = static_cast<int>(scene::Colour::kRed);
  try {
    apply_task_goals(contrary, s);
    FAIL() << "a contrary target was accepted";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the red ring's target is the red peg, but the task's ontology puts it on the green peg"),
              std::string::npos) << e.what();
  }
  // A board ring's target is written back and read again.
  const std::string text = scene::format_board(filled.board);
  EXPECT_NE(text.find("target: green"), std::string::npos) << text;
}
