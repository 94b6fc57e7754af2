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
  EXPECT_EQ(o.metrics.rules, 12);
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
  // 50 more copies of a rule (each with its own name) ground to more than kMaxRules rules.
  std::string text = shipped_text();
  const std::size_t begin = text.find("    <DLSafeRule>", text.find("rule-5-ring-slipped") - 200);
  const std::size_t end = text.find(kRuleEnd, begin) + std::string(kRuleEnd).size();
  const std::string rule = text.substr(begin, end - begin);
  std::string extra;
  for (int i = 0; i < 50; ++i) extra += replace(rule, "rule-5-ring-slipped", "copy-" + std::to_string(i));
  text.insert(end, extra);
  const std::string e = load_error(text);
  EXPECT_NE(e.find("more than core's capacity kMaxRules"), std::string::npos) << e;
  // The rules before the copies ground to 17 rules, so copy 47 is the 65th: its DLSafeRule line.
  EXPECT_NE(e.find("bad.owx:" + std::to_string(line_of(text, "copy-" + std::to_string(core::kMaxRules - 17)) - 1) + ":"), std::string::npos) << e;
}

TEST(KnowledgeLoader, RejectsMoreRingsThanCoreCapacity) {
  std::string text = shipped_text();
  std::string extra;
  for (int i = 0; i < 3; ++i) {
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
  // Move the open threshold to 60 mm in all three classes that use it: the loader follows.
  std::string text = shipped_text();
  for (int i = 0; i < 3; ++i)
    text = replace(text, "#double\">0.07</Literal>", "#double\">0.06</Literal>");
  const auto k = knowledge::compile_rules(knowledge::read_ontology_text(text, "t.owx"));
  EXPECT_EQ(k.thresholds.open_width, 0.06);
  EXPECT_EQ(k.thresholds.ring_width_min, 0.004);
  EXPECT_EQ(k.thresholds.start_tolerance, 0.005);
}

TEST(KnowledgeLoader, RejectsARestrictionThatDisagreesWithCorePredicates) {
  // ClosedGripper must be the complement of OpenGripper: (-inf, open_width).
  const std::string marker = "<EquivalentClasses><Class IRI=\"#ClosedGripper\"/>";
  std::string text = shipped_text();
  const std::size_t at = text.find(marker);
  const std::size_t v = text.find("0.07", at);
  text.replace(v, 4, "0.06");
  const std::string e = load_error(text);
  EXPECT_NE(e.find(":" + std::to_string(line_of(text, marker)) + ": ClosedGripper restricts gripperWidth to (-inf, 0.059999999999999998)"),
            std::string::npos) << e;
  EXPECT_NE(e.find("core computes !gripper_open as (-inf, 0.070000000000000007)"), std::string::npos) << e;
}

}  // namespace
