// Cross-check against an independent reasoner. Konclude (Debian package konclude) realizes an
// ontology made of the shipped TBox and rules plus 1,200 random situations written as OWL/XML
// individuals (grasp attempts exhausted or not, current action Stop included); the classes it
// infers for each situation (the action chosen, Stop included, the target ring, the derived
// ReadyForNextRing) must equal what the engine's fired rules concluded.
// Konclude traps handled here: always -w 2 and a timeout (it can hang otherwise), and any
// "{error}" line fails the test (its exit code is 0 even when parsing failed).
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <gtest/gtest.h>
#include <tinyxml2.h>

#include "test_knowledge_support.hpp"

using namespace surgauto;
namespace st = surgauto::testing;
using core::TaskAction;

namespace {

const char* konclude() {
  const char* env = std::getenv("SURGAUTO_KONCLUDE");
  return env ? env : "/usr/bin/Konclude";
}

struct RunResult {
  int exit_code = -1;
  std::string output;
};

RunResult run(const std::string& command) {
  RunResult r;
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p)) r.output += buf.data();
  r.exit_code = pclose(p);
  return r;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string konclude_command(const std::string& what, const std::string& in, const std::string& out) {
  std::string c = "timeout 120 " + std::string(konclude()) + " " + what + " -w 2 -i '" + in + "'";
  if (!out.empty()) c += " -o '" + out + "'";
  return c;
}

void expect_no_error_lines(const RunResult& r) {
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("{error}"), std::string::npos) << r.output;
}

// A seeded generator with explicit state (splitmix64).
struct Rng {
  uint64_t s;
  uint64_t next() {
    uint64_t z = (s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  int below(int n) { return static_cast<int>(next() % static_cast<uint64_t>(n)); }
  bool coin() { return next() & 1u; }
};

struct Expected {
  std::set<std::string> classes;  // of the situation individual
  std::set<int> targets;          // rings classified NextTargetRing
};

const char* kChoose[core::kTaskActionCount] = {"ChoosesMoveToStart", "ChoosesMoveAndGrasp", "ChoosesCarryAndLeave",
                                               "ChoosesDrop", "ChoosesEnd", "ChoosesStop"};

std::string boolean(bool b) {
  return std::string("<Literal datatypeIRI=\"http://www.w3.org/2001/XMLSchema#boolean\">") + (b ? "true" : "false") + "</Literal>";
}

TEST(KnowledgeKonclude, ShippedOntologyIsConsistent) {
  const RunResult r = run(konclude_command("consistency", st::shipped_ontology_path(), ""));
  expect_no_error_lines(r);
  EXPECT_NE(r.output.find("is consistent"), std::string::npos) << r.output;
}

TEST(KnowledgeKonclude, KoncludeReportsParseFailuresAsErrorLines) {
  // The trap itself: a broken file gives exit code 0 and an {error} line, which is what the
  // checks above look for.
  const std::string bad = std::string(SURGAUTO_BINARY_DIR) + "/konclude_broken.owx";
  std::ofstream(bad) << "<Ontology xmlns=\"http://www.w3.org/2002/07/owl#\"><Declaration><Class IRI=";
  const RunResult r = run(konclude_command("consistency", bad, ""));
  EXPECT_NE(r.output.find("{error}"), std::string::npos) << r.output;
}

TEST(KnowledgeKonclude, InferredClassesMatchTheEngineOn1200RandomSituations) {
  constexpr int kFromObservations = 1000;  // consistent facts, through the predicates
  constexpr int kArbitrary = 200;          // arbitrary fact vectors (several next rings, ...)
  const auto e = st::shipped_engine();
  const auto& k = st::shipped();
  int ready_fact = -1;
  for (std::size_t f = 0; f < k.fact_names.size(); ++f)
    if (k.fact_names[f] == "ReadyForNextRing(task)") ready_fact = static_cast<int>(f);
  ASSERT_GE(ready_fact, 0);

  Rng rng{20261212};
  std::ostringstream abox;
  std::vector<Expected> expected;
  const char* action_ind[core::kTaskActionCount] = {"move_to_start", "move_and_grasp", "carry_and_leave", "drop", "end_of_task", "stop_task"};
  std::array<int, core::kTaskActionCount> chosen{};
  for (int n = 0; n < kFromObservations + kArbitrary; ++n) {
    core::TaskFacts facts;
    double width = 0.0, distance = 0.0;
    if (n < kFromObservations) {
      std::array<int8_t, 3> seq = {0, 1, 2};
      for (int i = 2; i > 0; --i) std::swap(seq[static_cast<std::size_t>(i)], seq[static_cast<std::size_t>(rng.below(i + 1))]);
      const auto current = static_cast<TaskAction>(rng.below(core::kTaskActionCount));
      const bool needs = current == TaskAction::kMoveAndGrasp || current == TaskAction::kCarryAndLeave;
      const int target = needs ? rng.below(3) : rng.below(4) - 1;
      const bool tracking = rng.coin();
      const std::array<bool, 3> on_peg = {rng.coin(), rng.coin(), rng.coin()};
      const bool moving = rng.coin();
      auto o = st::observation(current, target, st::Grip::kOpen, tracking, on_peg, false, moving, seq);
      // Grasp attempts on both sides of the ontology's maximum (the engine sees the exhausted flag).
      for (int r = 0; r < 3; ++r)
        o.grasp_attempts[static_cast<std::size_t>(r)] =
            rng.coin() ? k.thresholds.max_grasp_attempts + rng.below(3) : rng.below(k.thresholds.max_grasp_attempts);
      // Numbers on and next to the thresholds, and anywhere in the range: Konclude decides the
      // datatype restrictions on the same doubles that core's predicates compare.
      const double widths[] = {0.0, std::nextafter(0.004, 0.0), 0.004, 0.008, std::nextafter(0.07, 0.0), 0.07, 0.08,
                               0.08 * static_cast<double>(rng.below(1000)) / 999.0};
      const double distances[] = {0.0, 0.001, 0.005, std::nextafter(0.005, 1.0), 0.02,
                                  0.02 * static_cast<double>(rng.below(1000)) / 999.0};
      o.gripper_width = widths[rng.below(8)];
      o.start_position = core::Vec3::Zero();
      o.ee_position = core::Vec3(distances[rng.below(6)], 0.0, 0.0);
      width = o.gripper_width;
      distance = (o.ee_position - o.start_position).norm();
      ASSERT_EQ(core::compute_facts(o, k.thresholds, facts), core::Status::kOk);
    } else {
      facts.ring_count = 3;
      for (int f : {core::kFactEeAtStart, core::kFactGripperOpen, core::kFactGripperHoldsRing, core::kFactGripperMoving,
                    core::kFactTrackingValid, core::kFactAllRingsPlaced})
        facts.bits.set(f, rng.coin());
      // One width can only be open, on a ring or empty; the numbers realize the bits.
      if (facts.bits.test(core::kFactGripperOpen)) facts.bits.set(core::kFactGripperHoldsRing, false);
      width = facts.bits.test(core::kFactGripperOpen) ? 0.08 : (facts.bits.test(core::kFactGripperHoldsRing) ? 0.01 : 0.001);
      distance = facts.bits.test(core::kFactEeAtStart) ? 0.002 : 0.1;
      for (int r = 0; r < 3; ++r) {
        facts.bits.set(core::kFactRingOnPeg + r, rng.coin());
        facts.bits.set(core::kFactNextRing + r, rng.coin());
        facts.bits.set(core::kFactRingExhausted + r, rng.coin());
      }
      facts.current_action = static_cast<TaskAction>(rng.below(core::kTaskActionCount));
      facts.bits.set(core::kFactCurrentAction + static_cast<int>(facts.current_action));
      facts.target_ring = static_cast<int8_t>(rng.below(4) - 1);
      if (facts.target_ring >= 0) facts.bits.set(core::kFactTargetRing + facts.target_ring);
    }
    const core::Decision d = e.evaluate(facts);
    ASSERT_TRUE(d.status == core::Status::kOk || d.status == core::Status::kActionKept || d.status == core::Status::kRuleConflict);

    Expected x;
    x.classes = {"Task"};
    for (int i = 0; i < d.fired_count; ++i) {
      const auto& r = k.table.rules[d.fired[static_cast<std::size_t>(i)]];
      if (r.action >= 0) x.classes.insert(kChoose[r.action]);
      if (r.target_ring >= 0) x.targets.insert(r.target_ring);
    }
    if (d.facts.test(ready_fact)) x.classes.insert("ReadyForNextRing");
    if (x.classes.count("ChoosesEnd")) x.classes.insert("FinalState");
    if (x.classes.count("ReadyForNextRing")) x.classes.insert("TransitionState");
    if (x.classes.count("FinalState") || x.classes.count("TransitionState")) x.classes.insert("State");
    // The engine's single decision is one of the actions the reasoner infers.
    if (d.status == core::Status::kOk) {
      EXPECT_TRUE(x.classes.count(kChoose[static_cast<int>(d.action)]));
      ++chosen[static_cast<std::size_t>(d.action)];
    }
    expected.push_back(x);

    // The situation as individuals: s<n> (the task), g<n>, e<n>, s<n>_r<i>.
    const std::string s = "#s" + std::to_string(n), g = "#g" + std::to_string(n), ee = "#e" + std::to_string(n);
    const auto ind = [](const std::string& iri) { return "<NamedIndividual IRI=\"" + iri + "\"/>"; };
    const auto fact = [&](const char* prop, const std::string& who, int f) {
      abox << "<DataPropertyAssertion><DataProperty IRI=\"#" << prop << "\"/>" << ind(who) << boolean(facts.bits.test(f))
           << "</DataPropertyAssertion>\n";
    };
    for (const std::string& i : {s, g, ee}) abox << "<Declaration>" << ind(i) << "</Declaration>\n";
    abox << "<ClassAssertion><Class IRI=\"#Task\"/>" << ind(s) << "</ClassAssertion>\n"
         << "<ClassAssertion><Class IRI=\"#Gripper\"/>" << ind(g) << "</ClassAssertion>\n"
         << "<ClassAssertion><Class IRI=\"#EndEffector\"/>" << ind(ee) << "</ClassAssertion>\n"
         << "<ObjectPropertyAssertion><ObjectProperty IRI=\"#hasGripper\"/>" << ind(s) << ind(g) << "</ObjectPropertyAssertion>\n"
         << "<ObjectPropertyAssertion><ObjectProperty IRI=\"#hasEndEffector\"/>" << ind(s) << ind(ee) << "</ObjectPropertyAssertion>\n"
         << "<ObjectPropertyAssertion><ObjectProperty IRI=\"#hasCurrentAction\"/>" << ind(s)
         << ind(std::string("#") + action_ind[static_cast<int>(facts.current_action)]) << "</ObjectPropertyAssertion>\n";
    const auto number = [&](const char* prop, const std::string& who, double v) {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.17g", v);
      abox << "<DataPropertyAssertion><DataProperty IRI=\"#" << prop << "\"/>" << ind(who)
           << "<Literal datatypeIRI=\"http://www.w3.org/2001/XMLSchema#double\">" << buf << "</Literal></DataPropertyAssertion>\n";
    };
    number("distanceToStart", ee, distance);
    number("gripperWidth", g, width);
    fact("gripperMoving", g, core::kFactGripperMoving);
    fact("trackingValid", s, core::kFactTrackingValid);
    fact("allRingsPlaced", s, core::kFactAllRingsPlaced);
    for (int r = 0; r < 3; ++r) {
      const std::string ri = s + "_r" + std::to_string(r);
      abox << "<Declaration>" << ind(ri) << "</Declaration>\n<ClassAssertion><Class IRI=\"#Ring\"/>" << ind(ri) << "</ClassAssertion>\n"
           << "<ObjectPropertyAssertion><ObjectProperty IRI=\"#hasRing\"/>" << ind(s) << ind(ri) << "</ObjectPropertyAssertion>\n";
      fact("ringOnPeg", ri, core::kFactRingOnPeg + r);
      fact("graspAttemptsExhausted", ri, core::kFactRingExhausted + r);
      if (facts.bits.test(core::kFactNextRing + r))
        abox << "<ObjectPropertyAssertion><ObjectProperty IRI=\"#isNextRing\"/>" << ind(s) << ind(ri) << "</ObjectPropertyAssertion>\n";
      if (facts.bits.test(core::kFactTargetRing + r))
        abox << "<ObjectPropertyAssertion><ObjectProperty IRI=\"#hasTargetRing\"/>" << ind(s) << ind(ri) << "</ObjectPropertyAssertion>\n";
    }
  }
  for (int a = 0; a < core::kTaskActionCount; ++a) EXPECT_GT(chosen[static_cast<std::size_t>(a)], 0) << "action " << a << " never chosen";

  std::string text = read_text(st::shipped_ontology_path());
  const std::size_t end = text.rfind("</Ontology>");
  ASSERT_NE(end, std::string::npos);
  text.insert(end, abox.str());
  const std::string in = std::string(SURGAUTO_BINARY_DIR) + "/konclude_situations.owx";
  const std::string out = std::string(SURGAUTO_BINARY_DIR) + "/konclude_situations.realized.owx";
  std::ofstream(in) << text;
  std::remove(out.c_str());
  const RunResult r = run(konclude_command("realization", in, out));
  expect_no_error_lines(r);

  // Konclude's answer: ClassAssertion(class, individual) for every inferred type.
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.LoadFile(out.c_str()), tinyxml2::XML_SUCCESS) << r.output;
  std::map<std::string, std::set<std::string>> types;
  for (const auto* a = doc.RootElement()->FirstChildElement("ClassAssertion"); a; a = a->NextSiblingElement("ClassAssertion")) {
    const auto* c = a->FirstChildElement("Class");
    const auto* i = a->FirstChildElement("NamedIndividual");
    if (c && i) types[knowledge::short_name(i->Attribute("IRI"))].insert(knowledge::short_name(c->Attribute("IRI")));
  }
  int mismatches = 0;
  for (int n = 0; n < kFromObservations + kArbitrary; ++n) {
    const std::string s = std::string("s").append(std::to_string(n));
    std::set<std::string> got = types[s];
    got.erase("Thing");
    got.erase("Process");
    std::set<int> got_targets;
    for (int ring = 0; ring < 3; ++ring)
      if (types[s + "_r" + std::to_string(ring)].count("NextTargetRing")) got_targets.insert(ring);
    if (got != expected[static_cast<std::size_t>(n)].classes || got_targets != expected[static_cast<std::size_t>(n)].targets) {
      if (++mismatches <= 5) {
        std::string a, b;
        for (const auto& c : got) a += c + " ";
        for (const auto& c : expected[static_cast<std::size_t>(n)].classes) b += c + " ";
        ADD_FAILURE() << "situation " << s << ": Konclude infers {" << a << "} targets " << got_targets.size()
                      << ", the engine {" << b << "} targets " << expected[static_cast<std::size_t>(n)].targets.size();
      }
    }
  }
  EXPECT_EQ(mismatches, 0);
}

}  // namespace
