// The ontology loader: the shipped file opens cleanly with the expected size, and every kind of
// bad input is rejected with an InputError that names the file and the offending element's line.
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "surgauto/io/input_error.hpp"
#include "surgauto/knowledge/ontology_reader.hpp"
#include "test_knowledge_support.hpp"

using namespace surgauto;
namespace st = surgauto::testing;

namespace {

std::string shipped_text() {
  std::ifstream in(st::shipped_ontology_path());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

int line_of(const std::string& text, const std::string& what) {
  const std::size_t p = text.find(what);
  EXPECT_NE(p, std::string::npos) << what;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(p), '\n'));
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t p = text.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) text.replace(p, from.size(), to);
  return text;
}

// Compiles text; returns the error message ("" when it loaded).
std::string load_error(const std::string& text) {
  try {
    (void)knowledge::compile_rules(knowledge::read_ontology_text(text, "bad.owx"));
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.file(), "bad.owx");
    return e.what();
  }
  return "";
}

const char* kRuleEnd = "    </DLSafeRule>\n";

TEST(KnowledgeLoader, ShippedOntologyMetrics) {
  const std::string text = shipped_text();
  const auto o = knowledge::read_ontology_file(st::shipped_ontology_path());
  // Independent counts: the declarations and rules as they appear in the text.
  EXPECT_EQ(o.metrics.classes, count(text, "<Declaration><Class "));
  EXPECT_EQ(o.metrics.object_properties, count(text, "<Declaration><ObjectProperty "));
  EXPECT_EQ(o.metrics.data_properties, count(text, "<Declaration><DataProperty "));
  EXPECT_EQ(o.metrics.individuals, count(text, "<Declaration><NamedIndividual "));
  EXPECT_EQ(o.metrics.rules, count(text, "<DLSafeRule>"));
  EXPECT_EQ(o.metrics.rules, SURGAUTO_SHIPPED_SWRL_RULES);  // the same count, made by CMake at configure time
  // Top-level elements are the lines indented by four spaces that open an element.
  int top_level = 0;
  std::istringstream lines(text);
  for (std::string l; std::getline(lines, l);)
    if (l.size() > 5 && l.compare(0, 5, "    <") == 0 && std::isupper(static_cast<unsigned char>(l[5]))) ++top_level;
  const int non_logical = count(text, "<Declaration>") + count(text, "<AnnotationAssertion>") + count(text, "<Prefix ");
  EXPECT_EQ(o.metrics.logical_axioms, top_level - non_logical - 1 /* the ontology annotation */);
  EXPECT_EQ(load_error(text), "");
}

TEST(KnowledgeLoader, RejectsTextThatIsNotXml) {
  const std::string e = load_error("this is not xml\n<");
  EXPECT_NE(e.find("bad.owx:"), std::string::npos) << e;
  EXPECT_NE(e.find("not well-formed XML"), std::string::npos) << e;
}

TEST(KnowledgeLoader, RejectsXmlThatIsNotOwlXml) {
  const std::string rdf = "<?xml version=\"1.0\"?>\n<rdf:RDF xmlns:rdf=\"http://www.w3.org/1999/02/22-rdf-syntax-ns#\"/>\n";
  EXPECT_NE(load_error(rdf).find("bad.owx:2: not OWL/XML"), std::string::npos) << load_error(rdf);
  const std::string no_ns = "<Ontology ontologyIRI=\"http://x\"/>";
  EXPECT_NE(load_error(no_ns).find("not OWL/XML"), std::string::npos);
}

TEST(KnowledgeLoader, RejectsABuiltInAtom) {
  const std::string marker = "<DataPropertyAtom><DataProperty IRI=\"#gripperMoving\"/><Variable IRI=\"urn:swrl:var#g\"/>";
  const std::string bad = replace(shipped_text(), marker,
                                  "<BuiltInAtom IRI=\"http://www.w3.org/2003/11/swrlb#lessThan\"><Variable IRI=\"urn:swrl:var#g\"/>"
                                  "<Literal>1</Literal></BuiltInAtom>\n" + marker);
  const std::string e = load_error(bad);
  EXPECT_NE(e.find("bad.owx:" + std::to_string(line_of(bad, "<BuiltInAtom")) + ": SWRL built-in"), std::string::npos) << e;
}

TEST(KnowledgeLoader, RejectsAnUnknownAtomType) {
  const std::string bad = replace(shipped_text(), "        </Body>",
                                  "<SameIndividualAtom><Variable IRI=\"urn:swrl:var#t\"/><Variable IRI=\"urn:swrl:var#g\"/></SameIndividualAtom>\n        </Body>");
  const std::string e = load_error(bad);
  EXPECT_NE(e.find(":" + std::to_string(line_of(bad, "<SameIndividualAtom")) + ": unknown SWRL atom <SameIndividualAtom>"), std::string::npos) << e;
}

TEST(KnowledgeLoader, RejectsAnUndeclaredEntity) {
  const std::string bad = replace(shipped_text(), "<Declaration><DataProperty IRI=\"#gripperMoving\"/></Declaration>", "");
  const std::string e = load_error(bad);
  const int first_use = line_of(bad, "<DataProperty IRI=\"#gripperMoving\"/>");
  EXPECT_NE(e.find(":" + std::to_string(first_use) + ": undeclared data property gripperMoving"), std::string::npos) << e;
}

TEST(KnowledgeLoader, RejectsAHeadVariableTheBodyDoesNotBind) {
  const std::string bad = replace(shipped_text(), "<Head>\n                <ClassAtom><Class IRI=\"#ReadyForNextRing\"/><Variable IRI=\"urn:swrl:var#t\"/></ClassAtom>",
                                  "<Head>\n                <ClassAtom><Class IRI=\"#ReadyForNextRing\"/><Variable IRI=\"urn:swrl:var#z\"/></ClassAtom>");
  const std::string e = load_error(bad);
  EXPECT_NE(e.find(":" + std::to_string(line_of(bad, "urn:swrl:var#z")) + ": head variable ?z is not bound"), std::string::npos) << e;
}

TEST(KnowledgeLoader, RejectsARuleSetLargerThanCoreCapacity) {
  // kMaxRules more copies of a rule (each with its own name) ground to more than kMaxRules rules.
  std::string text = shipped_text();
  const std::size_t begin = text.find("    <DLSafeRule>", text.find("rule-5-ring-slipped") - 200);
  const std::size_t end = text.find(kRuleEnd, begin) + std::string(kRuleEnd).size();
  const std::string rule = text.substr(begin, end - begin);
  std::string extra;
  for (int i = 0; i < core::kMaxRules; ++i) extra += replace(rule, "rule-5-ring-slipped", "copy-" + std::to_string(i));
  text.insert(end, extra);
  const std::string e = load_error(text);
  EXPECT_NE(e.find("more than core's capacity kMaxRules"), std::string::npos) << e;
  // The rules before the copies ground to 17 rules, so copy kMaxRules - 17 is the one past the
  // capacity: its DLSafeRule line.
  EXPECT_NE(e.find("bad.owx:" + std::to_string(line_of(text, "copy-" + std::to_string(core::kMaxRules - 17)) - 1) + ":"), std::string::npos) << e;
}

TEST(KnowledgeLoader, RejectsMoreRingsThanCoreCapacity) {
  std::string text = shipped_text();
  std::string extra;
  for (int i = 0; i < core::kMaxRings - 2; ++i) {  // 3 shipped rings + kMaxRings - 2: one too many
    const std::string n = "#ring_extra" + std::to_string(i);
    extra += "<Declaration><NamedIndividual IRI=\"" + n + "\"/></Declaration>\n<ClassAssertion><Class IRI=\"#Ring\"/><NamedIndividual IRI=\"" + n + "\"/></ClassAssertion>\n";
  }
  text = replace(text, "</Ontology>", extra + "</Ontology>");
  EXPECT_NE(load_error(text).find("more rings than core's capacity"), std::string::npos) << load_error(text);
}

TEST(KnowledgeLoader, RejectsConflictingRulesWithoutPriority) {
  // Give Rule 5 the priority of Rule 4: the loader cannot prove them exclusive (that needs
  // "all rings placed" versus "this ring off its peg"), so it demands a priority.
  std::string text = shipped_text();
  const std::size_t at = text.find("rule-5-replan-at-failure");
  const std::size_t p = text.find(">50<", at);
  text.replace(p, 4, ">10<");
  const std::string e = load_error(text);
  EXPECT_NE(e.find("can fire together with different decisions and the same priority 10"), std::string::npos) << e;
  EXPECT_NE(e.find("rule-4-end-of-task"), std::string::npos) << e;
}

TEST(KnowledgeLoader, RejectsImportsAndUnknownAxioms) {
  std::string text = replace(shipped_text(), "    <Annotation>\n", "    <Import>http://example.org/other.owl</Import>\n    <Annotation>\n");
  EXPECT_NE(load_error(text).find(":" + std::to_string(line_of(text, "<Import>")) + ": owl:imports is not supported"), std::string::npos);
  text = replace(shipped_text(), "    <Annotation>\n", "    <Frobnicate/>\n    <Annotation>\n");
  EXPECT_NE(load_error(text).find("unknown OWL/XML element <Frobnicate>"), std::string::npos);
}

TEST(KnowledgeLoader, RejectsAnObservedFactInARuleHead) {
  const std::string bad = replace(shipped_text(), "<Head>\n                <ClassAtom><Class IRI=\"#ReadyForNextRing\"/><Variable IRI=\"urn:swrl:var#t\"/></ClassAtom>",
                                  "<Head>\n                <DataPropertyAtom><DataProperty IRI=\"#gripperMoving\"/><Variable IRI=\"urn:swrl:var#g\"/>"
                                  "<Literal datatypeIRI=\"http://www.w3.org/2001/XMLSchema#boolean\">true</Literal></DataPropertyAtom>");
  EXPECT_NE(load_error(bad).find("cannot assert the observed fact gripperMoving"), std::string::npos) << load_error(bad);
}

TEST(KnowledgeLoader, RejectsAnUnknownRole) {
  const std::string bad = replace(shipped_text(), "observe:gripper_moving", "observe:gripper_temperature");
  EXPECT_NE(load_error(bad).find("unknown observed fact 'gripper_temperature'"), std::string::npos);
}

TEST(KnowledgeLoader, MissingFileIsAnInputError) {
  EXPECT_THROW(knowledge::load_knowledge("/nonexistent/x.owx"), io::InputError);
}

}  // namespace

namespace {

TEST(KnowledgeLoader, ThresholdsAreReadFromTheDatatypeRestrictions) {
  // Move the open threshold to 30 mm in all three classes that use it: the loader follows.
  std::string text = shipped_text();
  for (int i = 0; i < 3; ++i)
    text = replace(text, "#double\">0.04</Literal>", "#double\">0.03</Literal>");
  const auto k = knowledge::compile_rules(knowledge::read_ontology_text(text, "t.owx"));
  EXPECT_EQ(k.thresholds.open_width, 0.03);
  EXPECT_EQ(k.thresholds.ring_width_min, 0.004);
  EXPECT_EQ(k.thresholds.start_tolerance, 0.005);
}

TEST(KnowledgeLoader, RejectsARestrictionThatDisagreesWithCorePredicates) {
  // ClosedGripper must be the complement of OpenGripper: (-inf, open_width).
  const std::string marker = "<EquivalentClasses><Class IRI=\"#ClosedGripper\"/>";
  std::string text = shipped_text();
  const std::size_t at = text.find(marker);
  const std::size_t v = text.find("0.04", at);
  text.replace(v, 4, "0.03");
  const std::string e = load_error(text);
  EXPECT_NE(e.find(":" + std::to_string(line_of(text, marker)) + ": ClosedGripper restricts gripperWidth to (-inf, 0.029999999999999999)"),
            std::string::npos) << e;
  EXPECT_NE(e.find("core computes !gripper_open as (-inf, 0.040000000000000001)"), std::string::npos) << e;
}

}  // namespace

namespace {

// The text without the DLSafeRule labelled `label`.
std::string without_rule(const std::string& text, const std::string& label) {
  const std::size_t at = text.find("<Literal>" + label + "</Literal>");
  EXPECT_NE(at, std::string::npos) << label;
  const std::size_t begin = text.rfind("    <DLSafeRule>", at);
  const std::size_t end = text.find(kRuleEnd, at) + std::string(kRuleEnd).size();
  return text.substr(0, begin) + text.substr(end);
}

const char* kMaxAssertion =
    "<DataPropertyAssertion><DataProperty IRI=\"#maxGraspAttempts\"/><NamedIndividual IRI=\"#task\"/>"
    "<Literal datatypeIRI=\"http://www.w3.org/2001/XMLSchema#integer\">4</Literal></DataPropertyAssertion>";

std::string with_max(const std::string& literal, const std::string& type = "integer") {
  std::string m = kMaxAssertion;
  m = replace(m, "#integer\">4<", "#" + type + "\">" + literal + "<");
  return replace(shipped_text(), kMaxAssertion, m);
}

TEST(KnowledgeLoader, TheAttemptsRolesLoad) {
  const auto& k = st::shipped();
  EXPECT_EQ(k.thresholds.max_grasp_attempts, 4);
  ASSERT_GT(k.fact_names.size(), static_cast<std::size_t>(core::kFactRingExhausted + 2));
  EXPECT_EQ(k.fact_names[core::kFactRingExhausted + 0], "attempts_exhausted(ring_red)");
  EXPECT_EQ(k.fact_names[core::kFactRingExhausted + 2], "attempts_exhausted(ring_blue)");
  EXPECT_EQ(k.fact_names[core::kFactCurrentAction + static_cast<int>(st::TaskAction::kStop)], "current_action(stop_task)");
  // The maximum is data: the loader follows the file.
  EXPECT_EQ(knowledge::compile_rules(knowledge::read_ontology_text(with_max("2"), "t.owx")).thresholds.max_grasp_attempts, 2);
  EXPECT_EQ(knowledge::compile_rules(knowledge::read_ontology_text(with_max("+7", "positiveInteger"), "t.owx"))
                .thresholds.max_grasp_attempts, 7);
}

TEST(KnowledgeLoader, RejectsABadMaximumOfGraspAttemptsNamingItsLine) {
  const int line = line_of(shipped_text(), kMaxAssertion);
  std::string e = load_error(with_max("0"));
  EXPECT_NE(e.find("bad.owx:" + std::to_string(line) + ": maxGraspAttempts of task is 0: the maximum of grasp attempts must be at least 1"),
            std::string::npos) << e;
  e = load_error(with_max("-3"));
  EXPECT_NE(e.find("bad.owx:" + std::to_string(line) + ": maxGraspAttempts of task is -3"), std::string::npos) << e;
  e = load_error(with_max("four"));
  EXPECT_NE(e.find("bad.owx:" + std::to_string(line) + ": maxGraspAttempts of task must be an integer literal (xsd:integer), found 'four'"),
            std::string::npos) << e;
  e = load_error(with_max("4.0", "double"));
  EXPECT_NE(e.find("bad.owx:" + std::to_string(line) + ": maxGraspAttempts of task must be an integer literal"), std::string::npos) << e;
  e = load_error(with_max("99999999999"));
  EXPECT_NE(e.find("must be an integer literal"), std::string::npos) << e;
  // Two different maxima: the second is named, with the line of the first.
  const std::string two = replace(shipped_text(), kMaxAssertion, std::string(kMaxAssertion) + "\n    " + replace(kMaxAssertion, ">4<", ">5<"));
  e = load_error(two);
  EXPECT_NE(e.find("bad.owx:" + std::to_string(line + 1) + ": maxGraspAttempts of task is 5, but line " + std::to_string(line) + " already gives 4"),
            std::string::npos) << e;
}

TEST(KnowledgeLoader, AMissingMaximumIsAnErrorOnlyWhenARuleTestsTheAttempts) {
  const std::string no_max = replace(shipped_text(), kMaxAssertion, "");
  const std::string e = load_error(no_max);
  const std::string atom = "<DataPropertyAtom><DataProperty IRI=\"#graspAttemptsExhausted\"/>";
  EXPECT_NE(e.find("bad.owx:" + std::to_string(line_of(no_max, atom)) +
                   ": rule rule-6-attempts-exhausted tests graspAttemptsExhausted (attempts_exhausted), but no individual has a "
                   "maxGraspAttempts value"),
            std::string::npos) << e;
  const std::string no_role = replace(shipped_text(), "<AnnotationAssertion><AnnotationProperty IRI=\"#surgautoRole\"/><IRI>#maxGraspAttempts</IRI><Literal>data:max_grasp_attempts</Literal></AnnotationAssertion>", "");
  EXPECT_NE(load_error(no_role).find("no data property has surgautoRole 'data:max_grasp_attempts'"), std::string::npos) << load_error(no_role);
  // Without the rule that tests it, no maximum is needed (core's default stays).
  const std::string neither = without_rule(no_max, "rule-6-attempts-exhausted");
  EXPECT_EQ(load_error(neither), "");
  EXPECT_EQ(knowledge::compile_rules(knowledge::read_ontology_text(neither, "t.owx")).thresholds.max_grasp_attempts,
            core::FactThresholds{}.max_grasp_attempts);
}

const char* kMaxLooks =
    "<DataPropertyAssertion><DataProperty IRI=\"#maxLookAttempts\"/><NamedIndividual IRI=\"#task\"/>"
    "<Literal datatypeIRI=\"http://www.w3.org/2001/XMLSchema#integer\">2</Literal></DataPropertyAssertion>";

TEST(KnowledgeLoader, TheMaximumOfLooksAsideIsTheOntologysAndNamedWhenBad) {
  EXPECT_EQ(st::shipped().thresholds.max_look_attempts, 2);
  for (const char* task : st::kTasks) EXPECT_EQ(st::task_knowledge(task).thresholds.max_look_attempts, 2) << task;
  const auto with_looks = [&](const std::string& literal) { return replace(shipped_text(), kMaxLooks, replace(kMaxLooks, ">2<", ">" + literal + "<")); };
  EXPECT_EQ(knowledge::compile_rules(knowledge::read_ontology_text(with_looks("3"), "t.owx")).thresholds.max_look_attempts, 3);
  const int line = line_of(shipped_text(), kMaxLooks);
  std::string e = load_error(with_looks("0"));
  EXPECT_NE(e.find("bad.owx:" + std::to_string(line) + ": maxLookAttempts of task is 0: the maximum of look attempts must be at least 1"),
            std::string::npos) << e;
  e = load_error(with_looks("two"));
  EXPECT_NE(e.find("bad.owx:" + std::to_string(line) + ": maxLookAttempts of task must be an integer literal (xsd:integer), found 'two'"),
            std::string::npos) << e;
  // Missing while rule-7 tests the looks left: the atom's line; without the rules that test them
  // (rule-7-look-aside, rule-7-placement-unseen) core's default stays.
  const std::string no_max = replace(shipped_text(), kMaxLooks, "");
  e = load_error(no_max);
  EXPECT_NE(e.find("bad.owx:" + std::to_string(line_of(no_max, "<DataPropertyAtom><DataProperty IRI=\"#lookAttemptsExhausted\"/>")) +
                   ": rule rule-7-look-aside tests lookAttemptsExhausted (looks_exhausted), but no individual has a maxLookAttempts value"),
            std::string::npos) << e;
  const std::string neither = without_rule(without_rule(no_max, "rule-7-look-aside"), "rule-7-placement-unseen");
  EXPECT_EQ(load_error(neither), "");
  EXPECT_EQ(knowledge::compile_rules(knowledge::read_ontology_text(neither, "t.owx")).thresholds.max_look_attempts,
            core::FactThresholds{}.max_look_attempts);
}

TEST(KnowledgeLoader, TheFactsOfTheWaitsAreObservedAndNamed) {
  const auto& k = st::shipped();
  EXPECT_EQ(k.fact_names[core::kFactPegsKnown], "pegs_known");
  EXPECT_EQ(k.fact_names[core::kFactWaitExpired], "wait_expired");
  EXPECT_EQ(k.fact_names[core::kFactLooksExhausted], "looks_exhausted");
  EXPECT_EQ(k.fact_names[core::kFactAwaitsPlacement], "awaits_placement");
  EXPECT_EQ(k.fact_names[core::kFactRingSeenRecently + 1], "ring_seen_recently(ring_green)");
  // The look aside needs a gesture no more than the others that take none.
  const std::string gesture = replace(shipped_text(), kMaxLooks, std::string(kMaxLooks) +
      "<DataPropertyAssertion><DataProperty IRI=\"#hasGesture\"/><NamedIndividual IRI=\"#look_from_the_side\"/>"
      "<Literal datatypeIRI=\"http://www.w3.org/2001/XMLSchema#string\">MoveAndGrasp</Literal></DataPropertyAssertion>");
  EXPECT_NE(load_error(gesture).find("action look_from_the_side runs the motion look_aside, which uses no gesture"), std::string::npos)
      << load_error(gesture);
}

TEST(KnowledgeLoader, RejectsMisusedAttemptsRolesNamingTheLine) {
  // The per-ring fact on an object property, and on a class; the maximum on an object property.
  std::string text = replace(shipped_text(), "<IRI>#graspAttemptsExhausted</IRI><Literal>observe:attempts_exhausted",
                             "<IRI>#hasRing</IRI><Literal>observe:attempts_exhausted");
  std::string e = load_error(text);
  EXPECT_NE(e.find(":" + std::to_string(line_of(text, "<IRI>#hasRing</IRI>")) +
                   ": surgautoRole 'observe:attempts_exhausted' needs a data property, hasRing is a object property"),
            std::string::npos) << e;
  text = replace(shipped_text(), "<IRI>#graspAttemptsExhausted</IRI><Literal>observe:attempts_exhausted",
                 "<IRI>#NextTargetRing</IRI><Literal>observe:attempts_exhausted");
  e = load_error(text);
  EXPECT_NE(e.find("the observed fact attempts_exhausted is per ring or action: map it onto a property"), std::string::npos) << e;
  text = replace(shipped_text(), "<IRI>#maxGraspAttempts</IRI><Literal>data:max_grasp_attempts", "<IRI>#hasRing</IRI><Literal>data:max_grasp_attempts");
  e = load_error(text);
  EXPECT_NE(e.find(":" + std::to_string(line_of(text, "<IRI>#hasRing</IRI><Literal>data:max")) +
                   ": surgautoRole 'data:max_grasp_attempts' needs a data property"),
            std::string::npos) << e;
  // A rule may not conclude the observed flag or the task data.
  const std::string head = "<Head>\n                <ClassAtom><Class IRI=\"#ReadyForNextRing\"/><Variable IRI=\"urn:swrl:var#t\"/></ClassAtom>";
  text = replace(shipped_text(), head,
                 "<Head>\n                <DataPropertyAtom><DataProperty IRI=\"#maxGraspAttempts\"/><Variable IRI=\"urn:swrl:var#t\"/>"
                 "<Literal datatypeIRI=\"http://www.w3.org/2001/XMLSchema#integer\">9</Literal></DataPropertyAtom>");
  e = load_error(text);
  EXPECT_NE(e.find(":" + std::to_string(line_of(text, "IRI=\"#maxGraspAttempts\"/><Variable")) + ": a rule head cannot change the task data maxGraspAttempts"),
            std::string::npos) << e;
}

TEST(KnowledgeLoader, TaskDataInARuleBodyIsTestedFromTheAssertions) {
  // A rule body may test static task data (here hasTargetPeg); it is evaluated while grounding,
  // like any asserted property, instead of escaping as an internal error.
  const std::string marker = "<ObjectPropertyAtom><ObjectProperty IRI=\"#isNextRing\"/><Variable IRI=\"urn:swrl:var#t\"/><Variable IRI=\"urn:swrl:var#r\"/></ObjectPropertyAtom>";
  const std::string text = replace(shipped_text(), marker,
                                   marker + "\n<ObjectPropertyAtom><ObjectProperty IRI=\"#hasTargetPeg\"/><Variable IRI=\"urn:swrl:var#r\"/>"
                                   "<NamedIndividual IRI=\"#peg_red\"/></ObjectPropertyAtom>");
  const auto k = knowledge::compile_rules(knowledge::read_ontology_text(text, "t.owx"));
  int grounds = 0;
  for (const std::string& n : k.rule_names) grounds += n.rfind("rule-2-move-and-grasp", 0) == 0 ? 1 : 0;
  EXPECT_EQ(grounds, 1);  // only ring_red's target peg is peg_red
}

TEST(KnowledgeLoader, ShippedActionsHaveTheirMotionsInTheirOrder) {
  // The actions are data: each individual with a hasMotion value, in the order of those
  // assertions, with the motion, gesture, obstacle radius and gripper command the file gives.
  const auto& k = st::shipped();
  ASSERT_EQ(k.table.action_count, st::kTaskActionCount);
  const char* names[] = {"MoveToStart", "MoveAndGrasp", "CarryAndLeave", "Drop", "End", "Stop", "LookAside", "PushAway"};
  const char* individuals[] = {"move_to_start", "move_and_grasp", "carry_and_leave", "drop", "end_of_task", "stop_task", "look_from_the_side",
                               "push_away"};
  const core::ActionMotion motions[] = {core::ActionMotion::kToStart, core::ActionMotion::kGrasp, core::ActionMotion::kPlace,
                                        core::ActionMotion::kRelease, core::ActionMotion::kFinish, core::ActionMotion::kAbort,
                                        core::ActionMotion::kLookAside, core::ActionMotion::kPush};
  // the paper: 3 cm moving to grasp, 8 cm carrying; the look aside states none (it keeps the
  // current action's potentials and gripper command: ActionSpec's defaults, never read)
  const double radii[] = {0.03, 0.03, 0.08, 0.03, 0.03, 0.03, 0.03, 0.03};
  const bool opens[] = {true, true, false, true, true, true, true, false};
  for (int a = 0; a < st::kTaskActionCount; ++a) {
    const core::ActionSpec& x = k.table.actions[static_cast<std::size_t>(a)];
    EXPECT_EQ(k.action_names[static_cast<std::size_t>(a)], names[a]);
    EXPECT_EQ(k.action_individuals[static_cast<std::size_t>(a)], individuals[a]);
    EXPECT_EQ(knowledge::action_index(k, names[a]), a);
    EXPECT_EQ(knowledge::action_index(k, individuals[a]), a);
    EXPECT_EQ(x.motion, motions[a]) << names[a];
    EXPECT_EQ(x.obstacle_radius, radii[a]) << names[a];
    EXPECT_EQ(x.opens_gripper, opens[a]) << names[a];
  }
  EXPECT_EQ(k.table.initial_action, st::kMoveToStart);
  ASSERT_EQ(k.gesture_names, (std::vector<std::string>{"MoveAndGrasp", "CarryAndLeave"}));
  EXPECT_EQ(k.table.actions[st::kMoveAndGrasp].gesture, 0);
  EXPECT_EQ(k.table.actions[st::kCarryAndLeave].gesture, 1);
  EXPECT_EQ(k.table.actions[st::kMoveToStart].gesture, core::kNoGesture);
  EXPECT_EQ(k.table.actions[st::kDrop].gesture, core::kNoGesture);
  EXPECT_EQ(k.table.actions[st::kPushAway].gesture, 0);  // the grasp's gesture
  EXPECT_EQ(core::targeted_actions(k.table), (1u << st::kMoveAndGrasp) | (1u << st::kCarryAndLeave) | (1u << st::kPushAway));
  EXPECT_EQ(knowledge::action_index(k, "Fly"), -1);
  EXPECT_EQ(knowledge::action_name(k, 9), "?");
}

TEST(KnowledgeLoader, AnOntologyWithoutStopLoads) {
  // Stop is a task's choice: without its rule and its hasMotion value the task has one action fewer.
  const std::string motion = "<DataPropertyAssertion><DataProperty IRI=\"#hasMotion\"/><NamedIndividual IRI=\"#stop_task\"/>"
                             "<Literal datatypeIRI=\"http://www.w3.org/2001/XMLSchema#string\">abort</Literal></DataPropertyAssertion>";
  ASSERT_NE(shipped_text().find(motion), std::string::npos);
  // (The rules that stop for a ring out of reach go with it.)
  const std::string text = replace(without_rule(without_rule(without_rule(shipped_text(), "rule-6-attempts-exhausted"),
                                                             "rule-9-out-of-reach-on-arrival"),
                                                "rule-9-out-of-reach"),
                                   motion, "");
  const auto k = knowledge::compile_rules(knowledge::read_ontology_text(text, "t.owx"));
  EXPECT_EQ(k.table.rule_count, SURGAUTO_SHIPPED_GROUND_RULES - 3 * SURGAUTO_SHIPPED_RINGS);  // each grounded once per ring
  EXPECT_EQ(k.table.action_count, st::kTaskActionCount - 1);
  EXPECT_EQ(knowledge::action_index(k, "Stop"), -1);
  // A rule that names stop_task then fails: without a motion it is not an action individual.
  const std::string with_rule = replace(shipped_text(), motion, "");
  EXPECT_NE(load_error(with_rule).find("stop_task is not an action individual"), std::string::npos) << load_error(with_rule);
}

TEST(KnowledgeLoader, ActionDataErrorsNameTheLine) {
  const std::string x = "http://www.w3.org/2001/XMLSchema#";
  const auto motion_of = [&](const std::string& ind, const std::string& m) {
    return "<DataPropertyAssertion><DataProperty IRI=\"#hasMotion\"/><NamedIndividual IRI=\"#" + ind +
           "\"/><Literal datatypeIRI=\"" + x + "string\">" + m + "</Literal></DataPropertyAssertion>";
  };
  const auto radius_of = [&](const std::string& ind, const std::string& r) {
    return "<DataPropertyAssertion><DataProperty IRI=\"#obstacleRadius\"/><NamedIndividual IRI=\"#" + ind +
           "\"/><Literal datatypeIRI=\"" + x + "double\">" + r + "</Literal></DataPropertyAssertion>";
  };
  const auto gesture_of = [&](const std::string& ind, const std::string& g) {
    return "<DataPropertyAssertion><DataProperty IRI=\"#hasGesture\"/><NamedIndividual IRI=\"#" + ind +
           "\"/><Literal datatypeIRI=\"" + x + "string\">" + g + "</Literal></DataPropertyAssertion>";
  };
  const std::string base = shipped_text();
  ASSERT_NE(base.find(motion_of("drop", "release")), std::string::npos);
  ASSERT_NE(base.find(radius_of("carry_and_leave", "0.08")), std::string::npos);
  ASSERT_NE(base.find(gesture_of("move_and_grasp", "MoveAndGrasp")), std::string::npos);
  // An unknown motion.
  std::string t = replace(base, motion_of("drop", "release"), motion_of("drop", "fly"));
  std::string e = load_error(t);
  EXPECT_NE(e.find(":" + std::to_string(line_of(t, ">fly<")) + ": hasMotion of drop is 'fly': the core's motions are"), std::string::npos) << e;
  // A radius that is not a positive number of metres, or none.
  t = replace(base, radius_of("carry_and_leave", "0.08"), radius_of("carry_and_leave", "-0.08"));
  e = load_error(t);
  EXPECT_NE(e.find(":" + std::to_string(line_of(t, ">-0.08<")) + ": obstacleRadius of carry_and_leave must be a number of metres"), std::string::npos) << e;
  t = replace(base, radius_of("carry_and_leave", "0.08"), "");
  EXPECT_NE(load_error(t).find("action carry_and_leave has no obstacleRadius value (metres)"), std::string::npos) << load_error(t);
  // A gesture on a motion that has none, or one that cannot be a file name.
  t = replace(base, motion_of("drop", "release"), motion_of("drop", "release") + gesture_of("drop", "MoveAndGrasp"));
  e = load_error(t);
  EXPECT_NE(e.find("action drop runs the motion release, which uses no gesture (only grasp, place and push do)"), std::string::npos) << e;
  t = replace(base, gesture_of("move_and_grasp", "MoveAndGrasp"), gesture_of("move_and_grasp", "../grasp"));
  e = load_error(t);
  EXPECT_NE(e.find(":" + std::to_string(line_of(t, ">../grasp<")) + ": hasGesture of move_and_grasp is '../grasp': a gesture name is"), std::string::npos) << e;
  // No to_start action: nowhere to begin.
  t = replace(base, motion_of("move_to_start", "to_start"), motion_of("move_to_start", "finish"));
  EXPECT_NE(load_error(t).find("no action has the motion to_start"), std::string::npos) << load_error(t);
  // A grasp and a place that name the same gesture share one DMP.
  t = replace(base, gesture_of("carry_and_leave", "CarryAndLeave"), gesture_of("carry_and_leave", "MoveAndGrasp"));
  const auto k = knowledge::compile_rules(knowledge::read_ontology_text(t, "t.owx"));
  EXPECT_EQ(k.gesture_names, std::vector<std::string>{"MoveAndGrasp"});
  EXPECT_EQ(k.table.actions[st::kCarryAndLeave].gesture, 0);
}

}  // namespace

namespace {

// The shipped ontology with a second stage: hasNextPeg (surgautoRole data:target_peg:2) moves every
// ring on to the peg of the next colour once all are on their first pegs; `assert` lists the rings
// given a second-stage peg.
std::string with_second_stage(const std::string& role, const std::vector<std::pair<std::string, std::string>>& assert) {
  std::string extra = "<Declaration><ObjectProperty IRI=\"#hasNextPeg\"/></Declaration>\n"
                      "<AnnotationAssertion><AnnotationProperty IRI=\"#surgautoRole\"/><IRI>#hasNextPeg</IRI><Literal>" +
                      role + "</Literal></AnnotationAssertion>\n";
  for (const auto& [ring, peg] : assert)
    extra += "<ObjectPropertyAssertion><ObjectProperty IRI=\"#hasNextPeg\"/><NamedIndividual IRI=\"#" + ring +
             "\"/><NamedIndividual IRI=\"#" + peg + "\"/></ObjectPropertyAssertion>\n";
  return replace(shipped_text(), "</Ontology>", extra + "</Ontology>");
}

TEST(KnowledgeLoader, ALaterStagesTargetsLoadAndTheirGapsAreRefused) {
  const std::vector<std::pair<std::string, std::string>> next = {
      {"ring_red", "peg_green"}, {"ring_green", "peg_blue"}, {"ring_blue", "peg_red"}};
  const knowledge::CompiledKnowledge k =
      knowledge::compile_rules(knowledge::read_ontology_text(with_second_stage("data:target_peg:2", next), "two.owx"));
  ASSERT_EQ(k.table.stage_count, 2);
  EXPECT_EQ(core::validate(k.table), core::Status::kOk);
  for (std::size_t r = 0; r < 3; ++r) {
    const std::string want = next[r].second;
    EXPECT_EQ(k.peg_names[static_cast<std::size_t>(k.table.stage_ring_peg[1][r])], want) << k.ring_names[r];
  }
  // The shipped ontology alone has one stage.
  EXPECT_EQ(knowledge::compile_rules(knowledge::read_ontology_text(shipped_text(), "one.owx")).table.stage_count, 1);
  // A ring without a peg in the stage, a stage after a gap, a stage beyond the capacity: refused.
  EXPECT_NE(load_error(with_second_stage("data:target_peg:2", {next[0], next[1]})).find("ring_blue has no peg in stage 2 (hasNextPeg)"),
            std::string::npos)
      << load_error(with_second_stage("data:target_peg:2", {next[0], next[1]}));
  EXPECT_NE(load_error(with_second_stage("data:target_peg:3", next)).find("'data:target_peg:3' without 'data:target_peg:2'"),
            std::string::npos)
      << load_error(with_second_stage("data:target_peg:3", next));
  EXPECT_NE(load_error(with_second_stage("data:target_peg:5", next)).find("the stage must be 2 .. kMaxStages = 4"), std::string::npos)
      << load_error(with_second_stage("data:target_peg:5", next));
}

}  // namespace
