// The `rules` subcommand: evaluate the compiled ontology on hand-written situations, or check an
// ontology and print its size.
//   surgauto rules --ontology F.owx --situations S.json [--explain]
//   surgauto rules --check F.owx
//   surgauto rules --ontology F.owx --export-asp OUT.lp [--situations S.json --export-asp-facts FACTS.lp]
//     (the compiled rules as an ASP program for clingo, and the situations as its input facts;
//     clingo -V0 OUT.lp FACTS.lp prints each situation's decision: docs/knowledge.md)
#include <cstdio>
#include <string>

#include "cli_common.hpp"
#include "surgauto/core/rule_engine.hpp"
#include "surgauto/knowledge/asp_export.hpp"
#include "surgauto/knowledge/explain.hpp"
#include "surgauto/knowledge/ontology_reader.hpp"
#include "surgauto/knowledge/rule_compiler.hpp"
#include "surgauto/knowledge/situations.hpp"

namespace surgauto::harness {

namespace {

int cmd_rules_check(const std::string& path) {
  const knowledge::CompiledKnowledge k = knowledge::load_knowledge(path);
  const knowledge::OntologyMetrics& m = k.metrics;
  int facts = 0;
  for (const std::string& f : k.fact_names) facts += f.empty() ? 0 : 1;
  std::printf("%s: ok\n", path.c_str());
  std::printf("classes %d, object properties %d, data properties %d, annotation properties %d, individuals %d\n",
              m.classes, m.object_properties, m.data_properties, m.annotation_properties, m.individuals);
  std::printf("logical axioms %d, rules %d (ground rules %d, facts %d), rings %zu, pegs %zu, stages %d\n", m.logical_axioms,
              m.rules, k.ground_rules, facts, k.ring_names.size(), k.peg_names.size(), k.table.stage_count);
  return kExitOk;
}

int cmd_rules_evaluate(const std::string& ontology, const std::string& situations, bool explain) {
  const knowledge::CompiledKnowledge k = knowledge::load_knowledge(ontology);
  const std::vector<knowledge::Situation> list = knowledge::read_situations(situations, k);
  core::RuleEngine engine;
  const core::Status s = engine.configure(k.table);
  if (!core::is_ok(s)) throw std::runtime_error(std::string("the compiled table does not validate: ") + core::status_name(s));
  bool failed = false;
  if (!explain) std::printf("[\n");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const core::Decision d = engine.evaluate(list[i].facts);
    failed = failed || !core::is_ok(d.status);
    if (explain) std::printf("%s", knowledge::decision_words(list[i].name, d, k).c_str());
    else std::printf("  %s%s\n", knowledge::decision_json(list[i].name, d, k).c_str(), i + 1 < list.size() ? "," : "");
  }
  if (!explain) std::printf("]\n");
  return failed ? kExitTaskFailed : kExitOk;
}

int cmd_rules_export_asp(const std::string& ontology, const std::string& program, const std::string& situations,
                         const std::string& facts) {
  const knowledge::CompiledKnowledge k = knowledge::load_knowledge(ontology);
  std::vector<knowledge::Situation> list;
  if (!facts.empty()) list = knowledge::read_situations(situations, k);
  if (!program.empty()) {
    knowledge::write_asp_file(program, knowledge::asp_program(k, ontology));
    std::printf("wrote %s: %d ground rules\n", program.c_str(), k.table.rule_count);
  }
  if (!facts.empty()) {
    std::string text = "% Situations of " + situations + " as facts for the program of surgauto rules --export-asp.\n";
    for (std::size_t i = 0; i < list.size(); ++i)
      text += knowledge::asp_situation_facts(k, static_cast<int>(i), list[i].name, list[i].facts);
    knowledge::write_asp_file(facts, text);
    std::printf("wrote %s: %zu situations\n", facts.c_str(), list.size());
  }
  return kExitOk;
}

}  // namespace

void register_rules_commands(CLI::App& app) {
  auto* c = app.add_subcommand("rules", "Evaluate the task rules of an ontology on situations, or check an ontology");
  static std::string ontology, task, situations, check, export_asp, export_asp_facts;
  static bool explain = false;
  c->add_option("--ontology", ontology, "the ontology (OWL/XML .owx with SWRL rules)");
  c->add_option("--task", task, "a task folder: its ontology.owx stands for --ontology");
  c->add_option("--situations", situations, "situations to evaluate (JSON, see docs/knowledge.md)");
  c->add_flag("--explain", explain, "print each decision and the rules that fired in words instead of JSON");
  c->add_option("--check", check, "validate this ontology and print its size");
  c->add_option("--export-asp", export_asp, "write the compiled rules as an ASP program for clingo to this file");
  c->add_option("--export-asp-facts", export_asp_facts, "write the --situations as ASP facts for that program to this file");
  c->callback([] {
    command_exit_code() = run_guarded("rules", [] {
      if (!task.empty()) {
        if (!ontology.empty()) throw UsageError("give --task DIR or --ontology F.owx, not both");
        ontology = task + "/ontology.owx";
      }
      if (!check.empty()) {
        if (!ontology.empty() || !situations.empty() || explain || !export_asp.empty() || !export_asp_facts.empty())
          throw UsageError("--check takes only the ontology file");
        return cmd_rules_check(check);
      }
      if (!export_asp.empty() || !export_asp_facts.empty()) {
        if (ontology.empty()) throw UsageError("--export-asp and --export-asp-facts need --ontology F.owx");
        if (!export_asp_facts.empty() && situations.empty()) throw UsageError("--export-asp-facts needs --situations S.json");
        if (export_asp_facts.empty() && !situations.empty())
          throw UsageError("--situations with --export-asp: give --export-asp-facts FACTS.lp too");
        if (explain) throw UsageError("--explain does not go with --export-asp or --export-asp-facts");
        return cmd_rules_export_asp(ontology, export_asp, situations, export_asp_facts);
      }
      if (ontology.empty() || situations.empty())
        throw UsageError("give --ontology F.owx --situations S.json, --ontology F.owx --export-asp OUT.lp, or --check F.owx");
      return cmd_rules_evaluate(ontology, situations, explain);
    });
  });
}

}  // namespace surgauto::harness
