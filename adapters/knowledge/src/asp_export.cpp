// The compiled rules as an Answer Set Program (asp_export.hpp).
//
// Why the program means what the engine computes: the engine runs the rules once, in table order,
// each testing the facts observed plus those derived by earlier rules; core::validate(RuleTable)
// guarantees that every rule deriving a fact comes before every rule testing it (positively or
// negatively). That order is a stratification, so the program has exactly one answer set, and in
// it a rule fires exactly when it fires in the engine.
#include "surgauto/knowledge/asp_export.hpp"

#include <cctype>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include "surgauto/io/input_error.hpp"

namespace surgauto::knowledge {
namespace {

/// An ASP constant from an ontology name: lower-case first letter, other characters outside
/// [A-Za-z0-9_] as '_'; "not" (a keyword) becomes "not_".
std::string identifier(const std::string& s) {
  std::string out;
  for (char c : s) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '_') ? c : '_';
  if (out.empty()) return "x_";
  if (std::isupper(static_cast<unsigned char>(out[0]))) out[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(out[0])));
  else if (!std::islower(static_cast<unsigned char>(out[0]))) out = "x_" + out;
  if (out == "not") out += '_';
  return out;
}

/// "name(a, b)" -> name(a,b) with every part an identifier; "name" -> name.
std::string term_of_name(const std::string& name) {
  const std::size_t open = name.find('(');
  if (open == std::string::npos || name.back() != ')') return identifier(name);
  std::string out = identifier(name.substr(0, open)) + "(";
  const std::string args = name.substr(open + 1, name.size() - open - 2);
  std::size_t pos = 0;
  while (true) {
    const std::size_t comma = args.find(',', pos);
    std::string a = args.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    while (!a.empty() && a.front() == ' ') a.erase(a.begin());
    while (!a.empty() && a.back() == ' ') a.pop_back();
    out += identifier(a);
    if (comma == std::string::npos) break;
    out += ',';
    pos = comma + 1;
  }
  return out + ")";
}

/// The terms of every fact of the table, distinct: a name that maps onto an earlier fact's term
/// gets its index appended to the functor.
std::vector<std::string> fact_terms(const CompiledKnowledge& k) {
  std::vector<std::string> terms;
  std::set<std::string> used;
  for (int f = 0; f < k.table.fact_count; ++f) {
    const std::string& name = static_cast<std::size_t>(f) < k.fact_names.size() ? k.fact_names[static_cast<std::size_t>(f)] : std::string();
    std::string t = name.empty() ? "f(" + std::to_string(f) + ")" : term_of_name(name);
    if (used.count(t)) {
      const std::size_t open = t.find('(');
      t = open == std::string::npos ? t + "_f" + std::to_string(f) : t.substr(0, open) + "_f" + std::to_string(f) + t.substr(open);
    }
    used.insert(t);
    terms.push_back(t);
  }
  return terms;
}

/// Distinct constants for names (rings or pegs), none of them a word the program uses itself
/// (none, keep): a clash gets "_<index>" appended.
std::vector<std::string> name_terms(const std::vector<std::string>& names) {
  std::vector<std::string> out;
  std::set<std::string> used = {"none", "keep"};
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::string t = identifier(names[i]);
    if (used.count(t)) t.append("_").append(std::to_string(i));
    used.insert(t);
    out.push_back(t);
  }
  return out;
}

std::string ring_term(const CompiledKnowledge& k, int ring) {
  if (ring < 0 || static_cast<std::size_t>(ring) >= k.ring_names.size()) return "none";
  return name_terms(k.ring_names)[static_cast<std::size_t>(ring)];
}

std::string peg_term(const CompiledKnowledge& k, int peg) {
  if (peg < 0 || static_cast<std::size_t>(peg) >= k.peg_names.size()) return "none";
  return name_terms(k.peg_names)[static_cast<std::size_t>(peg)];
}

/// Text for a one-line comment: line breaks as spaces.
std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

/// A comment block: every line of `text` prefixed with "%   ".
std::string comment_lines(const std::string& text) {
  std::string out, line;
  std::istringstream in(text);
  while (std::getline(in, line)) {
    while (!line.empty() && (line.front() == ' ' || line.front() == '\t')) line.erase(line.begin());
    if (!line.empty()) out += "%   " + one_line(line) + "\n";
  }
  return out;
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') out += "\\n";
    else out += static_cast<unsigned char>(c) < 0x20 ? ' ' : c;  // other control characters as spaces
  }
  return out + "\"";
}

std::string base_name(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// The engine's choice, the same for every task: see RuleEngine::evaluate().
constexpr const char* kChoice = R"(% --- The engine's choice among the action rules that fired (RuleEngine::evaluate) -----------
% The highest priority wins. Several winners with different decisions (action or ring) are a
% conflict: the current action and target are kept. Among equal winners the rule first in the
% table is the deciding one. No action rule fired: the current action and target are kept.
candidate(S, I) :- fired(S, I), chooses(I, _, _).
outranked(S, I) :- candidate(S, I), candidate(S, J), priority(I, P), priority(J, Q), Q > P.
top(S, I) :- candidate(S, I), not outranked(S, I).
conflict(S) :- top(S, I), top(S, J), chooses(I, A, R), chooses(J, B, Q), (A, R) != (B, Q).
later_top(S, J) :- top(S, I), top(S, J), I < J.
decided(S, I) :- top(S, I), not later_top(S, I), not conflict(S).
has_decision(S) :- decided(S, _).

status(S, ok) :- has_decision(S).
status(S, conflict) :- conflict(S).
status(S, kept) :- situation(S), not has_decision(S), not conflict(S).

% The action and its ring: the deciding rule's ring, or the current target when it names none.
chosen(S, A, R) :- decided(S, I), chooses(I, A, R), R != keep.
chosen(S, A, R) :- decided(S, I), chooses(I, A, keep), target(S, R).
chosen(S, A, R) :- situation(S), not has_decision(S), current(S, A), target(S, R).

peg_of(S, P) :- chosen(S, _, R), ring_peg(R, P).
peg_of(S, none) :- chosen(S, _, none).
gripper(S, open) :- chosen(S, A, _), opens_gripper(A).
gripper(S, closed) :- chosen(S, A, _), not opens_gripper(A).
rule_of(S, I) :- decided(S, I).
rule_of(S, none) :- situation(S), not has_decision(S).

% The decision of each situation: status, action, ring, peg, gripper, deciding rule.
decision(S, St, A, R, P, G, I) :- status(S, St), chosen(S, A, R), peg_of(S, P), gripper(S, G), rule_of(S, I).

#show decision/7.
#show fired/2.
)";

}  // namespace

std::string asp_action_term(const CompiledKnowledge& k, core::ActionId a) { return identifier(action_name(k, a)); }

std::string asp_fact_term(const CompiledKnowledge& k, int fact) {
  if (fact < 0 || fact >= k.table.fact_count) return "f(" + std::to_string(fact) + ")";
  return fact_terms(k)[static_cast<std::size_t>(fact)];
}

std::string asp_program(const CompiledKnowledge& k, const std::string& source) {
  const core::RuleTable& t = k.table;
  const std::vector<std::string> terms = fact_terms(k);
  const std::string file = one_line(base_name(source));
  std::ostringstream o;
  o << "% The compiled task rules of " << file << " as an Answer Set Program (clingo 5, Debian gringo).\n"
    << "% Written by: surgauto rules --ontology " << file << " --export-asp OUT.lp\n"
    << "% " << t.rule_count << " ground rules over " << t.fact_count - core::kFirstDerivedFact << " derived and "
    << core::kFirstDerivedFact << " observed fact slots, " << t.ring_count << " rings.\n"
    << "%\n"
    << "% Input, per situation S (surgauto rules ... --situations S.json --export-asp-facts F.lp):\n"
    << "%   situation(S).  holds(S, Fact) for each observed fact that holds.\n"
    << "%   current(S, Action).  target(S, Ring) (none: no target ring).\n"
    << "% Output: decision(S, Status, Action, Ring, Peg, Gripper, Rule), fired(S, Rule).\n"
    << "%   Status ok (a rule decided), kept (no action rule fired) or conflict (equal top priorities\n"
    << "%   with different decisions); Rule is the deciding rule's number below, or none.\n"
    << "% The rules are in the engine's evaluation order (every rule deriving a fact before every rule\n"
    << "% testing it), a stratification: one answer set, the engine's result.\n"
    << "% Run: clingo -V0 OUT.lp F.lp\n\n";

  o << "% --- The task's data -----------------------------------------------------------------------\n";
  for (int r = 0; r < t.ring_count; ++r) {
    o << "ring(" << ring_term(k, r) << "). ring_peg(" << ring_term(k, r) << ", "
      << peg_term(k, t.ring_peg[static_cast<std::size_t>(r)]) << ").";
    if (static_cast<std::size_t>(r) < k.ring_colours.size() && !k.ring_colours[static_cast<std::size_t>(r)].empty())
      o << "  % colour " << one_line(k.ring_colours[static_cast<std::size_t>(r)]);
    o << "\n";
  }
  for (int a = 0; a < t.action_count; ++a) {
    const auto action = static_cast<core::ActionId>(a);
    const core::ActionSpec& spec = t.actions[static_cast<std::size_t>(a)];
    o << "action(" << asp_action_term(k, action) << ").";
    if (spec.opens_gripper) o << " opens_gripper(" << asp_action_term(k, action) << ").";
    const std::string& ind = static_cast<std::size_t>(a) < k.action_individuals.size() ? k.action_individuals[static_cast<std::size_t>(a)] : "";
    o << "  % individual " << one_line(ind) << ", motion " << core::motion_name(spec.motion) << "\n";
  }

  o << "\n% The input predicates, declared so that the program alone (no situation) grounds without a message.\n"
    << "#defined situation/1. #defined situation_name/2. #defined holds/2. #defined current/2. #defined target/2.\n";
  o << "\n% --- The ground rules, in the engine's order ----------------------------------------------\n";
  for (int i = 0; i < t.rule_count; ++i) {
    const core::CompiledRule& r = t.rules[static_cast<std::size_t>(i)];
    const std::string name = static_cast<std::size_t>(i) < k.rule_names.size() ? k.rule_names[static_cast<std::size_t>(i)] : "rule";
    o << "\n% Rule " << i << ": " << one_line(name);
    if (static_cast<std::size_t>(i) < k.rule_lines.size() && k.rule_lines[static_cast<std::size_t>(i)] > 0)
      o << " (SWRL rule at " << file << " line " << k.rule_lines[static_cast<std::size_t>(i)] << ")";
    o << "\n";
    if (static_cast<std::size_t>(i) < k.rule_comments.size()) o << comment_lines(k.rule_comments[static_cast<std::size_t>(i)]);
    o << "rule_name(" << i << ", " << quoted(name) << ").\n";
    o << "fired(S, " << i << ") :- situation(S)";
    for (int f = 0; f < t.fact_count; ++f)
      if (r.require.test(f)) o << ", holds(S, " << terms[static_cast<std::size_t>(f)] << ")";
    for (int f = 0; f < t.fact_count; ++f)
      if (r.forbid.test(f)) o << ", not holds(S, " << terms[static_cast<std::size_t>(f)] << ")";
    o << ".\n";
    for (int f = 0; f < t.fact_count; ++f)
      if (r.derive.test(f)) o << "holds(S, " << terms[static_cast<std::size_t>(f)] << ") :- fired(S, " << i << ").\n";
    if (r.action >= 0)
      o << "chooses(" << i << ", " << asp_action_term(k, r.action) << ", "
        << (r.target_ring >= 0 ? ring_term(k, r.target_ring) : std::string("keep")) << "). priority(" << i << ", " << r.priority
        << ").\n";
  }
  o << "\n" << kChoice;
  return o.str();
}

std::string asp_situation_facts(const CompiledKnowledge& k, int index, const std::string& name, const core::TaskFacts& f) {
  const std::vector<std::string> terms = fact_terms(k);
  const std::string s = std::to_string(index);
  std::string o = "situation(" + s + "). situation_name(" + s + ", " + quoted(name) + ").\n";
  for (int i = 0; i < k.table.fact_count; ++i)  // observed facts (and any derived one given, as the engine takes it)
    if (f.bits.test(i)) o += "holds(" + s + ", " + terms[static_cast<std::size_t>(i)] + "). ";
  o += "current(" + s + ", " + asp_action_term(k, f.current_action) + "). target(" + s + ", " + ring_term(k, f.target_ring) + ").\n";
  return o;
}

void write_asp_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out || !(out << text) || !(out.flush())) throw io::InputError(path, 0, 0, "cannot write file");
}

}  // namespace surgauto::knowledge
