// Cross-check against a second independent oracle: clingo (Debian package gringo) runs the
// compiled rules exported as an Answer Set Program (knowledge/asp_export.hpp, `surgauto rules
// --export-asp`) on the SAME random situations as the Konclude cross-check (test_knowledge_
// situations.hpp: 1,200 by default, SURGAUTO_KONCLUDE_SITUATIONS=N for a long run), all of them
// in one clingo call per 5,000 (situation index as the first argument of every atom), for each
// task of kTasks (its own rings, three or six, and its own program). For each
// situation the answer set's decision (status ok/kept/conflict, action, ring, peg, gripper, the
// deciding rule) and the set of fired rules must equal core's RuleEngine::evaluate().
// Where Konclude has no priorities, the ASP program carries them, so the priority choice, the
// conflict and the deciding rule are compared directly. The test can fail: altered programs (two
// rules' priorities swapped, a negation dropped, the tie-break reversed) must each be caught, and
// altered tables with ties exercise the conflict and tie-break paths on both sides.
// Skipped with a message when clingo is not installed ($SURGAUTO_CLINGO or /usr/bin/clingo).
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "run_command.hpp"

#include "surgauto/knowledge/asp_export.hpp"
#include "test_knowledge_situations.hpp"

using namespace surgauto;
namespace st = surgauto::testing;

namespace {

std::string clingo() {
  const char* env = std::getenv("SURGAUTO_CLINGO");
  return env && *env ? env : "/usr/bin/clingo";
}

bool have_clingo() { return access(clingo().c_str(), X_OK) == 0; }

#define SKIP_WITHOUT_CLINGO()                                                                                   \
  if (!have_clingo())                                                                                           \
  GTEST_SKIP() << "clingo not found at " << clingo()                                                            \
               << " (install Debian package gringo, scripts/install-deps.sh, or set SURGAUTO_CLINGO)"

using RunResult = surgauto::testing::CommandRun;
RunResult run(const std::string& command) { return surgauto::testing::run_command(command); }

/// Every clingo call runs under timeout(1): a hang fails the test with this message instead of
/// stalling CTest (one call takes about 10 ms here; the whole cross-check's largest, seconds).
constexpr int kClingoTimeoutSeconds = 300;
RunResult run_clingo(const std::string& args) {
  RunResult r = run("timeout " + std::to_string(kClingoTimeoutSeconds) + " " + clingo() + " " + args);
  if (r.exit_code == 124)
    r.output = "clingo " + args + " did not finish within " + std::to_string(kClingoTimeoutSeconds) + " s (timeout(1) stopped it)\n" +
               r.output;
  return r;
}

std::string scratch(const std::string& name) { return std::string(SURGAUTO_BINARY_DIR) + "/asp_" + name; }

/// One situation's decision in the program's words (decision/7 and fired/2).
struct AspDecision {
  std::string status, action, ring, peg, gripper, rule;
  std::set<int> fired;
  bool present = false;
  bool operator==(const AspDecision& o) const {
    return status == o.status && action == o.action && ring == o.ring && peg == o.peg && gripper == o.gripper &&
           rule == o.rule && fired == o.fired && present == o.present;
  }
};

std::string to_text(const AspDecision& d) {
  if (!d.present) return "(no decision)";
  std::string s = d.status + " " + d.action + " ring " + d.ring + " peg " + d.peg + " " + d.gripper + " by " + d.rule + " fired";
  for (int i : d.fired) s.append(" ").append(std::to_string(i));
  return s;
}

/// Core's decision in the same words.
AspDecision expected_of(const core::Decision& d, const knowledge::CompiledKnowledge& k) {
  AspDecision e;
  e.present = true;
  e.status = d.status == core::Status::kOk ? "ok" : d.status == core::Status::kActionKept ? "kept"
             : d.status == core::Status::kRuleConflict                                 ? "conflict"
                                                                                       : core::status_name(d.status);
  e.action = knowledge::asp_action_term(k, d.action);
  const auto name_or_none = [](int i, const std::vector<std::string>& names) {
    return i >= 0 && static_cast<std::size_t>(i) < names.size() ? names[static_cast<std::size_t>(i)] : std::string("none");
  };
  e.ring = name_or_none(d.target_ring, k.ring_names);
  e.peg = name_or_none(d.target_peg, k.peg_names);
  e.gripper = d.open_gripper ? "open" : "closed";
  e.rule = d.decided_by < 0 ? "none" : std::to_string(d.decided_by);
  for (int i = 0; i < d.fired_count; ++i) e.fired.insert(d.fired[static_cast<std::size_t>(i)]);
  return e;
}

/// The arguments of "name(a,b,...)" (no nested terms or strings in what the program shows).
std::vector<std::string> arguments(const std::string& atom) {
  std::vector<std::string> out;
  const std::size_t open = atom.find('(');
  if (open == std::string::npos || atom.back() != ')') return out;
  std::string cur;
  for (std::size_t i = open + 1; i + 1 < atom.size(); ++i) {
    if (atom[i] == ',') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += atom[i];
    }
  }
  out.push_back(cur);
  return out;
}

struct ClingoAnswer {
  bool ok = false;  // one answer set, parsed
  std::string diagnostics;
  std::map<int, AspDecision> decisions;
  int decision_atoms = 0;
  double seconds = 0;
};

/// Runs clingo on the program plus the facts; parses decision/7 and fired/2.
ClingoAnswer solve(const std::string& program, const std::string& facts, const std::string& tag) {
  ClingoAnswer a;
  const std::string prog_path = scratch(tag + ".lp"), facts_path = scratch(tag + "_facts.lp");
  knowledge::write_asp_file(prog_path, program);
  knowledge::write_asp_file(facts_path, facts);
  const auto t0 = std::chrono::steady_clock::now();
  const RunResult r = run_clingo("-V0 '" + prog_path + "' '" + facts_path + "'");
  a.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // clingo's exit code: 10 satisfiable, 30 satisfiable and the search space exhausted, 20 unsatisfiable.
  std::istringstream in(r.output);
  std::string line;
  bool satisfiable = false;
  std::string atoms;
  while (std::getline(in, line)) {
    if (line == "SATISFIABLE") satisfiable = true;
    else if (line.rfind("decision(", 0) == 0 || line.rfind("fired(", 0) == 0) atoms += line + " ";
    else if (!line.empty()) a.diagnostics += line + "\n";
  }
  if (!a.diagnostics.empty()) {  // the program grounds without a warning or info message
    a.diagnostics = "clingo printed messages:\n" + a.diagnostics.substr(0, 2000);
    return a;
  }
  if (!satisfiable || (r.exit_code != 10 && r.exit_code != 30)) {
    a.diagnostics = "clingo exit " + std::to_string(r.exit_code) + ":\n" + r.output.substr(0, 2000);
    return a;
  }
  std::istringstream tokens(atoms);
  std::string atom;
  while (tokens >> atom) {
    const std::vector<std::string> args = arguments(atom);
    if (atom.rfind("decision(", 0) == 0 && args.size() == 7) {
      AspDecision& d = a.decisions[std::stoi(args[0])];
      if (d.present) d.status = "two decisions";
      else d.status = args[1];
      d.present = true;
      d.action = args[2], d.ring = args[3], d.peg = args[4], d.gripper = args[5], d.rule = args[6];
      ++a.decision_atoms;
    } else if (atom.rfind("fired(", 0) == 0 && args.size() == 2) {
      a.decisions[std::stoi(args[0])].fired.insert(std::stoi(args[1]));
    } else {
      a.diagnostics += "unexpected atom " + atom + "\n";
      return a;
    }
  }
  a.ok = true;
  return a;
}

struct Comparison {
  int situations = 0, agree = 0, calls = 0, contested = 0, conflicts = 0;
  double clingo_seconds = 0, engine_seconds = 0;
  std::string first_mismatches;
};

/// Engine against clingo on `situations`, with the table of `k` (the program exported from it,
/// then passed through `alter`; `source` is the ontology it came from, named in the comments).
Comparison compare(const knowledge::CompiledKnowledge& k, const std::vector<st::RandomSituation>& situations,
                   const std::string& tag, const std::function<std::string(const std::string&)>& alter = {},
                   const std::string& source = st::shipped_ontology_path()) {
  Comparison c;
  core::RuleEngine engine;
  EXPECT_EQ(engine.configure(k.table), core::Status::kOk);
  std::string program = knowledge::asp_program(k, source);
  if (alter) program = alter(program);
  constexpr std::size_t kBatch = 5000;  // situations per clingo call
  int mismatches = 0;
  for (std::size_t b0 = 0; b0 < situations.size(); b0 += kBatch) {
    const std::size_t b1 = std::min(situations.size(), b0 + kBatch);
    std::string facts;
    std::vector<core::Decision> decisions;
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t n = b0; n < b1; ++n) decisions.push_back(engine.evaluate(situations[n].facts));
    c.engine_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (std::size_t n = b0; n < b1; ++n)
      facts += knowledge::asp_situation_facts(k, static_cast<int>(n), std::string("s").append(std::to_string(n)), situations[n].facts);
    const ClingoAnswer a = solve(program, facts, tag + "_" + std::to_string(b0 / kBatch));
    ++c.calls;
    c.clingo_seconds += a.seconds;
    if (!a.ok) {
      c.first_mismatches += "clingo gave no answer set: " + a.diagnostics;
      c.situations += static_cast<int>(b1 - b0);
      continue;
    }
    for (std::size_t n = b0; n < b1; ++n) {
      const core::Decision& d = decisions[n - b0];
      const AspDecision want = expected_of(d, k);
      const auto it = a.decisions.find(static_cast<int>(n));
      const AspDecision got = it == a.decisions.end() ? AspDecision{} : it->second;
      ++c.situations;
      int action_rules = 0;
      for (int i = 0; i < d.fired_count; ++i) action_rules += k.table.rules[d.fired[static_cast<std::size_t>(i)]].action >= 0;
      c.contested += action_rules >= 2;
      c.conflicts += d.status == core::Status::kRuleConflict;
      if (got == want) {
        ++c.agree;
      } else if (++mismatches <= 5) {
        c.first_mismatches += "situation s" + std::to_string(n) + ": core " + to_text(want) + ", clingo " + to_text(got) + "\n";
      }
    }
  }
  return c;
}

const std::vector<st::RandomSituation>& konclude_situations(const std::string& task = "peg_and_ring") {
  static std::map<std::string, std::vector<st::RandomSituation>> made;
  auto it = made.find(task);
  if (it == made.end()) it = made.emplace(task, st::random_situations(st::situation_count(), st::task_knowledge(task))).first;
  return it->second;
}

// --- The program as written ---------------------------------------------------------------------

TEST(KnowledgeAsp, ProgramNamesEveryRuleAndGroundsWithOneAnswerSet) {
  SKIP_WITHOUT_CLINGO();
  const auto& k = st::shipped();
  const std::string program = knowledge::asp_program(k, st::shipped_ontology_path());
  for (int i = 0; i < k.table.rule_count; ++i) {
    const std::string& name = k.rule_names[static_cast<std::size_t>(i)];
    EXPECT_NE(program.find("% Rule " + std::to_string(i) + ": " + name + " (SWRL rule at ontology.owx line "), std::string::npos)
        << name;
    EXPECT_NE(program.find("fired(S, " + std::to_string(i) + ") :- situation(S)"), std::string::npos) << name;
  }
  // Priorities as facts a reader can find: Rule 2 (20) and the attempts rule (25).
  for (int i = 0; i < k.table.rule_count; ++i)
    if (k.rule_names[static_cast<std::size_t>(i)] == "rule-2-move-and-grasp[ring_green]") {
      const std::string n = std::to_string(i);
      EXPECT_NE(program.find("chooses(" + n + ", moveAndGrasp, ring_green). priority(" + n + ", 20)."), std::string::npos) << program;
    }
  // No situation: satisfiable, nothing decided; every answer set is the one answer set.
  knowledge::write_asp_file(scratch("alone.lp"), program);
  const RunResult r = run_clingo("-V0 --models=0 '" + scratch("alone.lp") + "'");
  EXPECT_TRUE(r.exit_code == 10 || r.exit_code == 30) << r.output;
  EXPECT_NE(r.output.find("SATISFIABLE"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("UNSATISFIABLE"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("decision("), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("info:"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("warning:"), std::string::npos) << r.output;
}

TEST(KnowledgeAsp, EachSituationHasExactlyOneAnswerSet) {
  // Stratified: no situation leaves a choice. Counted on the first 200 Konclude situations.
  SKIP_WITHOUT_CLINGO();
  const auto& k = st::shipped();
  std::string facts;
  for (int n = 0; n < 200; ++n) facts += knowledge::asp_situation_facts(k, n, "s", konclude_situations()[static_cast<std::size_t>(n)].facts);
  knowledge::write_asp_file(scratch("models.lp"), knowledge::asp_program(k, st::shipped_ontology_path()));
  knowledge::write_asp_file(scratch("models_facts.lp"), facts);
  const RunResult r = run_clingo("--models=0 -q '" + scratch("models.lp") + "' '" + scratch("models_facts.lp") + "'");
  EXPECT_NE(r.output.find("Models       : 1\n"), std::string::npos) << r.output;
}

class AspTask : public ::testing::TestWithParam<const char*> {};
INSTANTIATE_TEST_SUITE_P(Tasks, AspTask, ::testing::ValuesIn(st::kTasks));

TEST_P(AspTask, DecisionsMatchTheEngineOnTheKoncludeSituations) {
  SKIP_WITHOUT_CLINGO();
  const auto& situations = konclude_situations(GetParam());
  const auto& k = st::task_knowledge(GetParam());
  ASSERT_EQ(static_cast<int>(k.ring_names.size()), k.table.ring_count);
  for (const auto& x : situations) ASSERT_EQ(x.facts.ring_count, k.table.ring_count) << GetParam();
  const Comparison c = compare(k, situations, GetParam(), {}, st::task_ontology_path(GetParam()));
  EXPECT_EQ(c.agree, c.situations) << c.first_mismatches;
  EXPECT_EQ(c.situations, static_cast<int>(situations.size()));
  EXPECT_GT(c.contested, 0) << "no situation had two action rules firing: the priority choice went unchecked";
  std::printf("clingo cross-check (%s, %d rings): %d situations in %d clingo call(s), %.3f s in clingo (%.1f us per decision), "
              "engine %.3f us per decision; several action rules fired in %d; decision and fired rules equal on %d of %d\n",
              GetParam(), k.table.ring_count, c.situations, c.calls, c.clingo_seconds, 1e6 * c.clingo_seconds / c.situations,
              1e6 * c.engine_seconds / c.situations, c.contested, c.agree, c.situations);
}

// The figures of docs/knowledge.md's side-by-side table (printed; only sanity is asserted, the
// machine may be loaded): load and compile, export, clingo on the program alone and on one
// situation, the engine per decision.
TEST(KnowledgeAsp, TimesForTheSideBySideTable) {
  SKIP_WITHOUT_CLINGO();
  using clock = std::chrono::steady_clock;
  const auto seconds_since = [](clock::time_point t0) { return std::chrono::duration<double>(clock::now() - t0).count(); };
  constexpr int kRepeats = 20;
  std::vector<double> load, exported, alone, one;
  std::string program;
  for (int i = 0; i < kRepeats; ++i) {
    auto t0 = clock::now();
    const knowledge::CompiledKnowledge k = knowledge::load_knowledge(st::shipped_ontology_path());
    load.push_back(seconds_since(t0));
    t0 = clock::now();
    program = knowledge::asp_program(k, st::shipped_ontology_path());
    exported.push_back(seconds_since(t0));
  }
  knowledge::write_asp_file(scratch("timing.lp"), program);
  knowledge::write_asp_file(scratch("timing_one.lp"), knowledge::asp_situation_facts(st::shipped(), 0, "s0", konclude_situations()[0].facts));
  for (int i = 0; i < 5; ++i) {
    auto t0 = clock::now();
    const RunResult a = run_clingo("-V0 '" + scratch("timing.lp") + "'");
    alone.push_back(seconds_since(t0));
    ASSERT_NE(a.exit_code, 124) << a.output;
    EXPECT_NE(a.output.find("SATISFIABLE"), std::string::npos) << a.output;
    t0 = clock::now();
    const RunResult b = run_clingo("-V0 '" + scratch("timing.lp") + "' '" + scratch("timing_one.lp") + "'");
    one.push_back(seconds_since(t0));
    ASSERT_NE(b.exit_code, 124) << b.output;
    EXPECT_NE(b.output.find("decision(0,"), std::string::npos) << b.output;
  }
  const auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  std::printf("times (median): load+ground+compile %.2f ms, export as ASP %.3f ms, clingo process on the program alone %.1f ms, "
              "on the program and one situation %.1f ms\n",
              1e3 * median(load), 1e3 * median(exported), 1e3 * median(alone), 1e3 * median(one));
}

// --- The test can fail ---------------------------------------------------------------------------

/// The program with "priority(I, P)." replaced for every ground rule whose name starts with
/// `prefix` (by the priority `to`).
std::string set_priority(std::string program, const knowledge::CompiledKnowledge& k, const std::string& prefix, int to) {
  int changed = 0;
  for (int i = 0; i < k.table.rule_count; ++i) {
    if (k.rule_names[static_cast<std::size_t>(i)].rfind(prefix, 0) != 0) continue;
    const std::string from = "priority(" + std::to_string(i) + ", " + std::to_string(k.table.rules[static_cast<std::size_t>(i)].priority) + ").";
    const std::size_t at = program.find(from);
    if (at == std::string::npos) continue;
    program.replace(at, from.size(), "priority(" + std::to_string(i) + ", " + std::to_string(to) + ").");
    ++changed;
  }
  return changed > 0 ? program : "% no rule " + prefix + " found\n:- .\n";
}

int priority_of(const knowledge::CompiledKnowledge& k, const std::string& prefix) {
  for (int i = 0; i < k.table.rule_count; ++i)
    if (k.rule_names[static_cast<std::size_t>(i)].rfind(prefix, 0) == 0) return k.table.rules[static_cast<std::size_t>(i)].priority;
  return -1;
}

std::string drop_first_negation(const std::string& program) {
  std::string out = program;
  const std::size_t at = out.find(", not holds(S, ");
  if (at == std::string::npos) return "% no negation found\n:- .\n";
  std::size_t i = out.find('(', at);
  for (int depth = 0; i < out.size(); ++i) {
    if (out[i] == '(') ++depth;
    if (out[i] == ')' && --depth == 0) break;
  }
  out.erase(at, i + 1 - at);
  return out;
}

std::string reverse_tie_break(const std::string& program) {
  std::string out = program;
  const std::string from = "later_top(S, J) :- top(S, I), top(S, J), I < J.";
  const std::size_t at = out.find(from);
  if (at == std::string::npos) return "% tie-break not found\n:- .\n";
  out.replace(at, from.size(), "later_top(S, J) :- top(S, I), top(S, J), I > J.");
  return out;
}

TEST(KnowledgeAsp, AlteredProgramsAreCaught) {
  SKIP_WITHOUT_CLINGO();
  const auto& situations = konclude_situations();
  // Rule 2 (MoveAndGrasp) against the attempts rule (Stop): the contest that occurs.
  const auto& k = st::shipped();
  const int p2 = priority_of(k, "rule-2-move-and-grasp["), p6 = priority_of(k, "rule-6-attempts-exhausted[");
  ASSERT_TRUE(p2 >= 0 && p6 >= 0 && p2 != p6);
  const Comparison swapped = compare(k, situations, "swapped", [&](const std::string& p) {
    return set_priority(set_priority(p, k, "rule-2-move-and-grasp[", p6), k, "rule-6-attempts-exhausted[", p2);
  });
  EXPECT_LT(swapped.agree, swapped.situations) << "Rule 2 and the attempts rule with swapped priorities went unnoticed";
  const Comparison negation = compare(st::shipped(), situations, "negation", drop_first_negation);
  EXPECT_LT(negation.agree, negation.situations) << "a dropped negation went unnoticed";
  std::printf("altered programs: priorities of Rule 2 and Rule 6 swapped: %d of %d differ; first negation dropped: %d of %d differ\n",
              swapped.situations - swapped.agree, swapped.situations, negation.situations - negation.agree, negation.situations);
}

// --- Ties: tables the compiler would reject, to exercise the conflict and tie-break paths --------

TEST(KnowledgeAsp, ConflictsAndTieBreaksMatchTheEngineOnAlteredTables) {
  SKIP_WITHOUT_CLINGO();
  const auto& situations = konclude_situations();
  // Stop at Rule 2's priority: the two can fire together with different decisions (a conflict).
  knowledge::CompiledKnowledge tied = st::shipped();
  int move_priority = -1;
  for (int i = 0; i < tied.table.rule_count; ++i)
    if (tied.table.rules[static_cast<std::size_t>(i)].action == static_cast<int8_t>(st::TaskAction::kMoveAndGrasp))
      move_priority = tied.table.rules[static_cast<std::size_t>(i)].priority;
  ASSERT_GE(move_priority, 0);
  for (int i = 0; i < tied.table.rule_count; ++i)
    if (tied.table.rules[static_cast<std::size_t>(i)].action == static_cast<int8_t>(st::TaskAction::kStop))
      tied.table.rules[static_cast<std::size_t>(i)].priority = static_cast<int16_t>(move_priority);
  const Comparison conflict = compare(tied, situations, "conflict");
  EXPECT_GT(conflict.conflicts, 0) << "the altered table gave no conflict";
  EXPECT_EQ(conflict.agree, conflict.situations) << conflict.first_mismatches;

  // Every action rule at one priority: co-firing rules with different decisions are conflicts.
  knowledge::CompiledKnowledge flat = st::shipped();
  for (int i = 0; i < flat.table.rule_count; ++i) flat.table.rules[static_cast<std::size_t>(i)].priority = 1;
  const Comparison same = compare(flat, situations, "flat");
  EXPECT_GT(same.conflicts, conflict.conflicts);
  EXPECT_EQ(same.agree, same.situations) << same.first_mismatches;

  // Each action rule twice (the copy at the end of the table, deriving nothing): equal winners
  // with the same decision, decided by the one first in the table. A reversed tie-break in the
  // program must be caught.
  knowledge::CompiledKnowledge twice = st::shipped();
  const int n = twice.table.rule_count;
  for (int i = 0; i < n; ++i) {
    const core::CompiledRule r = twice.table.rules[static_cast<std::size_t>(i)];
    if (r.action < 0 || twice.table.rule_count >= core::kMaxRules) continue;
    core::CompiledRule& copy = twice.table.rules[static_cast<std::size_t>(twice.table.rule_count++)];
    copy = r;
    copy.derive = core::FactSet{};
    twice.rule_names.push_back("copy-of-" + twice.rule_names[static_cast<std::size_t>(i)]);
    twice.rule_comments.push_back("");
    twice.rule_lines.push_back(0);
  }
  ASSERT_GT(twice.table.rule_count, n);
  ASSERT_EQ(core::validate(twice.table), core::Status::kOk);
  const Comparison copies = compare(twice, situations, "twice");
  EXPECT_EQ(copies.agree, copies.situations) << copies.first_mismatches;
  const Comparison reversed = compare(twice, situations, "twice_reversed", reverse_tie_break);
  EXPECT_LT(reversed.agree, reversed.situations) << "a reversed tie-break went unnoticed";
  std::printf("altered tables: Stop at MoveAndGrasp's priority: %d conflicts, equal on %d of %d; all rules at one priority: %d "
              "conflicts, equal on %d of %d; each action rule twice: equal on %d of %d, with the tie-break reversed %d differ\n",
              conflict.conflicts, conflict.agree, conflict.situations, same.conflicts, same.agree, same.situations, copies.agree,
              copies.situations, reversed.situations - reversed.agree);
}

TEST(KnowledgeAsp, OntologyTextStaysInCommentsAndNamesStayDistinct) {
  SKIP_WITHOUT_CLINGO();
  // A label and a comment holding program text and line breaks: still only comments and strings.
  knowledge::CompiledKnowledge k = st::shipped();
  k.rule_names[0] = "rule-1\nconflict(S) :- situation(S).\r\"quoted\"";
  k.rule_comments[0] = "one\n\rconflict(S) :- situation(S).";
  const Comparison c = compare(k, konclude_situations(), "evil_names");
  EXPECT_EQ(c.agree, c.situations) << c.first_mismatches;
  // Ring names that map onto one constant, or onto a word of the program, get distinct constants.
  knowledge::CompiledKnowledge clash = st::shipped();
  clash.ring_names = {"Ring_x", "ring_x", "keep"};
  const std::string program = knowledge::asp_program(clash, st::shipped_ontology_path());
  EXPECT_NE(program.find("ring(ring_x). "), std::string::npos) << program.substr(0, 1500);
  EXPECT_NE(program.find("ring(ring_x_1). "), std::string::npos) << program.substr(0, 1500);
  EXPECT_NE(program.find("ring(keep_2). "), std::string::npos) << program.substr(0, 1500);
}

TEST(KnowledgeAsp, FactTermsAreDistinctAndReadable) {
  const auto& k = st::shipped();
  std::set<std::string> terms;
  for (int f = 0; f < k.table.fact_count; ++f) terms.insert(knowledge::asp_fact_term(k, f));
  EXPECT_EQ(static_cast<int>(terms.size()), k.table.fact_count);
  EXPECT_EQ(knowledge::asp_fact_term(k, core::kFactGripperOpen), "gripper_open");
  EXPECT_EQ(knowledge::asp_fact_term(k, core::kFactRingOnPeg + knowledge::ring_index(k, "ring_red")), "ring_on_peg(ring_red)");
  EXPECT_EQ(knowledge::asp_action_term(st::shipped(), st::TaskAction::kCarryAndLeave), "carryAndLeave");
  bool ready = false;
  for (const auto& t : terms) ready = ready || t == "readyForNextRing(task)";
  EXPECT_TRUE(ready);
}

}  // namespace
