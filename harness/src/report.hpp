#pragma once
// report.json and the pictures of a run (README.md, "Outputs of surgauto run").
#include <string>

#include "scenario.hpp"
#include "simulation.hpp"

namespace surgauto::harness {

/// The report as JSON text (no wall-clock figures unless with_timing).
std::string format_report(const Scenario& sc, const LoopSetup& setup, const RunResult& r, bool with_timing);

/// trajectories.png (top and side views of every MoveAndGrasp / CarryAndLeave, pegs with their
/// potential radii), timeline.png (actions and faults over time), dmp_fig6.png (the CarryAndLeave
/// DMP against its demonstrations).
void write_pictures(const std::string& dir, const Scenario& sc, const LoopSetup& setup, const RunResult& r);

}  // namespace surgauto::harness
