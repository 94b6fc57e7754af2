// The closed loop: run, replay, montecarlo.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "report.hpp"
#include "scenario.hpp"
#include "surgauto/session/replay.hpp"
#include "surgauto/session/session.hpp"
#include "simulation.hpp"
#include "surgauto/core/random.hpp"
#include "surgauto/io/input_error.hpp"
#include "surgauto/robot/robot_model.hpp"

namespace fs = std::filesystem;

namespace surgauto::harness {
namespace {

using session::read_text;
using session::write_text;

std::string fixtures_dir(const std::string& given) { return given.empty() ? robot::default_fixtures_dir() : given; }

void make_dir(const std::string& d) {
  std::error_code ec;
  fs::create_directories(d, ec);
  if (ec) throw io::InputError(d, 0, 0, "cannot create directory: " + ec.message());
}

int cmd_run(const std::string& scenario_path, const std::string& out, const std::string& fixtures, bool quiet,
            bool compress, int rate) {
  Scenario sc = scenario_path.empty() ? paper_scenario() : load_scenario(scenario_path);
  if (rate != 0) {
    if (rate < 250 || rate > 4000) throw UsageError("--rate must be 250 .. 4000 Hz");
    sc.robot_hz = rate;
  }
  const LoopSetup setup = load_setup(fixtures_dir(fixtures));
  make_dir(out);
  RunOptions opt;
  opt.quiet = quiet;
  opt.pictures = true;
  opt.picture_dir = out;
  session::Session session;
  std::vector<std::string> outputs;
  if (!quiet) std::fprintf(stderr, "surgauto run: scenario %s\n", sc.name.c_str());
  const RunResult r = run_scenario(setup, sc, opt, &session, &outputs);
  write_text(out + "/report.json", format_report(sc, setup, r, true));
  const std::string ext = compress ? ".zst" : "";
  write_text(out + "/session.txt" + ext, session::format_session(session));
  std::string golden;
  for (const auto& l : outputs) golden += l + "\n";
  write_text(out + "/outputs.txt" + ext, golden);
  write_pictures(out, sc, setup, r);
  const double rtf = r.timing.total > 0 ? r.simulated_s / r.timing.total : 0;
  std::printf("%s: %s (%d/%d rings in %.1f s simulated, %.1f s wall, %.1fx real time, %d drop(s), %d regrasp(s), "
              "min clearance %.3f m, %d collision(s)) -> %s\n",
              sc.name.c_str(), r.success ? "success" : "FAILED", r.rings_placed, r.rings, r.simulated_s, r.timing.total, rtf,
              r.drops, r.regrasps, r.min_clearance, r.collisions, out.c_str());
  if (!r.success) {
    std::fprintf(stderr, "surgauto run: %s\n", r.reason.c_str());
    return kExitTaskFailed;
  }
  return kExitOk;
}

int cmd_replay(const std::string& session_path, const std::string& check, const std::string& out) {
  const session::Session s = session::parse_session(read_text(session_path), session_path);
  const auto lines = session::replay_session(s);
  std::string text;
  for (const auto& l : lines) text += l + "\n";
  if (!out.empty()) write_text(out, text);
  if (check.empty()) {
    if (out.empty()) std::fputs(text.c_str(), stdout);
    std::fprintf(stderr, "replayed %zu ticks\n", lines.size());
    return kExitOk;
  }
  const session::OutputDiff d = session::compare_outputs(lines, read_text(check));
  if (d.line != 0) {
    std::fprintf(stderr, "surgauto replay: %s %s\n", check.c_str(), d.message.c_str());
    return kExitTaskFailed;
  }
  std::printf("replay of %s matches %s bit for bit (%zu ticks)\n", session_path.c_str(), check.c_str(), lines.size());
  return kExitOk;
}

}  // namespace

Scenario random_scenario(uint64_t seed, int index, double p_drop, double p_move) {
  core::SplitMix64 g(seed * 0x2545F4914F6CDD1Dull + static_cast<uint64_t>(index) * 7919 + 3);
  Scenario s = paper_scenario();
  s.name = "episode-" + std::to_string(index);
  s.camera_seed = g.next() >> 20;
  s.ik_seed = g.next() >> 20;
  // Pegs along the far side, rings in the near half: every ring at least 10 cm from every peg and
  // 9 cm from every other ring.
  for (int attempt = 0; attempt < 1000; ++attempt) {
    bool ok = true;
    for (auto& p : s.board.pegs) p.base = {g.uniform(0.52, 0.66), g.uniform(-0.24, 0.24), 0.0};
    for (auto& r : s.board.rings) r.centre = {g.uniform(0.34, 0.48), g.uniform(-0.22, 0.22), r.minor_radius};
    for (std::size_t i = 0; i < s.board.pegs.size() && ok; ++i)
      for (std::size_t j = i + 1; j < s.board.pegs.size(); ++j)
        ok = ok && (s.board.pegs[i].base - s.board.pegs[j].base).head<2>().norm() > 0.10;
    for (const auto& r : s.board.rings)
      for (const auto& p : s.board.pegs) ok = ok && (r.centre - p.base).head<2>().norm() > 0.12;
    for (std::size_t i = 0; i < s.board.rings.size() && ok; ++i)
      for (std::size_t j = i + 1; j < s.board.rings.size(); ++j)
        ok = ok && (s.board.rings[i].centre - s.board.rings[j].centre).head<2>().norm() > 0.09;
    if (ok) break;
  }
  // A random order.
  for (std::size_t i = s.sequence.size(); i > 1; --i) std::swap(s.sequence[i - 1], s.sequence[g.next() % i]);
  if (g.uniform() < p_drop) {
    Fault f;
    f.kind = FaultKind::kDropRing;
    f.carry_fraction = g.uniform(0.25, 0.6);
    f.ring = s.sequence[g.next() % s.sequence.size()];
    s.faults.push_back(f);
  }
  if (g.uniform() < p_move) {
    Fault f;
    f.kind = FaultKind::kMoveRing;
    f.approach_fraction = g.uniform(0.2, 0.5);
    f.ring = s.sequence[g.next() % s.sequence.size()];
    const double a = g.uniform(0, 6.283185307179586);
    f.by = Eigen::Vector2d(0.03 * std::cos(a), 0.03 * std::sin(a));
    s.faults.push_back(f);
  }
  return s;
}

namespace {

int cmd_montecarlo(int episodes, uint64_t seed, double p_drop, double p_move, const std::string& out,
                   const std::string& fixtures, bool quiet) {
  if (episodes < 1 || episodes > 100000) throw UsageError("--episodes must be in 1..100000");
  if (!(p_drop >= 0 && p_drop <= 1) || !(p_move >= 0 && p_move <= 1)) throw UsageError("fault probabilities must be in [0, 1]");
  const LoopSetup setup = load_setup(fixtures_dir(fixtures));
  int ok = 0, drops = 0, regrasps = 0, collisions = 0;
  double min_clear = INFINITY, transfer_sum = 0, sim_time = 0, wall = 0;
  int transfers = 0;
  nlohmann::json eps = nlohmann::json::array();
  for (int i = 0; i < episodes; ++i) {
    const Scenario sc = random_scenario(seed, i, p_drop, p_move);
    RunOptions opt;
    RunResult r;
    try {
      r = run_scenario(setup, sc, opt);
    } catch (const std::exception& e) {
      r.reason = std::string("error: ") + e.what();
    }
    ok += r.success ? 1 : 0;
    drops += r.drops;
    regrasps += r.regrasps;
    collisions += r.collisions;
    min_clear = std::min(min_clear, r.min_clearance);
    for (double t : r.transfer_times)
      if (std::isfinite(t)) { transfer_sum += t; ++transfers; }
    sim_time += r.simulated_s;
    wall += r.timing.total;
    eps.push_back({{"episode", i}, {"success", r.success}, {"reason", r.reason}, {"drops", r.drops},
                   {"faults", r.faults_applied}, {"simulated_s", r.simulated_s}});
    if (!quiet) {
      const int width = 40, filled = (i + 1) * width / episodes;
      std::fprintf(stderr, "\r[%s%s] %d/%d  success %d", std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(),
                   i + 1, episodes, ok);
      std::fflush(stderr);
    }
  }
  if (!quiet) std::fprintf(stderr, "\n");
  nlohmann::json j = {{"episodes", episodes}, {"seed", seed}, {"p_drop", p_drop}, {"p_move", p_move},
                      {"successes", ok}, {"success_rate", static_cast<double>(ok) / episodes},
                      {"drops", drops}, {"regrasps", regrasps}, {"collisions", collisions},
                      {"mean_transfer_s", transfers ? transfer_sum / transfers : 0.0},
                      {"min_clearance_m", std::isfinite(min_clear) ? nlohmann::json(min_clear) : nlohmann::json(nullptr)},
                      {"simulated_s", sim_time}, {"wall_s", wall}, {"episodes_detail", eps}};
  if (!out.empty()) write_text(out, j.dump(2) + "\n");
  std::printf("montecarlo: %d/%d episodes succeeded (%.1f %%), %d drops and %d regrasps, mean transfer %.2f s, min clearance "
              "%.3f m, %d collisions\n",
              ok, episodes, 100.0 * ok / episodes, drops, regrasps, transfers ? transfer_sum / transfers : 0.0, min_clear, collisions);
  return ok == episodes ? kExitOk : kExitTaskFailed;
}

}  // namespace

void register_loop_commands(CLI::App& app) {
  {
    auto* c = app.add_subcommand("run", "Run a scenario closed-loop in simulation; write report, session and pictures");
    static std::string scenario, out = "out/run", fixtures;
    static bool quiet = false, compress = false;
    static int rate = 0;
    c->add_option("scenario", scenario, "scenario YAML (default: the paper's layout)");
    c->add_option("--rate", rate, "control rate in Hz, 250 .. 4000 (default: the scenario's rates.robot_hz, 1000)");
    c->add_option("--out", out, "output directory (default out/run)");
    c->add_option("--fixtures", fixtures, "fixtures directory (default: the source tree's)");
    c->add_flag("--quiet", quiet, "no progress line");
    c->add_flag("--compress", compress, "write session and outputs zstd-compressed (.zst)");
    c->callback([] { command_exit_code() = run_guarded("run", [] { return cmd_run(scenario, out, fixtures, quiet, compress, rate); }); });
  }
  {
    auto* c = app.add_subcommand("replay", "Feed a recorded session through a fresh core; --check compares with golden outputs");
    static std::string session, check, out;
    c->add_option("session", session, "session file (session.txt or .zst)")->required();
    c->add_option("--check", check, "golden outputs to compare byte for byte");
    c->add_option("--out", out, "write the replay's outputs here");
    c->callback([] { command_exit_code() = run_guarded("replay", [] { return cmd_replay(session, check, out); }); });
  }
  {
    auto* c = app.add_subcommand("montecarlo", "Randomised layouts, orders and faults; success summary as JSON");
    static int episodes = 100;
    static uint64_t seed = 1;
    static double p_drop = 0.3, p_move = 0.3;
    static std::string out, fixtures;
    static bool quiet = false;
    c->add_option("--episodes", episodes, "episodes (default 100)");
    c->add_option("--seed", seed, "seed (default 1)");
    c->add_option("--p-drop", p_drop, "probability of a ring dropped while carried (default 0.3)");
    c->add_option("--p-move", p_move, "probability of a ring moved during the approach (default 0.3)");
    c->add_option("--out", out, "summary JSON file");
    c->add_option("--fixtures", fixtures, "fixtures directory");
    c->add_flag("--quiet", quiet, "no progress bar");
    c->callback([] {
      command_exit_code() = run_guarded("montecarlo", [] { return cmd_montecarlo(episodes, seed, p_drop, p_move, out, fixtures, quiet); });
    });
  }
}

}  // namespace surgauto::harness
