#pragma once
// Shared by every subcommand: documented exit codes and the guard that turns any failure into
// one clear line on stderr.
#include <functional>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

namespace surgauto::harness {

/// Exit codes of the surgauto program (README.md, "Exit codes").
enum ExitCode : int {
  kExitOk = 0,          ///< success
  kExitTaskFailed = 1,  ///< the command ran but its result is a failure (task not done, check differs)
  kExitUsage = 2,       ///< bad command line
  kExitBadInput = 3,    ///< an input file or value is malformed or non-physical
  kExitInternal = 4,    ///< an unexpected internal error
};

/// A usage error found after parsing (e.g. conflicting options).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Runs body; exceptions become "surgauto <command>: error: <message>" and an exit code.
int run_guarded(const std::string& command, const std::function<int()>& body);

/// The exit code the chosen subcommand's callback stored (set by run_guarded callers).
int& command_exit_code();

/// Registers the motion-layer subcommands: demos, learn, rollout, plot.
void register_motion_commands(CLI::App& app);
#ifdef SURGAUTO_HAVE_KNOWLEDGE
void register_rules_commands(CLI::App& app);
#endif
#ifdef SURGAUTO_HAVE_ROBOT
void register_robot_commands(CLI::App& app);
#endif
#ifdef SURGAUTO_HAVE_CAMERA
void register_camera_commands(CLI::App& app);
#endif
#ifdef SURGAUTO_HAVE_LOOP
/// run, replay, montecarlo (the closed loop: needs the knowledge, robot and camera adapters).
void register_loop_commands(CLI::App& app);
#endif
#ifdef SURGAUTO_HAVE_EXPORT
/// export (a recorded session as an MCAP file for Foxglove).
void register_export_commands(CLI::App& app);
#endif

/// Parses "a,b,c,..." into exactly n doubles (all finite); throws UsageError naming the option.
std::vector<double> parse_list(const std::string& option, const std::string& text, std::size_t n);

}  // namespace surgauto::harness
