// The closed loop: run, replay, montecarlo.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "distribution.hpp"
#include "report.hpp"
#include "scenario.hpp"
#if SURGAUTO_HAVE_EXPORT
#include "session_mcap.hpp"
#endif
#include "surgauto/session/replay.hpp"
#include "surgauto/session/session.hpp"
#include "montecarlo.hpp"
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
// The task folder: --task, else fixtures/tasks/peg_and_ring (the shipped task).
std::string task_dir(const std::string& given, const std::string& fixtures) {
  if (!given.empty()) return given;
  const std::string dir = default_task_dir(fixtures_dir(fixtures));
  // A fixtures folder of the layout before task folders (dmps/ and ontology/ at its top): say how
  // to move it, rather than only that a file is missing.
  std::error_code ec;
  if (!fs::exists(dir, ec) && fs::exists(fixtures_dir(fixtures) + "/dmps", ec))
    throw UsageError(fixtures_dir(fixtures) + " has the layout before task folders (dmps/ at its top): copy fixtures/tasks/peg_and_ring, "
                     "put your DMPs in its dmps/ and give --task DIR (docs/tasks.md)");
  return dir;
}

void make_dir(const std::string& d) {
  std::error_code ec;
  fs::create_directories(d, ec);
  if (ec) throw io::InputError(d, 0, 0, "cannot create directory: " + ec.message());
}

int cmd_run(const std::string& scenario_path, const std::string& out, const std::string& fixtures, const std::string& task, bool quiet,
            bool compress, int rate, double physics_step, const RobotFlags& robot_flags, const std::vector<std::string>& sets, bool trace,
            bool mcap) {
  Scenario sc = scenario_path.empty() ? paper_scenario() : load_scenario(scenario_path);
  for (const std::string& t : sets) sc.settings.push_back(parse_setting_override(t));  // over the scenario's settings:
  if (!sets.empty()) {
    core::ControllerSettings check{};
    apply_settings(sc.settings, check, "--set");
  }
  apply_robot_flags(robot_flags, sc.robot);  // flags over the scenario's robot: keys
  if (!sc.robot.is_default()) print_robot_notes("run", sc.robot, fixtures_dir(fixtures));
  if (rate != 0) {
    if (rate < 250 || rate > 4000) throw UsageError("--rate must be 250 .. 4000 Hz");
    sc.robot_hz = rate;
  }
  if (physics_step != 0) {
    if (!valid_physics_step(physics_step)) throw UsageError("--physics-step must be in [1e-5, 0.01] s");
    sc.physics_step_s = physics_step;
  }
  const LoopSetup setup = load_setup(task_dir(task, fixtures), fixtures_dir(fixtures));
  make_dir(out);
  RunOptions opt;
  opt.quiet = quiet;
  opt.pictures = true;
  opt.picture_dir = out;
  session::Session session;
  std::vector<std::string> outputs;
  std::vector<std::string> rings;
  if (trace) opt.ring_trace = &rings;
  WorldTrace world;  // what run.mcap shows beyond the session
  if (mcap) {
#if !SURGAUTO_HAVE_EXPORT
    throw UsageError("--mcap: this surgauto was built without the MCAP export (surgauto::mcap)");
#endif
    opt.world_trace = &world;
  }
  if (!quiet) std::fprintf(stderr, "surgauto run: scenario %s\n", sc.name.c_str());
  // A layout the camera does not wholly see runs all the same (it is the user's set-up), but it is
  // said first: a ring or peg out of view ends in a ring_not_found or peg_not_found stop.
  if (const std::string hidden = out_of_view(sc.board); !hidden.empty())
    std::fprintf(stderr, "surgauto run: warning: %s: not wholly in the camera image: %s\n", scenario_path.empty() ? "the paper scenario" : scenario_path.c_str(), hidden.c_str());
  const RunResult r = run_scenario(setup, sc, opt, &session, &outputs);
  write_text(out + "/report.json", format_report(sc, setup, r, true));
  const std::string ext = compress ? ".zst" : "";
  write_text(out + "/session.txt" + ext, session::format_session(session));
  std::string golden;
  for (const auto& l : outputs) golden += l + "\n";
  write_text(out + "/outputs.txt" + ext, golden);
  if (trace) {
    std::string text = "# t_s tcp_x tcp_y tcp_z gripper_width held_ring, then per ring: colour x y z axis_x axis_y axis_z (m, the world's true state)\n";
    for (const auto& l : rings) text += l + "\n";
    write_text(out + "/rings.txt" + ext, text);
  }
  write_pictures(out, sc, setup, r);
#if SURGAUTO_HAVE_EXPORT
  if (mcap) {  // the run for Foxglove (docs/viewing.md): the session, its outputs and the world the run recorded
    const std::string path = out + "/run.mcap";
    std::ofstream file(path, std::ios::binary | std::ios::trunc);
    if (!file) throw io::InputError(path, 0, 0, "cannot write file");
    export_session_mcap(session, parse_outputs(golden, out + "/outputs.txt" + ext), out + "/outputs.txt" + ext, file, &world);
    file.close();
    if (!file) throw io::InputError(path, 0, 0, "cannot write file");
  }
#endif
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

namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void on_interrupt(int) { g_interrupted.store(true); }

void parse_shard(const std::string& text, int& shard, int& shards) {
  const auto slash = text.find('/');
  char* end = nullptr;
  if (slash == std::string::npos) throw UsageError("--shard expects i/n, e.g. 0/4");
  const long i = std::strtol(text.substr(0, slash).c_str(), &end, 10);
  if (*end != '\0') throw UsageError("--shard expects i/n, e.g. 0/4");
  const long n = std::strtol(text.substr(slash + 1).c_str(), &end, 10);
  if (*end != '\0' || n < 1 || n > 100000 || i < 0 || i >= n) throw UsageError("--shard i/n needs 0 <= i < n");
  shard = static_cast<int>(i);
  shards = static_cast<int>(n);
}

int cmd_montecarlo(MonteCarloOptions o, const std::string& distribution, const std::string& shard, const std::string& fixtures,
                   const std::string& task, const RobotFlags& robot_flags) {
  apply_robot_flags(robot_flags, o.robot);
  if (!o.robot.is_default()) print_robot_notes("montecarlo", o.robot, fixtures_dir(fixtures));
  if (o.episodes < 1 || o.episodes > 1000000) throw UsageError("--episodes must be in 1..1000000");
  for (double p : {o.faults.drop, o.faults.move, o.faults.miss, o.faults.frames})
    if (!(p >= 0 && p <= 1)) throw UsageError("fault probabilities must be in [0, 1]");
  if (o.jobs < 0 || o.jobs > 1024) throw UsageError("--jobs must be in 0..1024 (0: one per hardware thread)");
  if (o.physics_step_s != 0 && !valid_physics_step(o.physics_step_s)) throw UsageError("--physics-step must be in [1e-5, 0.01] s");
  if (!shard.empty()) parse_shard(shard, o.shard, o.shards);
  const std::string dir = task_dir(task, fixtures);
  const LoopSetup setup = load_setup(dir, fixtures_dir(fixtures));
  // The task's own board (scenes/board.yaml, else its first scene): what the board distribution
  // moves, and what says whether the wide one can draw the task at all (one peg per colour).
  std::string board_file;
  {
    std::vector<std::string> scenes;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(dir + "/scenes", ec))
      if (e.path().extension() == ".yaml") scenes.push_back(e.path().string());
    std::sort(scenes.begin(), scenes.end());
    for (const auto& f : scenes)
      if (std::filesystem::path(f).filename() == "board.yaml") board_file = f;
    if (board_file.empty() && !scenes.empty()) board_file = scenes.front();
  }
  if (!board_file.empty()) o.task_board = scene::load_board(board_file);
  o.task_stages = setup.knowledge.table.stage_count;
  bool named_pegs = false;
  for (const auto& p : o.task_board.pegs) named_pegs = named_pegs || !p.name.empty();
  std::string chosen = distribution;
  if (chosen.empty()) {
    chosen = named_pegs ? "board" : "wide";
    if (named_pegs)
      std::fprintf(stderr, "montecarlo: %s names its pegs (pegs of one colour), which the wide distribution cannot draw: "
                           "the task's own board, moved (--distribution board)\n", board_file.c_str());
  }
  const auto d = distribution_from_name(chosen);
  if (!d) throw UsageError("--distribution must be wide, paper or board");
  if (*d == Distribution::kBoard && board_file.empty())
    throw UsageError("--distribution board: the task folder " + dir + " has no board in scenes/");
  o.distribution = *d;
  g_interrupted.store(false);
  const auto previous = std::signal(SIGINT, on_interrupt);
  const MonteCarloReport r = run_montecarlo(setup, o, &g_interrupted);
  std::signal(SIGINT, previous);
  const std::string summary = o.out + "/summary.json";
  std::printf("montecarlo: %d/%d episodes succeeded (%.1f %%)%s -> %s\n", r.successes, r.total,
              r.total ? 100.0 * r.successes / r.total : 0.0,
              r.interrupted ? ", interrupted (run the same command with --resume to continue)" : r.complete ? "" : ", incomplete",
              summary.c_str());
  if (r.interrupted) return 130;
  return r.successes == r.total ? kExitOk : kExitTaskFailed;
}

int cmd_merge(const std::vector<std::string>& dirs, const std::string& out) {
  const MonteCarloReport r = merge_montecarlo(dirs, out);
  std::printf("montecarlo-merge: %d episodes from %zu directories, %d succeeded (%.1f %%)%s -> %s/summary.json\n", r.total, dirs.size(),
              r.successes, r.total ? 100.0 * r.successes / r.total : 0.0, r.complete ? "" : ", some episodes missing", out.c_str());
  return r.successes == r.total ? kExitOk : kExitTaskFailed;
}

}  // namespace

void register_loop_commands(CLI::App& app) {
  {
    auto* c = app.add_subcommand("run", "Run a scenario closed-loop in simulation; write report, session and pictures");
    static std::string scenario, out = "out/run", fixtures, task;
    static bool quiet = false, compress = false, trace = false, mcap = false;
    static int rate = 0;
    static double physics_step = 0;
    static RobotFlags robot_flags;
    static std::vector<std::string> sets;
    c->add_option("scenario", scenario, "scenario YAML (default: the paper's layout)");
    c->add_option("--set", sets, "NAME=VALUE: a controller setting over the scenario's (repeatable; names as in a session's settings, a vector as x,y,z)");
    c->add_option("--rate", rate, "control rate in Hz, 250 .. 4000 (default: the scenario's rates.robot_hz, 1000)");
    c->add_option("--physics-step", physics_step, "the physics world's step in s, at most 0.01 (default: the scenario's rates.physics_step_s, else 2 ms)");
    c->add_option("--out", out, "output directory (default out/run)");
    c->add_option("--fixtures", fixtures, "fixtures directory (default: the source tree's)");
    c->add_option("--task", task, "task folder: ontology.owx, dmps/ (default: FIXTURES/tasks/peg_and_ring)");
    c->add_flag("--quiet", quiet, "no progress line");
    c->add_flag("--compress", compress, "write session and outputs zstd-compressed (.zst)");
    c->add_flag("--trace-rings", trace, "also write rings.txt: the TCP, the gripper and every ring's true pose every 10 ms");
    c->add_flag("--mcap", mcap, "also write run.mcap for Foxglove: the session and its outputs (as `surgauto export` writes them), the robot, the true scene and the camera images");
    add_robot_flags(c, robot_flags);
    c->callback([] { command_exit_code() = run_guarded("run", [] { return cmd_run(scenario, out, fixtures, task, quiet, compress, rate, physics_step, robot_flags, sets, trace, mcap); }); });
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
    auto* c = app.add_subcommand("montecarlo",
                                 "Randomised layouts, viewpoints, objects, orders and faults on every core; JSON lines, summary, picture");
    static MonteCarloOptions o;
    static std::string distribution, shard, fixtures, task;
    static bool no_failures = false;
    static RobotFlags robot_flags;
    static std::vector<std::string> sets;
    o.out = "out/montecarlo";
    c->add_option("--set", sets, "NAME=VALUE: a controller setting for every episode (repeatable; recorded in run.json and each failure's scenario)");
    c->add_option("--episodes", o.episodes, "episodes (default 1000)");
    c->add_option("--seed", o.seed, "seed (default 1)");
    c->add_option("--distribution", distribution,
                  "wide (the default), paper (the earlier, narrower one) or board (the task's own board, moved; "
                  "the default for a board of named pegs)");
    c->add_option("--p-drop", o.faults.drop, "probability of a ring dropped while carried (default 0.3)");
    c->add_option("--p-move", o.faults.move, "probability of a ring moved during the approach (default 0.3)");
    c->add_option("--p-miss", o.faults.miss, "probability of a missed grasp (default 0.15)");
    c->add_option("--p-frames", o.faults.frames, "probability of a window of late or dropped frames (default 0.15)");
    c->add_option("--shard", shard, "run the slice i/n: the episodes k with k % n == i (default 0/1)");
    c->add_option("--jobs", o.jobs, "worker threads (default 0: one per hardware thread); results do not depend on it");
    c->add_option("--physics-step", o.physics_step_s, "the physics world's step in s for every episode, at most 0.01 (default 2 ms; recorded in run.json and each failure's scenario)");
    c->add_option("--out", o.out, "run directory (default out/montecarlo): run.json, episodes.jsonl, summary.json, summary.png, failures/");
    c->add_flag("--resume", o.resume, "continue the run in --out where it stopped (same parameters)");
    c->add_flag("--no-failures", no_failures, "do not write the scenario and session of failed episodes");
    c->add_option("--fixtures", fixtures, "fixtures directory");
    c->add_option("--task", task, "task folder: ontology.owx, dmps/ (default: FIXTURES/tasks/peg_and_ring)");
    c->add_flag("--quiet", o.quiet, "no progress bar");
    add_robot_flags(c, robot_flags);
    c->callback([] {
      o.write_failures = !no_failures;
      command_exit_code() = run_guarded("montecarlo", [] {
        o.settings.clear();
        for (const std::string& t : sets) o.settings.push_back(parse_setting_override(t));
        if (!o.settings.empty()) {
          core::ControllerSettings check{};
          apply_settings(o.settings, check, "--set");
        }
        return cmd_montecarlo(o, distribution, shard, fixtures, task, robot_flags);
      });
    });
  }
  {
    auto* c = app.add_subcommand("montecarlo-merge", "Merge Monte Carlo run directories (shards of one run) into one report");
    static std::vector<std::string> dirs;
    static std::string out;
    c->add_option("dirs", dirs, "run directories (each with run.json and episodes.jsonl)")->required();
    c->add_option("--out", out, "merged run directory")->required();
    c->callback([] { command_exit_code() = run_guarded("montecarlo-merge", [] { return cmd_merge(dirs, out); }); });
  }
}

}  // namespace surgauto::harness
