#pragma once
// The compiled rules as an Answer Set Program for clingo (Debian package gringo), a second
// independent oracle beside Konclude (docs/knowledge.md, "ASP beside OWL").
//
// asp_program() writes what core's RuleEngine evaluates, rule for rule: the ground rules in the
// table's order with their pre-conditions and effects, each rule's action, ring and priority as
// facts, then the engine's choice written as ASP (highest priority wins; equal top priorities with
// different decisions are a conflict and keep the current action; the lowest table index among
// the winners is the deciding rule; no action rule keeps the current action and target).
// asp_situation_facts() writes one situation's observed facts under an index, so one clingo call
// decides many situations:
//   clingo -V0 program.lp facts.lp   ->  one answer set with, per situation S,
//   decision(S, Status, Action, Ring, Peg, OpenGripper, Rule)  and  fired(S, Rule)
// Status is ok, kept or conflict; Ring and Peg are ring and peg names or none; OpenGripper is
// open or closed; Rule is the table index of the deciding rule or none (as core's decided_by).
// Terms: fact names of the table as ASP terms (asp_fact_term), actions by core's action names
// with a lower-case first letter (moveToStart, moveAndGrasp, ...).
#include <string>

#include "surgauto/core/action_spec.hpp"
#include "surgauto/core/task_facts.hpp"
#include "surgauto/knowledge/rule_compiler.hpp"

namespace surgauto::knowledge {

/// The program (text). `source` names the ontology in the comments (and its rules' lines).
std::string asp_program(const CompiledKnowledge& k, const std::string& source);

/// One situation as ASP facts under index `index` (>= 0): situation/1, situation_name/2,
/// holds/2 for every fact of `f.bits` that holds (the observed ones), current/2 and target/2.
std::string asp_situation_facts(const CompiledKnowledge& k, int index, const std::string& name, const core::TaskFacts& f);

/// The ASP term of fact index `fact`, e.g. ring_on_peg(ring_red) or readyForNextRing(task);
/// f(<index>) for an index the table gives no name. Distinct facts get distinct terms.
std::string asp_fact_term(const CompiledKnowledge& k, int fact);

/// The ASP term of an action: its name (the ontology class, action_name) with a lower-case first letter.
std::string asp_action_term(const CompiledKnowledge& k, core::ActionId a);

/// Writes `text` to `path`; throws io::InputError(path, 0, 0, ...) when it cannot.
void write_asp_file(const std::string& path, const std::string& text);

}  // namespace surgauto::knowledge
