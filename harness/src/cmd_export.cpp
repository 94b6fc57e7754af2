// The `export` subcommand: a recorded session as an MCAP file for Foxglove (docs/viewing.md).
//   surgauto export SESSION --mcap OUT.mcap [--outputs OUTPUTS]
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>

#include "cli_common.hpp"
#include "session_mcap.hpp"
#include "surgauto/io/input_error.hpp"
#include "surgauto/session/session.hpp"

namespace surgauto::harness {
namespace {

int cmd_export(const std::string& session_path, const std::string& mcap_path, const std::string& outputs_path) {
  const auto start = std::chrono::steady_clock::now();
  const session::Session s = session::parse_session(session::read_text(session_path), session_path);
  std::vector<OutputRecord> outputs;
  if (!outputs_path.empty()) outputs = parse_outputs(session::read_text(outputs_path), outputs_path);
  std::ofstream out(mcap_path, std::ios::binary | std::ios::trunc);
  if (!out) throw io::InputError(mcap_path, 0, 0, "cannot write file");
  std::map<std::string, uint64_t> counts;
  try {
    counts = export_session_mcap(s, outputs, outputs_path, out);
    out.close();
    if (!out) throw io::InputError(mcap_path, 0, 0, "cannot write file");
  } catch (...) {
    out.close();
    std::remove(mcap_path.c_str());  // no half-written file
    throw;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::string list;
  for (const auto& [topic, n] : counts) list += (list.empty() ? "" : ", ") + topic + " " + std::to_string(n);
  std::fprintf(stderr, "wrote %s (%s) in %.2f s\n", mcap_path.c_str(), list.c_str(), seconds);
  return kExitOk;
}

}  // namespace

void register_export_commands(CLI::App& app) {
  auto* c = app.add_subcommand("export", "Write a recorded session as an MCAP file for Foxglove (docs/viewing.md)");
  static std::string session, mcap, outputs;
  c->add_option("session", session, "session file (session.txt or .zst)")->required();
  c->add_option("--mcap", mcap, "the MCAP file to write")->required();
  c->add_option("--outputs", outputs, "the session's outputs (outputs.txt or .zst): adds /controller, /decisions and the set-point");
  c->callback([] { command_exit_code() = run_guarded("export", [] { return cmd_export(session, mcap, outputs); }); });
}

}  // namespace surgauto::harness
