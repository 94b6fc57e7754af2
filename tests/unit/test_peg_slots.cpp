// Pegs that share a colour: a board names them, each takes a perception slot (scene::peg_slots),
// the camera tells them apart by where they stand, the ontology's pegs are the board's of the same
// name, and more colours than peg-and-ring's four are looked for only on a board that has them.
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "surgauto/camera/colour_class.hpp"
#include "surgauto/camera/perceiver.hpp"
#include "surgauto/camera/render.hpp"
#include "surgauto/config/controller_files.hpp"
#include "surgauto/io/input_error.hpp"
#include "surgauto/knowledge/ontology_reader.hpp"
#include "surgauto/knowledge/rule_compiler.hpp"
#include "surgauto/scene/board.hpp"

using namespace surgauto;

namespace {

const std::string kTask = SURGAUTO_FIXTURES_DIR "/tasks/fls_peg_transfer";

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string parse_error(const std::string& yaml) {
  try {
    scene::parse_board(yaml, "b.yaml");
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "";
}

const char* const kMixed = R"(board:
  pegs:
    - {colour: purple, name: a, base: [0.40, 0.10]}
    - {colour: red, base: [0.50, 0.10]}
    - {colour: purple, name: b, base: [0.40, -0.10]}
    - {colour: blue, base: [0.60, 0.0]}
  rings:
    - {colour: red, centre: [0.45, 0.2], target: b}
    - {colour: blue, centre: [0.45, -0.2], target: blue}
)";

TEST(PegSlots, APegOfItsOwnColourKeepsItsColoursSlotAndSharedColoursTakeTheFreeOnesInOrder) {
  const scene::Board b = scene::parse_board(kMixed, "b.yaml");
  ASSERT_EQ(b.pegs.size(), 4u);
  // red -> 0, blue -> 2 (their colours); the purple pegs a, b -> 1, 3 (free, in board order).
  EXPECT_EQ(scene::peg_slots(b), (std::vector<int>{1, 0, 3, 2}));
  EXPECT_EQ(scene::slot_of_peg_name(b, "b"), 3);
  EXPECT_EQ(scene::slot_of_peg(b, "red"), 0);
  EXPECT_EQ(scene::slot_of_peg(b, "purple"), -1) << "a colour two pegs share names neither";
  EXPECT_EQ(scene::slot_of_peg(b, "green"), -1) << "no green peg, and the board is not one peg per colour";
  EXPECT_EQ(scene::peg_in_slot(b, 3)->name, "b");
  EXPECT_EQ(scene::peg_in_slot(b, 5), nullptr);
  EXPECT_EQ(b.rings[0].target, 3);
  EXPECT_EQ(b.rings[1].target, 2);
  EXPECT_EQ(scene::peg_label(b, 3), "peg b");
  EXPECT_EQ(scene::peg_label(b, 2), "the blue peg");
  // A board of one peg per colour: peg i of colour i, as before pegs had names.
  const scene::Board paper = scene::paper_board();
  const std::vector<int> s = scene::peg_slots(paper);
  for (std::size_t i = 0; i < paper.pegs.size(); ++i) EXPECT_EQ(s[i], static_cast<int>(paper.pegs[i].colour));
  // Written and read back with the names and targets.
  const scene::Board again = scene::parse_board(scene::format_board(b), "again.yaml");
  EXPECT_EQ(scene::format_board(again), scene::format_board(b));
  EXPECT_EQ(again.rings[0].target, 3);
}

TEST(PegSlots, ABoardThatCannotTellItsPegsApartIsRefusedSayingWhy) {
  const std::string head = "board:\n  pegs:\n";
  EXPECT_NE(parse_error(head + "    - {colour: purple, base: [0.4, 0.1]}\n    - {colour: purple, name: b, base: [0.4, -0.1]}\n")
                .find("a second purple peg (pegs of one colour need a name each)"),
            std::string::npos);
  EXPECT_NE(parse_error(head + "    - {colour: purple, name: b, base: [0.4, 0.1]}\n    - {colour: red, name: b, base: [0.4, -0.1]}\n")
                .find("a second peg named 'b'"),
            std::string::npos);
  EXPECT_NE(parse_error(head + "    - {colour: purple, name: red, base: [0.4, 0.1]}\n").find("'red' is a colour"), std::string::npos);
  const std::string two = head + "    - {colour: purple, name: a, base: [0.4, 0.1]}\n    - {colour: purple, name: b, base: [0.4, -0.1]}\n";
  EXPECT_NE(parse_error(two + "  rings:\n    - {colour: red, centre: [0.5, 0.0], target: purple}\n").find("several pegs are purple; name one of them"),
            std::string::npos);
  EXPECT_NE(parse_error(two + "  rings:\n    - {colour: red, centre: [0.5, 0.0], target: c}\n").find("no peg named 'c'"), std::string::npos);
  std::string thirteen = head;
  for (int i = 0; i < 13; ++i) thirteen += "    - {colour: purple, name: p" + std::to_string(i) + ", base: [0.4, " + std::to_string(0.05 * i - 0.3) + "]}\n";
  EXPECT_NE(parse_error(thirteen).find("more than 12 pegs"), std::string::npos) << parse_error(thirteen);
}

TEST(PegSlots, ColoursBeyondTheFirstFourAreLookedForOnlyWhenEnabled) {
  const auto cyan = scene::colour_rgb(scene::Colour::kCyan), magenta = scene::colour_rgb(scene::Colour::kMagenta),
             purple = scene::colour_rgb(scene::Colour::kPurple);
  camera::ColourThresholds t;  // peg-and-ring's: red .. yellow
  EXPECT_EQ(camera::classify_colour(cyan[0], cyan[1], cyan[2], t), -1);
  EXPECT_EQ(camera::classify_colour(purple[0], purple[1], purple[2], t), -1);
  t.enabled = 0x7Fu;
  EXPECT_EQ(camera::classify_colour(cyan[0], cyan[1], cyan[2], t), 4);
  EXPECT_EQ(camera::classify_colour(magenta[0], magenta[1], magenta[2], t), 5);
  EXPECT_EQ(camera::classify_colour(purple[0], purple[1], purple[2], t), 6);
  // Each nominal colour, darkened to a third by shading, stays its own (hue does not change).
  for (int c = 0; c < scene::kColourCount; ++c) {
    const auto rgb = scene::colour_rgb(static_cast<scene::Colour>(c));
    EXPECT_EQ(camera::classify_colour(rgb[0] / 3, rgb[1] / 3, rgb[2] / 3, t), c) << scene::colour_name(static_cast<scene::Colour>(c));
  }
  // The windows do not overlap: a hue is at most one colour.
  for (int a = 0; a < 7; ++a)
    for (int b = a + 1; b < 7; ++b) {
      double d = std::abs(t.hue_centre[static_cast<std::size_t>(a)] - t.hue_centre[static_cast<std::size_t>(b)]);
      d = std::min(d, 360.0 - d);
      EXPECT_GT(d, t.hue_half_width[static_cast<std::size_t>(a)] + t.hue_half_width[static_cast<std::size_t>(b)]) << a << " " << b;
    }
}

TEST(PegSlots, TwelvePegsOfOneColourAreEachFoundInTheSlotOfTheBoardsPegWhereTheyStand) {
  const scene::Board board = scene::load_board(kTask + "/scenes/board.yaml");
  const std::vector<int> slots = scene::peg_slots(board);
  ASSERT_EQ(board.pegs.size(), 12u);
  camera::SimScene sim;
  sim.board = board;
  camera::RenderOptions ro;
  ro.seed = 5;
  const camera::Frame f = camera::render(sim, ro);
  camera::Perceiver perceiver(board);
  perceiver.calibrate(f);
  EXPECT_TRUE(perceiver.calibration_complete());
  const core::Percept p = perceiver.perceive(f);
  EXPECT_EQ(p.missing, 0u);
  for (std::size_t i = 0; i < board.pegs.size(); ++i) {
    const core::PegPercept& g = p.pegs[static_cast<std::size_t>(slots[i])];
    ASSERT_TRUE(g.found) << board.pegs[i].name;
    EXPECT_EQ(g.colour, static_cast<int>(scene::Colour::kPurple));
    EXPECT_LT((g.top.head<2>() - board.pegs[i].base.head<2>()).norm(), 0.004) << board.pegs[i].name;
    EXPECT_NEAR(g.top.z(), board.pegs[i].height, 0.004) << board.pegs[i].name;
  }
  for (const auto& r : board.rings) {
    const core::RingPercept& rp = p.rings[static_cast<std::size_t>(r.colour)];
    ASSERT_TRUE(rp.found) << scene::colour_name(r.colour);
    EXPECT_LT((rp.centre - r.centre).norm(), 0.004) << scene::colour_name(r.colour);
  }

  // A peg standing 6 cm from where the board puts it (more than half the 14 cm between two pegs'
  // places, and more than 5 cm) is no peg of the board: its slot stays empty, and it is an unknown object.
  camera::SimScene moved = sim;
  moved.board.pegs[3].base.x() += 0.06;
  const camera::Frame fm = camera::render(moved, ro);
  camera::Perceiver fresh(board);
  const core::Percept pm = fresh.calibrate(fm);
  EXPECT_FALSE(pm.pegs[static_cast<std::size_t>(slots[3])].found);
  EXPECT_TRUE(pm.has(core::kPerceptPegMissing));
  EXPECT_TRUE(pm.has(core::kPerceptUnknownObject));
  EXPECT_FALSE(fresh.calibration_complete());
  for (std::size_t i = 0; i < board.pegs.size(); ++i) {
    if (i == 3) continue;
    EXPECT_TRUE(pm.pegs[static_cast<std::size_t>(slots[i])].found) << board.pegs[i].name;
  }
}

TEST(PegSlots, TheOntologysPegsAreTheBoardsPegsOfTheSameName) {
  const auto k = knowledge::compile_rules(knowledge::read_ontology_text(read(kTask + "/ontology.owx"), "ontology.owx"));
  const scene::Board board = scene::load_board(kTask + "/scenes/board.yaml");
  const core::ControllerSettings s = config::settings_for_board(k, board, {}, "board.yaml");
  ASSERT_EQ(s.task.ring_count, 6);
  ASSERT_EQ(s.task.stage_count, 2);
  for (int i = 0; i < 6; ++i) {
    // ring i (red, green, ... by the ontology's order) goes to peg_r<i+1>, then back to peg_l<i+1>.
    EXPECT_EQ(s.task.peg_colour[static_cast<std::size_t>(i)], scene::slot_of_peg_name(board, "peg_r" + std::to_string(i + 1))) << i;
    EXPECT_EQ(s.task.peg_colour_in(1, i), scene::slot_of_peg_name(board, "peg_l" + std::to_string(i + 1))) << i;
  }
  // A board without the ontology's peg of that name, or with it in another colour, is refused.
  scene::Board renamed = board;
  for (auto& p : renamed.pegs)
    if (p.name == "peg_r3") p.name = "peg_x";
  try {
    config::settings_for_board(k, renamed, {}, "board.yaml");
    FAIL() << "a board without peg_r3 was accepted";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("peg peg_r3 of the ontology: the board has 12 purple pegs and none named peg_r3"), std::string::npos)
        << e.what();
  }
  scene::Board recoloured = board;
  recoloured.pegs[0].colour = scene::Colour::kYellow;
  try {
    config::settings_for_board(k, recoloured, {}, "board.yaml");
    FAIL() << "a board whose peg_l1 is yellow was accepted";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("peg peg_l1 is purple in the ontology and yellow on the board"), std::string::npos) << e.what();
  }
}

}  // namespace
