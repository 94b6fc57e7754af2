// Cross-check against an independent reasoner and an oracle, for each task of kTasks (the
// situations have the task's rings: three, or six for fls_peg_transfer). Konclude (Debian
// package konclude) realizes an ontology made of the task's TBox and rules plus random
// situations written as OWL/XML individuals (1,200 by default, SURGAUTO_KONCLUDE_SITUATIONS=N
// for a long run, in calls of 1,200; grasp attempts exhausted or not, current action Stop
// included); the classes it infers for each situation (the action chosen, Stop included, the
// target ring, the derived ReadyForNextRing) must equal what the engine's fired rules concluded. For the situations made
// from observations, an oracle written here by hand from the paper's rules as the ontology states
// them (not calling core or the knowledge adapter) gives the next ring (from the sequence and the
// on-peg facts) and the priority choice (which action, and which ring, wins when several rules
// fire); core's next-ring fact, core's decision and Konclude's inferences taken by priority must
// all equal it.
// Konclude traps handled here: always -w 2 and a timeout (it can hang otherwise; a call that
// hung is made again, at most twice), and any
// "{error}" line fails the test (its exit code is 0 even when parsing failed).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include <gtest/gtest.h>

#include "run_command.hpp"
#include <tinyxml2.h>

#include "test_knowledge_situations.hpp"

using namespace surgauto;
namespace st = surgauto::testing;
using surgauto::testing::TaskAction;

namespace {

const char* konclude() {
  const char* env = std::getenv("SURGAUTO_KONCLUDE");
  return env ? env : "/usr/bin/Konclude";
}

using RunResult = surgauto::testing::CommandRun;
RunResult run(const std::string& command) { return surgauto::testing::run_command(command); }

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string konclude_command(const std::string& what, const std::string& in, const std::string& out) {
  std::string c = "timeout 180 " + std::string(konclude()) + " " + what + " -w 2 -i '" + in + "'";
  if (!out.empty()) c += " -o '" + out + "'";
  return c;
}

// Konclude now and then hangs on an input it answers in 40 s on the next call (seen once in a
// ctest -j2 run: the FLS batch at the ctest timeout of 600 s; alone, the same batch took 38 s).
// A call `timeout` ended (exit 124) is made again, at most twice, with the same input; the answer
// then read is checked as any other.
RunResult run_konclude(const std::string& what, const std::string& in, const std::string& out) {
  RunResult r = run(konclude_command(what, in, out));
  for (int again = 0; again < 2 && r.exit_code == 124; ++again) {
    std::fprintf(stderr, "Konclude hung on %s (timeout 180 s): called again\n", in.c_str());
    r = run(konclude_command(what, in, out));
  }
  return r;
}

void expect_no_error_lines(const RunResult& r) {
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("{error}"), std::string::npos) << r.output;
}

struct Expected {
  std::set<std::string> classes;  // of the situation individual
  std::set<int> targets;          // rings classified NextTargetRing
};

const char* kChoose[st::kTaskActionCount] = {"ChoosesMoveToStart", "ChoosesMoveAndGrasp", "ChoosesCarryAndLeave",
                                               "ChoosesDrop", "ChoosesEnd", "ChoosesStop", "ChoosesLookAside", "ChoosesPushAway"};

// The classes of the conclusions, by core::Conclusion (the shipped ontologies' names).
const char* kConclusionClass[core::kConclusionCount] = {"AwaitsSighting", "NextStage", "PlacementUnseen"};

std::string boolean(bool b) {
  return std::string("<Literal datatypeIRI=\"http://www.w3.org/2001/XMLSchema#boolean\">") + (b ? "true" : "false") + "</Literal>";
}

class KoncludeTask : public ::testing::TestWithParam<const char*> {};
INSTANTIATE_TEST_SUITE_P(Tasks, KoncludeTask, ::testing::ValuesIn(st::kTasks));

TEST_P(KoncludeTask, OntologyIsConsistent) {
  const RunResult r = run_konclude("consistency", st::task_ontology_path(GetParam()), "");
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

// --- The oracle: the ontology's rules written out by hand ---------------------------------------
// From the paper's Rules 1-5 (section III-B-1) as fixtures/tasks/peg_and_ring/ontology.owx states them
// (docs/knowledge.md, the rule table), on the raw observation: neither core's predicates nor the
// engine nor the knowledge adapter take part. The thresholds are the ontology's datatype
// restrictions, the maximum of grasp attempts its maxGraspAttempts.
constexpr double kOracleAtStart = 0.005;  // AtInitialConfiguration: distanceToStart <= 5 mm
constexpr double kOracleOpen = 0.04;      // OpenGripper: gripperWidth >= 40 mm
constexpr double kOracleOnRing = 0.004;   // GripperOnRing: [4 mm, 40 mm); EmptyGripper: < 4 mm
constexpr int kOracleMaxAttempts = 4;     // maxGraspAttempts of the task individual
constexpr int kOracleMaxLooks = 2;        // maxLookAttempts of the task individual
constexpr int kOracleMaxPushes = 2;       // maxPushAttempts of the task individual

struct Choice {
  TaskAction action = TaskAction::kMoveToStart;
  int target = -1;
  bool kept = false;  // no action rule fired: the current action and target continue
  int rules = 0;      // action rules that held (not compared: several means a priority choice)
  bool operator==(const Choice& o) const { return action == o.action && target == o.target && kept == o.kept; }
};

std::string to_text(const Choice& c) {
  return std::string(st::action_name(c.action)) + " ring " + std::to_string(c.target) + (c.kept ? " (kept)" : "");
}

/// The next ring: the first ring of the perceived sequence (its first `rings` entries) that is
/// not on its peg (-1: none).
int oracle_next_ring(int rings, const std::array<int8_t, core::kMaxRings>& sequence,
                     const std::array<bool, core::kMaxRings>& on_peg) {
  for (int i = 0; i < rings; ++i) {
    const int8_t r = sequence[static_cast<std::size_t>(i)];
    if (!on_peg[static_cast<std::size_t>(r)]) return r;
  }
  return -1;
}

/// The observed facts of the waits, by hand: ring r seen recently (a sighting since its release
/// at most the threshold old), and no look left.
bool oracle_seen_recently(const core::TaskObservation& o, int r, int64_t threshold_ns) {
  const int64_t age = o.ring_sighting_age_ns[static_cast<std::size_t>(r)];
  return age >= 0 && age <= threshold_ns;
}

/// What the rules conclude for the controller besides the action (the conclude: roles).
struct Conclusions {
  bool awaits_sighting = false, next_stage = false, placement_unseen = false;
  bool operator==(const Conclusions& o) const {
    return awaits_sighting == o.awaits_sighting && next_stage == o.next_stage && placement_unseen == o.placement_unseen;
  }
};
std::string to_text(const Conclusions& c) {
  return std::string(c.awaits_sighting ? "AwaitsSighting " : "") + (c.next_stage ? "NextStage " : "") +
         (c.placement_unseen ? "PlacementUnseen" : "") + "{}";
}

Choice oracle(const core::TaskObservation& o, int64_t recent_ns, Conclusions* concluded = nullptr) {
  const auto a = static_cast<TaskAction>(o.current_action);
  const int t = o.target_ring;
  const double w = o.gripper_width;
  const bool at_start = (o.ee_position - o.start_position).norm() <= kOracleAtStart;
  const bool open = w >= kOracleOpen, on_ring = w >= kOracleOnRing && w < kOracleOpen, empty = w < kOracleOnRing;
  const auto& on_peg = o.ring_on_peg;
  bool stage_placed = true;  // every ring on its peg of the current stage
  for (int r = 0; r < o.ring_count; ++r) stage_placed = stage_placed && on_peg[static_cast<std::size_t>(r)];
  const bool all_placed = stage_placed && o.final_stage;  // allRingsPlaced: only the last stage ends the task
  const int next = oracle_next_ring(o.ring_count, o.sequence, on_peg);
  const bool next_seen = next >= 0 && oracle_seen_recently(o, next, recent_ns);
  const bool next_exhausted = next >= 0 && o.grasp_attempts[static_cast<std::size_t>(next)] >= kOracleMaxAttempts;
  const bool target_on_peg = t >= 0 && on_peg[static_cast<std::size_t>(t)];
  // ReadyForNextRing: rule-1-start, rule-4-ring-left, rule-5-replan, rule-9-pushed.
  const bool ready = (a == TaskAction::kMoveToStart && at_start && open) ||
                     (a == TaskAction::kCarryAndLeave && open && target_on_peg && !all_placed) || (a == TaskAction::kDrop && open) ||
                     (a == TaskAction::kPushAway && o.motion_done && open);
  // The push's facts: a ring no grasp reaches, and whether pushes of it are left.
  const auto out_of_reach = [&](int r) { return r >= 0 && o.ring_out_of_reach[static_cast<std::size_t>(r)]; };
  const auto pushes_left = [&](int r) { return o.push_attempts[static_cast<std::size_t>(r)] < kOracleMaxPushes; };
  // The action rules that hold, each with its surgautoPriority; the highest wins.
  struct Candidate {
    int priority;
    TaskAction action;
    int target;  // -1: the rule names no ring (the current target stays)
  };
  std::vector<Candidate> c;
  if (ready && open && next >= 0 && next_seen && o.pegs_known) c.push_back({20, TaskAction::kMoveAndGrasp, next});  // rule-2
  if (ready && next_exhausted) c.push_back({25, TaskAction::kStop, next});                               // rule-6
  if (a == TaskAction::kMoveAndGrasp && on_ring && !o.gripper_moving) c.push_back({30, TaskAction::kCarryAndLeave, -1});  // rule-3
  if (a == TaskAction::kMoveAndGrasp && empty && !o.gripper_moving) c.push_back({40, TaskAction::kDrop, -1});  // rule-3-grasp-failed
  if (a == TaskAction::kCarryAndLeave && open && all_placed) c.push_back({10, TaskAction::kEnd, -1});     // rule-4-end-of-task
  if (a == TaskAction::kCarryAndLeave && open && t >= 0 && !target_on_peg) c.push_back({50, TaskAction::kDrop, -1});  // rule-5, tracked or not
  if (a == TaskAction::kCarryAndLeave && empty) c.push_back({45, TaskAction::kDrop, -1});                 // rule-5-ring-slipped
  if (ready && all_placed) c.push_back({15, TaskAction::kEnd, -1});                                       // rule-4-nothing-left
  if (a == TaskAction::kEnd && !all_placed) c.push_back({5, TaskAction::kMoveToStart, -1});               // rule-1-restart
  const bool looks_left = o.can_look && o.look_attempts < kOracleMaxLooks;
  if (o.wait_expired && looks_left) c.push_back({60, TaskAction::kLookAside, -1});                       // rule-7-look-aside
  if (ready && open && next_seen && o.pegs_known && out_of_reach(next) && pushes_left(next))
    c.push_back({22, TaskAction::kPushAway, next});                                                       // rule-9-push-away
  const bool grasping_open = a == TaskAction::kMoveAndGrasp && t >= 0 && open && out_of_reach(t);
  if (grasping_open && pushes_left(t)) c.push_back({23, TaskAction::kPushAway, t});                       // rule-9-push-on-arrival
  if (ready && open && out_of_reach(next) && !pushes_left(next)) c.push_back({26, TaskAction::kStop, next});  // rule-9-out-of-reach
  if (grasping_open && !pushes_left(t)) c.push_back({27, TaskAction::kStop, t});                          // ... on arrival
  if (concluded) {
    concluded->awaits_sighting = ready && open && next >= 0 && !(next_seen && o.pegs_known);  // rule-2-await-ring, -pegs
    concluded->next_stage = stage_placed && !o.final_stage && o.placements_seen;              // rule-8-next-stage
    concluded->placement_unseen = o.wait_expired && o.awaits_placement && !looks_left;         // rule-7-placement-unseen
  }
  Choice out{a, t, true, static_cast<int>(c.size())};
  int best = -1;
  for (const auto& x : c)
    if (x.priority > best) {
      best = x.priority;
      out = {x.action, x.target >= 0 ? x.target : t, false, out.rules};
    }
  return out;
}

/// Konclude has no priorities: it infers every action whose rule holds. Each action's rules lie in
/// one priority band that no other action's overlaps (MoveToStart 5, End 10-15, MoveAndGrasp 20,
/// PushAway 22-23, Stop 25-27, CarryAndLeave 30, Drop 40-50, LookAside 60), so the priority choice
/// among its inferences is the action of the highest band.
constexpr int kActionBand[st::kTaskActionCount] = {5, 20, 30, 50, 15, 27, 60, 23};


TEST_P(KoncludeTask, InferredClassesAndChoicesMatchTheEngineAndTheOracleOnRandomSituations) {
  const int total = st::situation_count();
  const int from_observations = total - total / 6;  // consistent facts, through the predicates (1,000 of 1,200)
  constexpr int kBatch = 1200;                      // situations per Konclude call (2,000 took over 300 s under load)
  const auto e = st::task_engine(GetParam());
  const auto& k = st::task_knowledge(GetParam());
  ASSERT_EQ(k.thresholds.max_grasp_attempts, kOracleMaxAttempts) << "the oracle was written for maxGraspAttempts 4";
  ASSERT_EQ(k.thresholds.max_look_attempts, kOracleMaxLooks) << "the oracle was written for maxLookAttempts 2";
  ASSERT_EQ(k.thresholds.max_push_attempts, kOracleMaxPushes) << "the oracle was written for maxPushAttempts 2";
  ASSERT_TRUE(k.thresholds.start_tolerance == kOracleAtStart && k.thresholds.open_width == kOracleOpen &&
              k.thresholds.ring_width_min == kOracleOnRing)
      << "the oracle was written for the thresholds 5 mm, 40 mm, 4 mm";
  ASSERT_TRUE(st::has_shipped_actions(k)) << "TaskAction, kChoose and the action individuals are peg-and-ring's";
  const int rings = k.table.ring_count;  // the situations' rings: s<n>_r0 .. s<n>_r<rings - 1>
  ASSERT_EQ(static_cast<int>(k.ring_names.size()), rings);
  int ready_fact = -1;
  for (std::size_t f = 0; f < k.fact_names.size(); ++f)
    if (k.fact_names[f] == "ReadyForNextRing(task)") ready_fact = static_cast<int>(f);
  ASSERT_GE(ready_fact, 0);

  const std::vector<st::RandomSituation> situations = st::random_situations(total, k);

  const char* action_ind[st::kTaskActionCount] = {"move_to_start", "move_and_grasp", "carry_and_leave", "drop", "end_of_task", "stop_task",
                                                  "look_from_the_side", "push_away"};
  const std::string tbox = read_text(st::task_ontology_path(GetParam()));
  const std::size_t tbox_end = tbox.rfind("</Ontology>");
  ASSERT_NE(tbox_end, std::string::npos);
  std::array<int, st::kTaskActionCount> chosen{}, oracle_chosen{};
  int class_mismatches = 0, choice_mismatches = 0, oracle_core = 0, oracle_konclude = 0, next_ring_agree = 0, calls = 0, contested = 0,
      wait_facts_agree = 0, looks = 0, concluded_agree = 0, awaits = 0, stages = 0, unseen = 0;
  for (int b0 = 0; b0 < total; b0 += kBatch) {
    const int b1 = std::min(total, b0 + kBatch);
    std::ostringstream abox;
    std::vector<Expected> expected;
    std::vector<core::Decision> decisions;
    for (int n = b0; n < b1; ++n) {
      const st::RandomSituation& x = situations[static_cast<std::size_t>(n)];
      const core::TaskFacts& facts = x.facts;
      const core::Decision d = e.evaluate(facts);
      ASSERT_TRUE(d.status == core::Status::kOk || d.status == core::Status::kActionKept || d.status == core::Status::kRuleConflict);
      decisions.push_back(d);

      Expected ex;
      ex.classes = {"Task"};
      for (int i = 0; i < d.fired_count; ++i) {
        const auto& r = k.table.rules[d.fired[static_cast<std::size_t>(i)]];
        if (r.action >= 0) ex.classes.insert(kChoose[r.action]);
        if (r.target_ring >= 0) ex.targets.insert(r.target_ring);
      }
      if (d.facts.test(ready_fact)) ex.classes.insert("ReadyForNextRing");
      for (int c = 0; c < core::kConclusionCount; ++c)
        if (core::concluded(k.table, d.facts, static_cast<core::Conclusion>(c))) ex.classes.insert(kConclusionClass[c]);
      if (ex.classes.count("ChoosesEnd")) ex.classes.insert("FinalState");
      if (ex.classes.count("ReadyForNextRing")) ex.classes.insert("TransitionState");
      if (ex.classes.count("FinalState") || ex.classes.count("TransitionState")) ex.classes.insert("State");
      // The engine's single decision is one of the actions the reasoner infers.
      if (d.status == core::Status::kOk) {
        EXPECT_TRUE(ex.classes.count(kChoose[static_cast<int>(d.action)]));
        ++chosen[static_cast<std::size_t>(d.action)];
      }
      expected.push_back(ex);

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
      number("distanceToStart", ee, x.distance);
      number("gripperWidth", g, x.width);
      fact("gripperMoving", g, core::kFactGripperMoving);
      fact("trackingValid", s, core::kFactTrackingValid);
      fact("allRingsPlaced", s, core::kFactAllRingsPlaced);
      fact("pegsKnown", s, core::kFactPegsKnown);
      fact("waitExpired", s, core::kFactWaitExpired);
      fact("lookAttemptsExhausted", s, core::kFactLooksExhausted);
      fact("awaitsPlacement", s, core::kFactAwaitsPlacement);
      fact("stageRingsPlaced", s, core::kFactStageRingsPlaced);
      fact("finalStage", s, core::kFactFinalStage);
      fact("placementsSeen", s, core::kFactPlacementsSeen);
      fact("motionDone", s, core::kFactMotionDone);
      for (int r = 0; r < rings; ++r) {
        const std::string ri = s + "_r" + std::to_string(r);
        abox << "<Declaration>" << ind(ri) << "</Declaration>\n<ClassAssertion><Class IRI=\"#Ring\"/>" << ind(ri) << "</ClassAssertion>\n"
             << "<ObjectPropertyAssertion><ObjectProperty IRI=\"#hasRing\"/>" << ind(s) << ind(ri) << "</ObjectPropertyAssertion>\n";
        fact("ringOnPeg", ri, core::kFactRingOnPeg + r);
        fact("graspAttemptsExhausted", ri, core::kFactRingExhausted + r);
        fact("ringSeenRecently", ri, core::kFactRingSeenRecently + r);
        fact("ringOutOfReach", ri, core::kFactRingOutOfReach + r);
        fact("pushAttemptsExhausted", ri, core::kFactPushesExhausted + r);
        if (facts.bits.test(core::kFactNextRing + r))
          abox << "<ObjectPropertyAssertion><ObjectProperty IRI=\"#isNextRing\"/>" << ind(s) << ind(ri) << "</ObjectPropertyAssertion>\n";
        if (facts.bits.test(core::kFactTargetRing + r))
          abox << "<ObjectPropertyAssertion><ObjectProperty IRI=\"#hasTargetRing\"/>" << ind(s) << ind(ri) << "</ObjectPropertyAssertion>\n";
      }
    }

    std::string text = tbox;
    text.insert(tbox_end, abox.str());
    // One file per task and batch: the tasks' runs may go side by side (ctest -j).
    const std::string tag = std::string("_") + GetParam() + (b0 == 0 ? "" : "_" + std::to_string(b0 / kBatch));
    const std::string in = std::string(SURGAUTO_BINARY_DIR) + "/konclude_situations" + tag + ".owx";
    const std::string out = std::string(SURGAUTO_BINARY_DIR) + "/konclude_situations" + tag + ".realized.owx";
    std::ofstream(in) << text;
    std::remove(out.c_str());
    const RunResult r = run_konclude("realization", in, out);
    ++calls;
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
    for (int n = b0; n < b1; ++n) {
      const st::RandomSituation& x = situations[static_cast<std::size_t>(n)];
      const Expected& ex = expected[static_cast<std::size_t>(n - b0)];
      const core::Decision& d = decisions[static_cast<std::size_t>(n - b0)];
      const std::string s = std::string("s").append(std::to_string(n));
      std::set<std::string> got = types[s];
      got.erase("Thing");
      got.erase("Process");
      std::set<int> got_targets;
      for (int ring = 0; ring < rings; ++ring)
        if (types[s + "_r" + std::to_string(ring)].count("NextTargetRing")) got_targets.insert(ring);
      if (got != ex.classes || got_targets != ex.targets) {
        if (++class_mismatches <= 5) {
          std::string a, b;
          for (const auto& c : got) a += c + " ";
          for (const auto& c : ex.classes) b += c + " ";
          ADD_FAILURE() << "situation " << s << ": Konclude infers {" << a << "} targets " << got_targets.size()
                        << ", the engine {" << b << "} targets " << ex.targets.size();
        }
      }
      if (!x.observed) continue;

      // The next ring: the oracle's (from the sequence and the on-peg facts) is the one core's
      // predicates marked, and no other.
      EXPECT_EQ(x.o.ring_count, rings) << s;
      const int next = oracle_next_ring(x.o.ring_count, x.o.sequence, x.o.ring_on_peg);
      bool next_agrees = true;
      for (int ring = 0; ring < rings; ++ring)
        next_agrees = next_agrees && x.facts.bits.test(core::kFactNextRing + ring) == (ring == next);
      next_ring_agree += next_agrees;
      EXPECT_TRUE(next_agrees) << "situation " << s << ": the oracle's next ring is " << next;

      // The facts of the waits: core's predicates (with the thresholds the ontology and the
      // settings give) as the oracle computes them on the raw observation.
      bool wait_agrees = x.facts.bits.test(core::kFactLooksExhausted) == !(x.o.can_look && x.o.look_attempts < kOracleMaxLooks) &&
                         x.facts.bits.test(core::kFactWaitExpired) == x.o.wait_expired &&
                         x.facts.bits.test(core::kFactPegsKnown) == x.o.pegs_known &&
                         x.facts.bits.test(core::kFactAwaitsPlacement) == x.o.awaits_placement &&
                         x.facts.bits.test(core::kFactFinalStage) == x.o.final_stage &&
                         x.facts.bits.test(core::kFactPlacementsSeen) == x.o.placements_seen &&
                         x.facts.bits.test(core::kFactMotionDone) == x.o.motion_done;
      for (int ring = 0; ring < rings; ++ring)
        wait_agrees = wait_agrees &&
                      x.facts.bits.test(core::kFactRingSeenRecently + ring) == oracle_seen_recently(x.o, ring, k.thresholds.ring_recent_ns) &&
                      x.facts.bits.test(core::kFactRingOutOfReach + ring) == x.o.ring_out_of_reach[static_cast<std::size_t>(ring)] &&
                      x.facts.bits.test(core::kFactPushesExhausted + ring) ==
                          (x.o.push_attempts[static_cast<std::size_t>(ring)] >= kOracleMaxPushes);
      wait_facts_agree += wait_agrees;
      EXPECT_TRUE(wait_agrees) << "situation " << s << ": the facts of the waits differ from the oracle's";

      // The choice three ways: core's engine, Konclude's inferences by priority band, the oracle.
      Conclusions want_concluded;
      const Choice want = oracle(x.o, k.thresholds.ring_recent_ns, &want_concluded);
      // The conclusions three ways: core's derived facts, Konclude's classes, the oracle.
      const Conclusions by_core_concluded{core::concluded(k.table, d.facts, core::kConcludeAwaitsSighting),
                                          core::concluded(k.table, d.facts, core::kConcludeNextStage),
                                          core::concluded(k.table, d.facts, core::kConcludePlacementUnseen)};
      const Conclusions by_konclude_concluded{got.count(kConclusionClass[0]) > 0, got.count(kConclusionClass[1]) > 0,
                                              got.count(kConclusionClass[2]) > 0};
      concluded_agree += by_core_concluded == want_concluded && by_konclude_concluded == want_concluded;
      awaits += want_concluded.awaits_sighting;
      stages += want_concluded.next_stage;
      unseen += want_concluded.placement_unseen;
      EXPECT_TRUE(by_core_concluded == want_concluded && by_konclude_concluded == want_concluded)
          << "situation " << s << ": the oracle concludes " << to_text(want_concluded) << ", core " << to_text(by_core_concluded)
          << ", Konclude " << to_text(by_konclude_concluded);
      ++oracle_chosen[static_cast<std::size_t>(want.action)];
      looks += want.action == TaskAction::kLookAside && !want.kept;
      contested += want.rules >= 2;
      ASSERT_NE(d.status, core::Status::kRuleConflict) << s;
      const Choice by_core{static_cast<TaskAction>(d.action), d.target_ring, d.status == core::Status::kActionKept};
      Choice by_konclude{static_cast<TaskAction>(x.o.current_action), x.o.target_ring, true};
      int band = -1;
      for (int a = 0; a < st::kTaskActionCount; ++a)
        if (got.count(kChoose[a]) && kActionBand[a] > band) {
          band = kActionBand[a];
          by_konclude = {static_cast<TaskAction>(a), x.o.target_ring, false};
        }
      if (!by_konclude.kept && (by_konclude.action == TaskAction::kMoveAndGrasp || by_konclude.action == TaskAction::kStop ||
                                by_konclude.action == TaskAction::kPushAway))
        by_konclude.target = got_targets.size() == 1 ? *got_targets.begin() : -2;
      oracle_core += by_core == want;
      oracle_konclude += by_konclude == want;
      if (!(by_core == want && by_konclude == want) && ++choice_mismatches <= 5)
        ADD_FAILURE() << "situation " << s << ": the oracle chooses " << to_text(want) << ", core " << to_text(by_core) << ", Konclude "
                      << to_text(by_konclude);
    }
  }
  for (int a = 0; a < st::kTaskActionCount; ++a) {
    EXPECT_GT(chosen[static_cast<std::size_t>(a)], 0) << "action " << a << " never chosen";
    EXPECT_GT(oracle_chosen[static_cast<std::size_t>(a)], 0) << "the oracle never chose action " << a;
  }
  EXPECT_EQ(class_mismatches, 0);
  EXPECT_EQ(choice_mismatches, 0);
  EXPECT_EQ(wait_facts_agree, from_observations);
  EXPECT_GT(looks, 0);
  EXPECT_EQ(concluded_agree, from_observations);
  EXPECT_GT(awaits, 0);
  EXPECT_GT(stages, 0);
  EXPECT_GT(unseen, 0);
  std::printf("Konclude cross-check (%s): the conclusions as the oracle's on %d of %d (AwaitsSighting %d, NextStage %d, "
              "PlacementUnseen %d)\n", GetParam(), concluded_agree, from_observations, awaits, stages, unseen);
  std::printf("Konclude cross-check (%s): the facts of the waits as the oracle's on %d of %d; the oracle chose LookAside in %d\n",
              GetParam(), wait_facts_agree, from_observations, looks);
  std::printf("Konclude cross-check (%s, %d rings): %d situations (%d from observations) in %d Konclude call(s); inferred classes "
              "differ on %d; next ring as the oracle's on %d of %d; choice (several action rules held in %d): oracle = core on %d, "
              "oracle = Konclude on %d of %d\n",
              GetParam(), rings, total, from_observations, calls, class_mismatches, next_ring_agree, from_observations, contested,
              oracle_core, oracle_konclude, from_observations);
}

}  // namespace
