// Sessions (adapters/session) and the configuration from files (adapters/config): the session
// format round-trips and names the line of a malformed record; a ControllerConfig built from the
// ontology, the DMP files and a board without the harness is the one a recorded session holds.
#include <gtest/gtest.h>

#include "surgauto/config/controller_files.hpp"
#include "surgauto/io/input_error.hpp"
#include "surgauto/io/settings_text.hpp"
#include "surgauto/session/replay.hpp"
#include "surgauto/session/session.hpp"
#include <fstream>
#include <sstream>

using namespace surgauto;

namespace {

std::string fx(const std::string& p) { return std::string(SURGAUTO_FIXTURES_DIR) + "/" + p; }

void expect_error(const std::string& text, const std::string& where, const std::string& what) {
  try {
    session::parse_session(text, "bad.txt");
    FAIL() << "no error for: " << text;
  } catch (const io::InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(where, 0), 0u) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

TEST(Session, MalformedFilesNameTheLine) {
  expect_error("not a session\n", "bad.txt:1:", "surgauto-session 5");
  expect_error("surgauto-session 1\n", "bad.txt:1:", "surgauto-session 5");  // an older version, said so
  const std::string h = "surgauto-session 2\n";
  expect_error(h + "T 0 0 -1 0.1 0.2 0.3 1 0 0 0 0.08\n", "bad.txt:2:", "grasped");
  expect_error(h + "T 5 0 -1 0.1 0.2 0.3 1 0 0 0 0.08 0\nT 4 1 -1 0.1 0.2 0.3 1 0 0 0 0.08 0\n", "bad.txt:3:", "runs backwards");
  expect_error(h + "T 0 0 7 0.1 0.2 0.3 1 0 0 0 0.08 0\n", "bad.txt:2:", "unknown percept index");
  expect_error(h + "blob a 100\nshort\n", "bad.txt:2:", "runs past the end");
  expect_error(h + "X 1 2\n", "bad.txt:2:", "unknown record 'X'");
  // Found by fuzz_session: a line of spaces, an integer beyond int64 (its cast was undefined),
  // a percept index beyond int32.
  expect_error(h + "   \n", "bad.txt:2:", "a line of spaces");
  expect_error(h + "T 1e300 0 -1 0.1 0.2 0.3 1 0 0 0 0.08 0\n", "bad.txt:2:", "time_ns: expected an integer");
  expect_error(h + "T 0 0 4294967295 0.1 0.2 0.3 1 0 0 0 0.08 0\n", "bad.txt:2:", "percept index: 4294967295 is out of range");
}

TEST(Session, ZstdTextIsCheckedAgainstItsDeclaredSize) {
  const std::string text = "surgauto-session 3\n";
  const std::string path = std::string(SURGAUTO_BINARY_DIR) + "/test_session_decode.txt.zst";
  session::write_text(path, text);
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string z = ss.str();
  EXPECT_EQ(session::decode_text(z, "a.txt.zst"), text);
  EXPECT_EQ(session::decode_text(z, "a.txt"), z);  // not .zst: the bytes as they are
  auto error_of = [](const std::string& bytes) {
    try {
      session::decode_text(bytes, "a.txt.zst");
    } catch (const io::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of(z.substr(0, z.size() - 2)).find("a.txt.zst: zstd:"), std::string::npos);  // truncated
  EXPECT_NE(error_of(z + "x").find("a.txt.zst: zstd:"), std::string::npos) << error_of(z + "x");   // trailing bytes
  EXPECT_NE(error_of("plain").find("a.txt.zst: not a zstd frame"), std::string::npos);
}

TEST(Session, RoundTripsAndMapsTicksToInputs) {
  session::Session s;
  s.blobs["settings"] = "x 1\n";
  core::Percept p;
  p.time_ns = 33333333;
  p.scene_time_ns = 0;
  p.rings[1].found = true;
  p.rings[1].centre = core::Vec3(0.4, 0.1, 0.006);
  p.rings[1].partial = true;
  s.percepts.push_back(p);
  core::ControllerInput in;
  in.period_ns = 500000;
  in.robot.tcp_position = core::Vec3(0.4, 0, 0.3);
  in.robot.tcp_orientation = core::tool_down(0.25);
  in.robot.gripper_width = 0.08;
  s.ticks.push_back(session::tick_of(in, 0, -1));
  s.ticks.push_back(session::tick_of(in, 500000, 0));
  const std::string text = session::format_session(s);
  const session::Session back = session::parse_session(text, "s");
  EXPECT_EQ(session::format_session(back), text);
  const core::ControllerInput again = session::input_of(back, back.ticks[1]);
  EXPECT_EQ(again.period_ns, 500000);
  EXPECT_EQ(again.robot.tcp_position, in.robot.tcp_position);
  EXPECT_EQ(again.robot.tcp_orientation.coeffs(), in.robot.tcp_orientation.coeffs());
  EXPECT_EQ(again.percept.time_ns, 33333333);
  EXPECT_TRUE(again.percept.rings[1].found);
  EXPECT_TRUE(again.percept.rings[1].partial);
  EXPECT_FALSE(again.percept.rings[0].partial);
  EXPECT_EQ(text.substr(0, text.find('\n') + 1), "surgauto-session 5\n");
  // Version 5 writes the slots up to the last one in use: ring slots 0 and 1, no peg slot.
  const std::size_t b = text.find("\nP "), e = text.find('\n', b + 1);
  std::vector<std::string> f;
  {
    std::istringstream in_line(text.substr(b + 1, e - b - 1));
    for (std::string w; in_line >> w;) f.push_back(w);
  }
  // Per ring slot: found colour c3 a3 g3 points fit_rms partial count, then the candidates.
  const std::size_t slot = 2 + 3 * 3 + 2 + 1 + 1 + 6 * core::kMaxGraspCandidates;
  ASSERT_EQ(f.size(), 8 + 1 + 2 * slot + 1);  // "P", 7 header fields, the count, 2 slots, the peg count
  EXPECT_EQ(f[8], "2");
  EXPECT_EQ(f.back(), "0");
  // Versions 2 and 4 hold 4 ring and 4 peg slots, no counts, version 2 without the partial flag:
  // written here by hand (not by format_session), they read with the flag false (2) or as written (4).
  auto legacy = [&](int version) {
    std::string line = "P";
    for (std::size_t i = 1; i < 8; ++i) line += " " + f[i];
    const std::string empty_ring = " 0 -1 0 0 0 0 0 1 0 0 0 0 0" + std::string(version >= 3 ? " 0" : "") + " 0" +
                                   [] { std::string c; for (int i = 0; i < core::kMaxGraspCandidates; ++i) c += " 0 0 0 0 0 0"; return c; }();
    for (int r = 0; r < 4; ++r) {
      if (r < 2) {
        for (std::size_t i = 0; i < slot; ++i)
          if (version >= 3 || i != 13) line += " " + f[9 + static_cast<std::size_t>(r) * slot + i];
      } else {
        line += empty_ring;
      }
    }
    for (int g = 0; g < 4; ++g) line += " 0 -1 0 0 0";
    return "surgauto-session " + std::to_string(version) + "\n" + text.substr(text.find('\n') + 1, b - text.find('\n')) + line +
           text.substr(e);
  };
  for (const int version : {2, 4}) {
    const session::Session old = session::parse_session(legacy(version), "old");
    ASSERT_EQ(old.percepts.size(), 1u) << version;
    EXPECT_TRUE(old.percepts[0].rings[1].found);
    EXPECT_EQ(old.percepts[0].rings[1].partial, version >= 3);
    EXPECT_EQ(old.percepts[0].rings[1].centre, p.rings[1].centre);
    // The old file read gives the same percept as the version 5 file: the same text once written.
    session::Session again_s = old;
    again_s.blobs = back.blobs;
    if (version >= 3) {
      EXPECT_EQ(session::format_session(again_s), text);
    }
  }
}


TEST(Session, VersionFiveKeepsEverySlotOfTheCapacityAndRefusesMore) {
  session::Session s;
  core::Percept p;
  p.rings[core::kMaxRings - 1].found = true;
  p.rings[core::kMaxRings - 1].colour = 3;
  p.rings[core::kMaxRings - 1].centre = core::Vec3(0.5, -0.1, 1.0 / 3.0);
  p.pegs[core::kMaxPegs - 1].found = true;
  p.pegs[core::kMaxPegs - 1].top = core::Vec3(0.6, 0.2, 0.08);
  s.percepts.push_back(p);
  const std::string text = session::format_session(s);
  const session::Session back = session::parse_session(text, "s");
  EXPECT_EQ(session::format_session(back), text);
  EXPECT_EQ(back.percepts[0].rings[core::kMaxRings - 1].centre, p.rings[core::kMaxRings - 1].centre);
  EXPECT_TRUE(back.percepts[0].pegs[core::kMaxPegs - 1].found);
  EXPECT_EQ(back.percepts[0].pegs[core::kMaxPegs - 1].top, p.pegs[core::kMaxPegs - 1].top);
  // The counts are the capacities here; one more is refused with the line.
  const std::size_t b = text.find("\nP ") + 1;
  std::vector<std::string> f;
  {
    std::istringstream in_line(text.substr(b, text.find('\n', b) - b));
    for (std::string w; in_line >> w;) f.push_back(w);
  }
  ASSERT_EQ(f[8], std::to_string(core::kMaxRings));
  const std::size_t slot = 2 + 3 * 3 + 2 + 1 + 1 + 6 * core::kMaxGraspCandidates;
  const std::size_t peg_count = 9 + core::kMaxRings * slot;
  ASSERT_EQ(f[peg_count], std::to_string(core::kMaxPegs));
  auto with = [&](std::size_t at, const std::string& value) {
    std::vector<std::string> g = f;
    g[at] = value;
    std::string line;
    for (const auto& w : g) line += (line.empty() ? "" : " ") + w;
    return "surgauto-session 5\n" + line + "\n";
  };
  expect_error(with(8, std::to_string(core::kMaxRings + 1)), "bad.txt:2:", "ring slots: 9 is out of range (0 .. kMaxRings = 8)");
  expect_error(with(8, "-1"), "bad.txt:2:", "ring slots: -1 is out of range");
  expect_error(with(peg_count, std::to_string(core::kMaxPegs + 1)), "bad.txt:2:", "peg slots: 13 is out of range (0 .. kMaxPegs = 12)");
  expect_error(with(peg_count, "11"), "bad.txt:2:", "unexpected extra field");
}
TEST(Session, VersionFourCarriesTheVerdictAndReadsOlderVersionsWithout) {
  session::Session s;
  s.blobs["settings"] = "x 1\n";
  core::ControllerInput in;
  in.robot.tcp_orientation = core::tool_down(0.0);
  s.ticks.push_back(session::tick_of(in, 0, -1));
  const std::string v3_body = session::format_session(s).substr(std::string("surgauto-session 5\n").size());
  session::Verdict v;
  v.final_status = core::Status::kTaskDone;
  v.rings_placed = 1;
  v.collisions = 0;
  v.rings.push_back({core::kColourRed, core::Vec3(0.42, 0.25, 0.006), core::Vec3::UnitZ(), true});
  v.rings.push_back({core::kColourBlue, core::Vec3(0.1 + 0.2, -1.0 / 3.0, 0.006), core::Vec3(0.0, 0.6, 0.8), false});
  s.verdict = v;
  const std::string text = session::format_session(s);
  EXPECT_EQ(text.rfind("surgauto-session 5\n", 0), 0u);
  EXPECT_NE(text.find("\nV task_done 1 0 2\nR 0 "), std::string::npos) << text;
  const session::Session back = session::parse_session(text, "s");
  EXPECT_EQ(session::format_session(back), text);  // round trip, numbers exact
  ASSERT_TRUE(back.verdict.has_value());
  EXPECT_EQ(back.verdict->final_status, core::Status::kTaskDone);
  ASSERT_EQ(back.verdict->rings.size(), 2u);
  EXPECT_EQ(back.verdict->rings[1].centre, v.rings[1].centre);
  EXPECT_EQ(back.verdict->rings[1].axis, v.rings[1].axis);
  EXPECT_FALSE(back.verdict->rings[1].on_peg);
  // Versions 3 and 2 read with no verdict; a verdict in them is an error.
  for (const char* h : {"surgauto-session 3\n", "surgauto-session 2\n"}) {
    const session::Session old = session::parse_session(h + v3_body, "old");
    EXPECT_FALSE(old.verdict.has_value());
    EXPECT_EQ(old.ticks.size(), 1u);
  }
  const std::string trailer = text.substr(text.find("\nV ") + 1);
  expect_error("surgauto-session 3\n" + trailer, "bad.txt:2:", "version 3 session has no verdict");
  // Malformed verdicts name their line.
  const std::string h = "surgauto-session 4\n";
  expect_error(h + "V done 0 0 0\n", "bad.txt:2:", "not a status name");
  expect_error(h + "V unknown 0 0 0\n", "bad.txt:2:", "not a status name");
  expect_error(h + "V task_done 2 0 1\nR 0 0 0 0 0 0 1 1\n", "bad.txt:2:", "rings placed out of range");
  expect_error(h + "V task_done 0 -1 0\n", "bad.txt:2:", "collisions out of range");
  expect_error(h + "V task_done 0 0 9\n", "bad.txt:2:", "ring count out of range");
  expect_error(h + "V task_done 0 1e300 0\n", "bad.txt:2:", "collisions: expected an integer");
  expect_error(h + "V task_done 1 0 2\nR 0 0 0 0 0 0 1 1\n", "bad.txt:2:", "announces 2 ring record(s)");
  expect_error(h + "V task_done 1 0 1\nR 0 0 0 0 0 0 1 1\nR 1 0 0 0 0 0 1 1\n", "bad.txt:4:", "more verdict ring records");
  expect_error(h + "V task_done 1 0 1\nR 0 0 0 0 0 0 1 2\n", "bad.txt:3:", "expected 0 or 1");
  expect_error(h + "V task_done 1 0 1\nR 7 0 0 0 0 0 1 1\n", "bad.txt:3:", "ring colour out of range");
  expect_error(h + "V task_done 1 0 1\nR 0 0 0 0 0 0 1\n", "bad.txt:3:", "record ends early");
  expect_error(h + "R 0 0 0 0 0 0 1 1\n", "bad.txt:2:", "before the verdict");
  expect_error(h + "V task_done 0 0 0\nV task_done 0 0 0\n", "bad.txt:3:", "after the verdict");
  expect_error(h + "V task_done 0 0 0\nT 0 0 -1 0.1 0.2 0.3 1 0 0 0 0.08 0\n", "bad.txt:3:", "after the verdict");
}

TEST(ConfigFromFiles, BuildsTheConfigurationARecordedSessionHolds) {
  // The paper's session was recorded with the paper scenario's board and order (red, blue, green)
  // at 1 kHz: the loader must give the same settings, setting by setting, from the files alone.
  config::TaskOptions opt;
  opt.sequence = {"red", "blue", "green"};
  const core::ControllerConfig c = config::load_controller_config(
      fx("tasks/peg_and_ring/ontology.owx"), fx("tasks/peg_and_ring/dmps"),
      fx("tasks/peg_and_ring/scenarios/paper.yaml"), opt);
  const session::Session s = session::parse_session(session::read_text(fx("tasks/peg_and_ring/sessions/paper.session.txt.zst")), "paper");
  EXPECT_EQ(io::format_settings(c.settings), s.blobs.at("settings"));
  // Ring colours come from the ontology's hasColor: ring 0 red, 1 green, 2 blue.
  EXPECT_EQ(c.settings.task.ring_colour[0], core::kColourRed);
  EXPECT_EQ(c.settings.task.ring_colour[1], core::kColourGreen);
  EXPECT_EQ(c.settings.task.ring_colour[2], core::kColourBlue);
  core::Controller controller;
  EXPECT_EQ(controller.configure(c), core::Status::kOk) << controller.config_error().field;
}

TEST(ConfigFromFiles, WithoutASequenceTheOrderComesFromPerception) {
  const core::ControllerConfig c = config::load_controller_config(
      fx("tasks/peg_and_ring/ontology.owx"), fx("tasks/peg_and_ring/dmps"), fx("tasks/peg_and_ring/scenes/paper.yaml"));
  EXPECT_TRUE(c.settings.task.sequence_from_percept);
}

TEST(ConfigFromFiles, BadInputNamesTheFile) {
  auto load = [](const std::string& onto, const std::string& board, std::vector<std::string> seq) {
    config::TaskOptions opt;
    opt.sequence = std::move(seq);
    return config::load_controller_config(onto, fx("tasks/peg_and_ring/dmps"), board, opt);
  };
  auto expect_msg = [&](const std::string& onto, const std::string& board, std::vector<std::string> seq, const std::string& what) {
    try {
      load(onto, board, seq);
      FAIL() << "no error";
    } catch (const io::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expect_msg(fx("ontology/missing.owx"), fx("tasks/peg_and_ring/scenes/paper.yaml"), {}, "missing.owx: cannot open file");
  expect_msg(fx("tasks/peg_and_ring/ontology.owx"), fx("tasks/peg_and_ring/scenes/paper.yaml"), {"red", "purple", "blue"}, "names 'purple'");
  expect_msg(fx("tasks/peg_and_ring/ontology.owx"), fx("tasks/peg_and_ring/scenes/paper.yaml"), {"red"}, "names 1 rings, the task has 3");
}

}  // namespace
