// `surgauto rules`: decisions on the hand-written situations of fixtures/tasks/peg_and_ring/rules (each expected
// action worked out by hand from Rules 1-5 as the ontology states them), --explain, --check,
// and the documented exit codes with one clear line for bad input.
#include <unistd.h>

#include <array>
#include <filesystem>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "surgauto/io/input_error.hpp"
#include "surgauto/knowledge/situations.hpp"
#include "test_knowledge_support.hpp"

using namespace surgauto;
namespace st = surgauto::testing;

namespace {

struct CliRun {
  int code = -1;
  std::string out;
};

CliRun run(const std::string& args) {
  CliRun r;
  FILE* p = popen((std::string(SURGAUTO_CLI) + " " + args + " 2>&1").c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p)) r.out += buf.data();
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

const std::string kOwx = SURGAUTO_FIXTURES_DIR "/tasks/peg_and_ring/ontology.owx";
const std::string kSituations = SURGAUTO_FIXTURES_DIR "/tasks/peg_and_ring/rules/paper_situations.json";

TEST(KnowledgeCli, DecisionsOnThePaperSituations) {
  const CliRun r = run("rules --ontology " + kOwx + " --situations " + kSituations);
  ASSERT_EQ(r.code, 0) << r.out;
  const std::pair<const char*, const char*> expected[] = {
      {"start", "\"action\": \"MoveAndGrasp\", \"target_ring\": \"ring_green\""},
      {"still-moving-to-start", "\"action\": \"MoveToStart\", \"target_ring\": null"},
      {"grasped-green", "\"action\": \"CarryAndLeave\", \"target_ring\": \"ring_green\""},
      {"grasp-closed-on-nothing", "\"action\": \"Drop\", \"target_ring\": \"ring_green\""},
      {"green-left-on-peg", "\"action\": \"MoveAndGrasp\", \"target_ring\": \"ring_red\""},
      {"red-fell-while-carrying", "\"action\": \"Drop\", \"target_ring\": \"ring_red\""},
      {"gripper-open-after-drop", "\"action\": \"MoveAndGrasp\", \"target_ring\": \"ring_red\""},
      {"last-ring-released-on-peg", "\"action\": \"End\""},
      {"last-ring-released-off-peg", "\"action\": \"Drop\", \"target_ring\": \"ring_blue\""},
      {"red-exhausted-open-after-drop", "\"action\": \"Stop\", \"target_ring\": \"ring_red\", \"target_peg\": \"peg_red\", \"open_gripper\": true, \"status\": \"ok\", \"decided_by\": \"rule-6-attempts-exhausted[ring_red]\""},
      {"stopped", "\"action\": \"Stop\", \"target_ring\": \"ring_red\", \"target_peg\": \"peg_red\", \"open_gripper\": true, \"status\": \"action_kept\", \"decided_by\": null, \"fired\": []"},
      // Perception's waits and the stages: no action rule decides, and the rules conclude what the
      // controller reads (a wait for a sighting; the next stage, not End, in a stage before the last).
      {"start-pegs-unknown", "\"action\": \"MoveToStart\", \"target_ring\": null, \"target_peg\": null, \"open_gripper\": true, \"status\": \"action_kept\", \"decided_by\": null, \"fired\": [\"rule-1-start\", \"rule-2-await-pegs[ring_green]\"], \"concluded\": [\"awaits_sighting\"]"},
      {"green-left-red-unseen", "\"action\": \"CarryAndLeave\", \"target_ring\": \"ring_green\", \"target_peg\": \"peg_green\", \"open_gripper\": false, \"status\": \"action_kept\", \"decided_by\": null, \"fired\": [\"rule-4-ring-left[ring_green]\", \"rule-2-await-ring[ring_red]\"], \"concluded\": [\"awaits_sighting\"]"},
      {"first-stage-seen-done", "\"action\": \"CarryAndLeave\", \"target_ring\": \"ring_blue\", \"target_peg\": \"peg_blue\", \"open_gripper\": false, \"status\": \"action_kept\", \"decided_by\": null, \"fired\": [\"rule-4-ring-left[ring_blue]\", \"rule-8-next-stage\"], \"concluded\": [\"next_stage\"]"},
  };
  for (const auto& [name, decision] : expected)
    EXPECT_NE(r.out.find("{\"name\": \"" + std::string(name) + "\", " + decision), std::string::npos) << name << "\n" << r.out;
}

TEST(KnowledgeCli, TaskFolderStandsForItsOntology) {
  // --task DIR reads DIR/ontology.owx: the same output as --ontology; the ring-rotation task
  // decides the same actions but names its rings' other pegs.
  const CliRun by_file = run("rules --ontology " + kOwx + " --situations " + kSituations);
  const CliRun by_task = run("rules --task " SURGAUTO_FIXTURES_DIR "/tasks/peg_and_ring --situations " + kSituations);
  ASSERT_EQ(by_task.code, 0) << by_task.out;
  EXPECT_EQ(by_task.out, by_file.out);
  const CliRun rotation = run("rules --task " SURGAUTO_FIXTURES_DIR "/tasks/ring_rotation --situations " + kSituations);
  ASSERT_EQ(rotation.code, 0) << rotation.out;
  EXPECT_NE(rotation.out.find("\"action\": \"Stop\", \"target_ring\": \"ring_red\", \"target_peg\": \"peg_green\""), std::string::npos)
      << rotation.out;
  const CliRun both = run("rules --task " SURGAUTO_FIXTURES_DIR "/tasks/peg_and_ring --ontology " + kOwx + " --situations " + kSituations);
  EXPECT_EQ(both.code, 2);
  EXPECT_NE(both.out.find("give --task DIR or --ontology F.owx, not both"), std::string::npos) << both.out;
  // A fixtures folder of the old layout (dmps/ at its top, no tasks/) is told how to move.
  const std::string old = std::string(SURGAUTO_BINARY_DIR) + "/old-fixtures-layout";
  std::filesystem::create_directories(old + "/dmps");
  const CliRun moved = run("run --fixtures " + old + " --quiet --out " + old + "/out");
  EXPECT_EQ(moved.code, 2);
  EXPECT_NE(moved.out.find("has the layout before task folders (dmps/ at its top): copy fixtures/tasks/peg_and_ring"), std::string::npos)
      << moved.out;
  const CliRun missing = run("rules --task /no/such/task --situations " + kSituations);
  EXPECT_EQ(missing.code, 3);
  EXPECT_NE(missing.out.find("/no/such/task/ontology.owx: cannot open the ontology file"), std::string::npos) << missing.out;
}

TEST(KnowledgeCli, ExplainSaysWhichRulesFired) {
  const CliRun r = run("rules --ontology " + kOwx + " --situations " + kSituations + " --explain");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("start: MoveAndGrasp ring_green to peg_green (gripper open)\n  fired: rule-1-start: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("still-moving-to-start: MoveToStart (gripper open)\n  no rule fired, so the current action continues"), std::string::npos);
  EXPECT_NE(r.out.find("red-exhausted-open-after-drop: Stop ring_red (gripper open)\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  chose: rule-6-attempts-exhausted[ring_red]: ready for the next ring, but that ring was not grasped within the "
                       "maximum of grasp attempts"), std::string::npos) << r.out;
}

TEST(KnowledgeCli, CheckPrintsTheSize) {
  const CliRun r = run("rules --check " + kOwx);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto& m = st::shipped().metrics;
  EXPECT_NE(r.out.find("classes " + std::to_string(m.classes) + ", object properties " + std::to_string(m.object_properties)),
            std::string::npos) << r.out;
  // The counts from the ontology's text (tests/ontology_counts.cmake), not from the code under test.
  EXPECT_NE(r.out.find("rules " + std::to_string(SURGAUTO_SHIPPED_SWRL_RULES) + " (ground rules " +
                       std::to_string(SURGAUTO_SHIPPED_GROUND_RULES)), std::string::npos) << r.out;
}

TEST(KnowledgeCli, BadInputGivesOneLineAndExitCode3) {
  const std::string bad = std::string(SURGAUTO_BINARY_DIR) + "/cli_bad.owx";
  std::ofstream(bad) << "<?xml version=\"1.0\"?>\n<Ontology xmlns=\"http://www.w3.org/2002/07/owl#\">\n<Frob/>\n</Ontology>\n";
  CliRun r = run("rules --check " + bad);
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.out, "surgauto rules: error: " + bad + ":3: unknown OWL/XML element <Frob>\n");
  const std::string json = std::string(SURGAUTO_BINARY_DIR) + "/cli_bad.json";
  std::ofstream(json) << "{\"situations\": [\n  {\"name\": \"x\",,}\n]}\n";
  r = run("rules --ontology " + kOwx + " --situations " + json);
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.out.find(json + ":2: not valid JSON"), std::string::npos) << r.out;
  r = run("rules --ontology " + kOwx);
  EXPECT_EQ(r.code, 2) << r.out;
}

// --export-asp: the program and the situations' facts; clingo on them (when installed) decides
// what `rules` decides on the paper situations. The full cross-check is test_knowledge_asp.
TEST(KnowledgeCli, ExportAspGivesClingoTheSameDecisions) {
  const std::string program = std::string(SURGAUTO_BINARY_DIR) + "/cli_export.lp";
  const std::string facts = std::string(SURGAUTO_BINARY_DIR) + "/cli_export_facts.lp";
  std::remove(program.c_str());
  std::remove(facts.c_str());
  CliRun r = run("rules --ontology " + kOwx + " --export-asp " + program + " --situations " + kSituations +
                 " --export-asp-facts " + facts);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("wrote " + program + ": " + std::to_string(SURGAUTO_SHIPPED_GROUND_RULES) + " ground rules"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("wrote " + facts + ": " + std::to_string(SURGAUTO_PAPER_SITUATIONS) + " situations"), std::string::npos) << r.out;
  std::ifstream in(program);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("% Rule 0: rule-1-start (SWRL rule at ontology.owx line "), std::string::npos) << text.substr(0, 2000);
  if (access("/usr/bin/clingo", X_OK) != 0) GTEST_SKIP() << "clingo not installed (Debian package gringo): the files were written, not run";
  const CliRun decided = run("rules --ontology " + kOwx + " --situations " + kSituations);
  CliRun asp;
  {
    FILE* p = popen(("/usr/bin/clingo -V0 '" + program + "' '" + facts + "' 2>&1").c_str(), "r");
    ASSERT_NE(p, nullptr);
    std::array<char, 4096> buf{};
    while (std::fgets(buf.data(), buf.size(), p)) asp.out += buf.data();
    pclose(p);
  }
  // Each JSON line of `rules` against clingo's decision(Index, Status, Action, Ring, ...).
  const auto field = [](const std::string& line, const std::string& key) {
    const std::size_t at = line.find("\"" + key + "\": ");
    if (at == std::string::npos) return std::string("?");
    std::size_t v = at + key.size() + 4;
    if (line.compare(v, 4, "null") == 0) return std::string("none");
    const std::size_t end = line.find('"', v + 1);
    return line.substr(v + 1, end - v - 1);
  };
  std::istringstream lines(decided.out);
  std::string line;
  int index = 0;
  while (std::getline(lines, line)) {
    if (line.find("{\"name\"") == std::string::npos) continue;
    std::string action = field(line, "action");
    action[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(action[0])));
    const std::string status = field(line, "status") == "action_kept" ? "kept" : field(line, "status");
    const std::string want = "decision(" + std::to_string(index) + "," + status + "," + action + "," + field(line, "target_ring") + "," +
                             field(line, "target_peg") + ",";
    EXPECT_NE(asp.out.find(want), std::string::npos) << field(line, "name") << ": want " << want << "\n" << asp.out;
    ++index;
  }
  EXPECT_EQ(index, SURGAUTO_PAPER_SITUATIONS);
}

TEST(KnowledgeCli, ExportAspErrorsGiveOneLineAndTheirExitCodes) {
  const std::string unwritable = std::string(SURGAUTO_BINARY_DIR) + "/no-such-dir/out.lp";
  CliRun r = run("rules --ontology " + kOwx + " --export-asp " + unwritable);
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.out, "surgauto rules: error: " + unwritable + ": cannot write file\n");
  const std::string bad = std::string(SURGAUTO_BINARY_DIR) + "/cli_bad_asp.owx";
  std::ofstream(bad) << "<?xml version=\"1.0\"?>\n<Ontology xmlns=\"http://www.w3.org/2002/07/owl#\">\n<Frob/>\n</Ontology>\n";
  r = run("rules --ontology " + bad + " --export-asp " + std::string(SURGAUTO_BINARY_DIR) + "/cli_bad.lp");
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.out, "surgauto rules: error: " + bad + ":3: unknown OWL/XML element <Frob>\n");
  r = run("rules --ontology " + kOwx + " --export-asp-facts " + std::string(SURGAUTO_BINARY_DIR) + "/cli_f.lp");
  EXPECT_EQ(r.code, 2) << r.out;
  r = run("rules --check " + kOwx + " --export-asp " + std::string(SURGAUTO_BINARY_DIR) + "/cli_c.lp");
  EXPECT_EQ(r.code, 2) << r.out;
}

TEST(KnowledgeSituations, RejectsUnknownRingsFieldsAndGripperStates) {
  const auto& k = st::shipped();
  const auto err = [&](const std::string& body) {
    try {
      (void)knowledge::parse_situations("{\"situations\": [{" + body + "}]}", "s.json", k);
    } catch (const io::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string seq = "\"sequence\": [\"ring_red\", \"ring_green\", \"ring_blue\"]";
  EXPECT_EQ(err("\"current_action\": \"Drop\", \"gripper\": \"open\", " + seq), "");
  EXPECT_EQ(err("\"current_action\": \"Stop\", \"gripper\": \"open\", \"attempts_exhausted\": [\"ring_red\"], " + seq), "");
  EXPECT_NE(err("\"current_action\": \"Drop\", \"gripper\": \"open\", \"attempts_exhausted\": true, " + seq).find("must be an array of ring names"), std::string::npos);
  EXPECT_NE(err("\"current_action\": \"Drop\", \"gripper\": \"open\", \"attempts_exhausted\": [\"ring_pink\"], " + seq).find("\"attempts_exhausted\": unknown ring 'ring_pink'"), std::string::npos);
  EXPECT_NE(err("\"current_action\": \"Drop\", \"gripper\": \"ajar\", " + seq).find("must be open, holding or empty"), std::string::npos);
  EXPECT_NE(err("\"current_action\": \"Fly\", \"gripper\": \"open\", " + seq).find("unknown current_action 'Fly'"), std::string::npos);
  EXPECT_NE(err("\"current_action\": \"Drop\", \"gripper\": \"open\", \"colour\": 1, " + seq).find("unknown field \"colour\""), std::string::npos);
  EXPECT_NE(err("\"current_action\": \"Drop\", \"gripper\": \"open\", \"sequence\": [\"ring_red\"]").find("each of the 3 rings"), std::string::npos);
  EXPECT_NE(err("\"current_action\": \"Drop\", \"gripper\": \"open\", \"target_ring\": \"ring_pink\", " + seq).find("unknown ring 'ring_pink'"), std::string::npos);
}

}  // namespace
