// The Monte Carlo (montecarlo.hpp).
#include "montecarlo.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "surgauto/io/input_error.hpp"
#include "surgauto/io/number_format.hpp"
#include "surgauto/io/read_file.hpp"
#include "surgauto/session/session.hpp"
#if SURGAUTO_HAVE_EXPORT
#include "session_mcap.hpp"
#endif

namespace fs = std::filesystem;
using nlohmann::json;

namespace surgauto::harness {
namespace {
/// A failed episode run again for its MCAP file was cancelled (the user stopped the run): no file.
struct Cancelled {};

using Clock = std::chrono::steady_clock;

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string colour(int c) { return scene::colour_name(static_cast<scene::Colour>(c)); }

const char* fault_name(FaultKind k) {
  switch (k) {
    case FaultKind::kDropRing: return "drop_ring";
    case FaultKind::kMoveRing: return "move_ring";
    case FaultKind::kDropFrames: return "drop_frames";
    case FaultKind::kLateFrames: return "late_frames";
    case FaultKind::kMissGrasp: return "miss_grasp";
    case FaultKind::kMissedCycles: return "missed_cycles";
  }
  return "?";
}

std::string slurp(const std::string& path) {
  return io::read_input_file(path);
}

void write_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out || !(out << text)) throw io::InputError(tmp, 0, 0, "cannot write file");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw io::InputError(path, 0, 0, "cannot replace file: " + ec.message());
}

/// The largest episodes.jsonl a resume or merge reads, 16 GiB: a run of the most episodes allowed
/// (1000000) at about 1 KiB a record, with room; like every input it must be a regular file.
constexpr std::uint64_t kMaxEpisodesFileBytes = std::uint64_t{16} << 30;

/// The episodes already in a run directory's episodes.jsonl (a last line cut short by a kill is
/// dropped: that episode runs again).
std::map<int, json> read_episodes(const std::string& path) {
  std::map<int, json> out;
  std::error_code ec;
  if (!fs::exists(path, ec)) return out;
  io::check_input_file(path, "cannot open file", kMaxEpisodesFileBytes);
  std::ifstream in(path);
  if (!in) return out;
  std::string line;
  int64_t n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    json j;
    try {
      j = json::parse(line);
    } catch (const json::exception&) {
      if (in.peek() == EOF) break;  // the line being written when the run was killed
      throw io::InputError(path, n, 0, "not a JSON episode record");
    }
    if (!j.is_object() || !j.contains("episode") || !j["episode"].is_number_integer())
      throw io::InputError(path, n, 0, "an episode record needs an integer 'episode'");
    const int k = j["episode"].get<int>();
    if (out.count(k) && out[k] != j) throw io::InputError(path, n, 0, "episode " + std::to_string(k) + " appears twice with different results");
    out[k] = j;
  }
  return out;
}

std::string episodes_text(const std::map<int, json>& eps) {
  std::string text;
  for (const auto& [k, j] : eps) text += j.dump() + "\n";
  return text;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

cv::Scalar bgr(int c) {
  const auto rgb = scene::colour_rgb(static_cast<scene::Colour>(c));
  return cv::Scalar(rgb[2], rgb[1], rgb[0]);
}

void write_picture(const std::string& path, const json& summary, const std::vector<json>& eps) {
  const int W = 1500, H = 520;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  auto text = [&](const std::string& s, int x, int y, double scale = 0.5, cv::Scalar c = cv::Scalar(0, 0, 0)) {
    cv::putText(img, s, {x, y}, cv::FONT_HERSHEY_SIMPLEX, scale, c, 1, cv::LINE_AA);
  };
  // 1. The board seen from above (x up, y left): every episode's rings as grey dots; the rings
  //    (circles) and pegs (filled) of the failed episodes in their colours.
  const PlacementRegion reg;
  const int bx = 30, by = 50, bw = 460, bh = 420;
  auto P = [&](double x, double y) {
    const double u = (reg.y_max + 0.05 - y) / (reg.y_max - reg.y_min + 0.1), v = (reg.x_max + 0.05 - x) / (reg.x_max - reg.x_min + 0.1);
    return cv::Point(bx + static_cast<int>(u * bw), by + static_cast<int>(v * bh));
  };
  cv::rectangle(img, P(reg.x_max, reg.y_max), P(reg.x_min, reg.y_min), cv::Scalar(200, 200, 200), 1);
  text("where rings were (grey); failed episodes: rings (o) and pegs (*)", bx, 30);
  for (const auto& e : eps)
    for (const auto& r : e["layout"]["rings"]) cv::circle(img, P(r[1].get<double>(), r[2].get<double>()), 1, cv::Scalar(190, 190, 190), cv::FILLED);
  for (const auto& e : eps) {
    if (e["success"].get<bool>()) continue;
    for (const auto& r : e["layout"]["rings"]) {
      const auto c = scene::colour_from_name(r[0].get<std::string>());
      cv::circle(img, P(r[1].get<double>(), r[2].get<double>()), 6, bgr(c ? static_cast<int>(*c) : 0), 2, cv::LINE_AA);
    }
    for (const auto& p : e["layout"]["pegs"]) {
      const auto c = scene::colour_from_name(p[0].get<std::string>());
      cv::circle(img, P(p[1].get<double>(), p[2].get<double>()), 4, bgr(c ? static_cast<int>(*c) : 0), cv::FILLED, cv::LINE_AA);
    }
    const auto& r0 = e["layout"]["rings"][0];
    text(std::to_string(e["episode"].get<int>()), P(r0[1].get<double>(), r0[2].get<double>()).x + 8,
         P(r0[1].get<double>(), r0[2].get<double>()).y, 0.35, cv::Scalar(80, 80, 80));
  }
  text("robot", P(reg.x_min - 0.04, 0.0).x - 20, P(reg.x_min - 0.04, 0.0).y, 0.45, cv::Scalar(120, 120, 120));
  // 2. Failure reasons.
  const int fx = 560;
  text("failure reasons (" + std::to_string(summary["failures"].get<int>()) + " of " + std::to_string(summary["episodes"].get<int>()) +
           " episodes; success " + std::to_string(summary["success_rate"].get<double>() * 100.0).substr(0, 5) + " %)",
       fx, 30);
  int row = 0, most = 1;
  for (const auto& [k, v] : summary["failure_reasons"].items()) most = std::max(most, v.get<int>());
  for (const auto& [k, v] : summary["failure_reasons"].items()) {
    const int y = 60 + row * 28;
    cv::rectangle(img, {fx, y - 14}, {fx + 10 + v.get<int>() * 250 / most, y + 4}, cv::Scalar(80, 80, 220), cv::FILLED);
    text(std::to_string(v.get<int>()) + "  " + k, fx + 270, y, 0.4);
    ++row;
  }
  if (row == 0) text("none", fx, 60);
  // 3. Transfer times.
  const int hx = 1080, hw = 380, hy0 = 460, hh = 380;
  std::vector<double> t;
  for (const auto& e : eps)
    for (const auto& v : e["transfer_times_s"])
      if (v.is_number()) t.push_back(v.get<double>());
  text("transfer time per ring (s), " + std::to_string(t.size()) + " transfers", hx, 30);
  if (!t.empty()) {
    const double lo = 0, hi = std::max(1.0, percentile(t, 1.0));
    std::vector<int> bins(30, 0);
    for (double v : t) ++bins[static_cast<std::size_t>(std::clamp(static_cast<int>((v - lo) / (hi - lo) * 30), 0, 29))];
    const int top = std::max(1, *std::max_element(bins.begin(), bins.end()));
    for (int b = 0; b < 30; ++b)
      cv::rectangle(img, {hx + b * hw / 30, hy0 - bins[static_cast<std::size_t>(b)] * (hh - 40) / top}, {hx + (b + 1) * hw / 30 - 2, hy0},
                    cv::Scalar(160, 120, 40), cv::FILLED);
    for (int s = 0; s <= static_cast<int>(hi); s += std::max(1, static_cast<int>(hi / 6)))
      text(std::to_string(s), hx + static_cast<int>((s - lo) / (hi - lo) * hw) - 4, hy0 + 18, 0.4);
  }
  cv::imwrite(path, img);
}

}  // namespace

std::string reason_kind(const std::string& reason) {
  std::string r = reason;
  const auto at = r.find(" at t = ");
  if (at != std::string::npos) {
    const auto during = r.find(" during ", at);
    r = r.substr(0, at > 0 && r[at - 1] == ',' ? at - 1 : at) + (during != std::string::npos ? r.substr(during) : "");
  }
  const auto tl = r.find("time limit of ");
  if (tl != std::string::npos) {
    const auto during = r.find(" during ");
    r = "time limit" + (during != std::string::npos ? r.substr(during) : "");
  }
  const auto paren = r.find(" (t = ");
  if (paren != std::string::npos) r = r.substr(0, paren);
  // Which ring or peg is not part of the kind.
  for (const char* c : {"red", "green", "blue", "yellow"}) {
    for (const char* what : {" ring", " peg"}) {
      const std::string from = std::string("the ") + c + what, to = std::string("a") + what;
      for (auto p = r.find(from); p != std::string::npos; p = r.find(from)) r.replace(p, from.size(), to);
    }
  }
  // Nor how far a ring leans.
  const std::string tilted = "tilted ";
  if (const auto c = r.find(tilted); c != std::string::npos) {
    const auto e = r.find(" degrees", c);
    if (e != std::string::npos) r.replace(c, e + 8 - c, "tilted");
  }
  // Nor how many ticks a contact lasted.
  const std::string collided = "collided ";
  if (const auto c = r.find(collided); c != std::string::npos) {
    const auto e = r.find(" time(s)", c);
    if (e != std::string::npos) r.replace(c, e + 8 - c, "collided");
  }
  while (!r.empty() && (r.back() == ',' || r.back() == ' ')) r.pop_back();
  return r;
}

json run_parameters(const MonteCarloOptions& o) {
  json p = {{"format", "surgauto-montecarlo"}, {"version", 1}, {"episodes", o.episodes}, {"seed", o.seed},
            {"distribution", distribution_name(o.distribution)},
            {"faults", {{"drop", o.faults.drop}, {"move", o.faults.move}, {"miss", o.faults.miss}, {"frames", o.faults.frames}}}};
  if (o.distribution == Distribution::kBoard)  // the board it moves (a resume with another board is refused)
    p["board"] = scene::format_board(o.task_board);
  if (!o.robot.is_default())  // only when given: run.json of a default run stays as it was
    p["robot"] = {{"urdf", o.robot.urdf}, {"skip", o.robot.skip}, {"base_link", o.robot.base_link},
                  {"tcp_link", o.robot.tcp_link}, {"tcp_offset", o.robot.tcp_offset}, {"package_path", o.robot.package_paths}};
  p["world"] = "physics";  // a shard of a run before the kinematic world went has none: not merged with these
  // The physics step: a run before the 2 ms step at every rate (the tick's length up to 2 ms before)
  // has none, so it is neither resumed nor merged with these.
  p["physics_step"] = o.physics_step_s != 0 ? io::format_double(o.physics_step_s) + " s"
                                            : std::string("2 ms (ticks longer than 2 ms: whole equal steps of at most 2 ms)");
  if (!o.settings.empty()) {  // likewise
    json st = json::object();
    for (const auto& v : o.settings) st[v.name] = v.value;
    p["settings"] = st;
  }
  return p;
}

json episode_record(int index, const Scenario& sc, const RunResult& r) {
  json pegs = json::array(), rings = json::array(), seq = json::array(), faults = json::array(), transfers = json::array();
  for (const auto& p : sc.board.pegs) pegs.push_back({colour(static_cast<int>(p.colour)), p.base.x(), p.base.y(), p.height});
  for (const auto& g : sc.board.rings)
    rings.push_back({colour(static_cast<int>(g.colour)), g.centre.x(), g.centre.y(), g.major_radius, g.minor_radius});
  for (int c : sc.sequence) seq.push_back(colour(c));
  for (const auto& f : sc.faults) faults.push_back(fault_name(f.kind));
  for (double t : r.transfer_times) transfers.push_back(num(t));
  json clear = json::object();
  for (const auto& p : sc.board.pegs) clear[colour(static_cast<int>(p.colour))] = num(r.peg_clearance[static_cast<std::size_t>(p.colour)]);
  const auto& eye = sc.board.camera.eye;
  return {{"episode", index},
          {"success", r.success},
          {"reason", r.reason},
          {"kind", r.success ? "success" : reason_kind(r.reason)},
          {"simulated_s", r.simulated_s},
          {"rings", r.rings},
          {"rings_placed", r.rings_placed},
          {"drops", r.drops},
          {"regrasps", r.regrasps},
          {"goal_changes", r.goal_changes},
          {"faults_applied", r.faults_applied},
          {"contacts", r.collisions},
          {"first_contact", r.first_collision},
          {"min_clearance_m", num(r.min_clearance)},
          {"peg_clearance_m", clear},
          {"transfer_times_s", transfers},
          {"ik_failures", r.ik_failures},
          {"ik_obstructed", r.ik_obstructed},
          {"physics_use", {{"max_contacts", r.physics_max_contacts}, {"max_rows", r.physics_max_rows}}},
          {"sequence", seq},
          {"faults", faults},
          {"layout", {{"pegs", pegs}, {"rings", rings}, {"camera_eye", {eye.x(), eye.y(), eye.z()}}}}};
}

json summarise(const json& parameters, std::vector<json> eps, double wall_s, int jobs) {
  std::sort(eps.begin(), eps.end(), [](const json& a, const json& b) { return a["episode"].get<int>() < b["episode"].get<int>(); });
  int ok = 0, drops = 0, regrasps = 0, contacts = 0, with_contact = 0, time_limits = 0;
  int64_t obstructed = 0, with_obstructed = 0;
  int max_contacts = 0, max_rows = 0;  // the physics world's peak use of its fixed sizes
  double min_clear = INFINITY, sim = 0;
  std::vector<double> transfers;
  json reasons = json::object(), failed = json::array();
  for (const auto& e : eps) {
    const bool s = e["success"].get<bool>();
    ok += s ? 1 : 0;
    drops += e["drops"].get<int>();
    regrasps += e["regrasps"].get<int>();
    contacts += e["contacts"].get<int>();
    with_contact += e["contacts"].get<int>() > 0 ? 1 : 0;
    const int64_t ob = e.value("ik_obstructed", int64_t{0});  // older runs (a merge, a resume) lack it
    obstructed += ob;
    with_obstructed += ob > 0 ? 1 : 0;
    if (e["min_clearance_m"].is_number()) min_clear = std::min(min_clear, e["min_clearance_m"].get<double>());
    if (e.contains("physics_use")) {  // older runs (a merge, a resume) lack it
      max_contacts = std::max(max_contacts, e["physics_use"].value("max_contacts", 0));
      max_rows = std::max(max_rows, e["physics_use"].value("max_rows", 0));
    }
    sim += e["simulated_s"].get<double>();
    for (const auto& t : e["transfer_times_s"])
      if (t.is_number()) transfers.push_back(t.get<double>());
    if (!s) {
      const std::string k = e["kind"].get<std::string>();
      reasons[k] = reasons.value(k, 0) + 1;
      failed.push_back(e["episode"]);
      if (k.rfind("time limit", 0) == 0) ++time_limits;
    }
  }
  const int n = static_cast<int>(eps.size());
  double mean = 0;
  for (double t : transfers) mean += t;
  mean = transfers.empty() ? 0.0 : mean / static_cast<double>(transfers.size());
  return {{"distribution", parameters["distribution"]},
          {"seed", parameters["seed"]},
          {"episodes", n},
          {"successes", ok},
          {"success_rate", n ? static_cast<double>(ok) / n : 0.0},
          {"failures", n - ok},
          {"failed_episodes", failed},
          {"failure_reasons", reasons},
          {"time_limits_reached", time_limits},
          {"drops", drops},
          {"regrasps", regrasps},
          {"collisions", contacts},
          {"episodes_with_contact", with_contact},
          {"ik_obstructed", obstructed},
          {"episodes_with_ik_obstructed", with_obstructed},
          {"min_clearance_m", num(min_clear)},
          {"physics_use", {{"max_contacts", max_contacts}, {"max_rows", max_rows}}},
          {"mean_transfer_s", mean},
          {"transfer_s", {{"p50", num(percentile(transfers, 0.5))}, {"p90", num(percentile(transfers, 0.9))},
                          {"p99", num(percentile(transfers, 0.99))}, {"max", num(percentile(transfers, 1.0))}}},
          {"simulated_s", sim},
          {"parameters", parameters},
          {"timing", {{"wall_s", wall_s}, {"jobs", jobs}, {"episodes_per_minute", wall_s > 0 ? 60.0 * n / wall_s : 0.0}}},
          {"wall_s", wall_s},
          {"episodes_detail", eps}};
}

namespace {

void finish(const std::string& dir, const json& params, const std::map<int, json>& all, double wall_s, int jobs) {
  write_atomic(dir + "/episodes.jsonl", episodes_text(all));
  std::vector<json> eps;
  for (const auto& [k, j] : all) eps.push_back(j);
  const json summary = summarise(params, eps, wall_s, jobs);
  write_atomic(dir + "/summary.json", summary.dump(2) + "\n");
  write_picture(dir + "/summary.png", summary, eps);
}

void make_dir(const std::string& d) {
  std::error_code ec;
  fs::create_directories(d, ec);
  if (ec) throw io::InputError(d, 0, 0, "cannot create directory: " + ec.message());
}

}  // namespace

MonteCarloReport run_montecarlo(const LoopSetup& setup, const MonteCarloOptions& o, const std::atomic<bool>* cancel) {
  const auto wall0 = Clock::now();
  MonteCarloReport rep;
  make_dir(o.out);
  const json params = run_parameters(o);
  const std::string run_path = o.out + "/run.json", eps_path = o.out + "/episodes.jsonl";
  std::map<int, json> done;
  if (fs::exists(run_path) || fs::exists(eps_path)) {
    if (!o.resume) throw io::InputError(o.out, 0, 0, "holds a run already: add --resume to continue it, or choose another --out");
    if (fs::exists(run_path)) {
      json before;
      try {
        before = json::parse(slurp(run_path));
      } catch (const json::exception& e) {
        throw io::InputError(run_path, 0, 0, std::string("not JSON: ") + e.what());
      }
      if (before != params)
        throw io::InputError(run_path, 0, 0, "was made with other parameters (" + before.dump() + "); resume needs the same ones");
    }
    done = read_episodes(eps_path);
  }
  write_atomic(run_path, params.dump(2) + "\n");
  if (o.write_failures) make_dir(o.out + "/failures");

  std::vector<int> todo;
  int in_shard = 0;
  for (int k = 0; k < o.episodes; ++k) {
    if (k % o.shards != o.shard) continue;
    ++in_shard;
    if (!done.count(k)) todo.push_back(k);
  }
  const int jobs = std::max(1, o.jobs > 0 ? o.jobs : static_cast<int>(std::thread::hardware_concurrency()));
  std::atomic<std::size_t> next{0};
  std::mutex mu;
  std::condition_variable cv;
  std::deque<json> finished;
  std::vector<std::string> errors;
  int running = jobs;
  std::ofstream log(eps_path, std::ios::app);
  if (!log) throw io::InputError(eps_path, 0, 0, "cannot append to file");

  std::atomic<bool> stop{false};  // the main thread failed: the workers stop too
  auto worker = [&] {
    for (;;) {
      if ((cancel && cancel->load()) || stop.load()) break;
      const std::size_t i = next.fetch_add(1);
      if (i >= todo.size()) break;
      const int k = todo[i];
      Scenario sc = o.distribution == Distribution::kBoard ? board_scenario(o.task_board, o.task_stages, o.seed, k, o.faults)
                                                           : random_scenario(o.distribution, o.seed, k, o.faults);
      sc.robot = o.robot;
      sc.settings = o.settings;
      sc.physics_step_s = o.physics_step_s;
      RunOptions ro;
      ro.cancel = cancel;
      session::Session session;
      std::vector<std::string> outputs;
      RunResult r;
      try {
        r = run_scenario(setup, sc, ro, o.write_failures ? &session : nullptr, o.write_failures ? &outputs : nullptr);
      } catch (const std::exception& e) {
        r = RunResult{};
        r.reason = std::string("error: ") + e.what();
      }
      if (r.reason == "cancelled") break;  // not a result: it runs again on resume
      json rec = episode_record(k, sc, r);
      if (!r.success && o.write_failures) {
        try {
          const std::string base = o.out + "/failures/episode-" + std::to_string(k);
          session::write_text(base + ".yaml", format_scenario(sc));
          const std::string session_text = session::format_session(session);
          session::write_text(base + ".session.txt.zst", session_text);
          std::string text;
          for (const auto& l : outputs) text += l + "\n";
          session::write_text(base + ".outputs.txt.zst", text);
#if SURGAUTO_HAVE_EXPORT
          // The episode for Foxglove (docs/viewing.md), as `surgauto run --mcap` writes it: run again
          // (only a failure pays for it) with the world recorded, which must not change a byte.
          WorldTrace world;
          RunOptions again = ro;
          again.world_trace = &world;
          session::Session replayed;
          std::vector<std::string> replayed_outputs;
          const RunResult second = run_scenario(setup, sc, again, &replayed, &replayed_outputs);
          if (second.reason == "cancelled") throw Cancelled{};  // stopped by the user: no file, and no error
          if (session::format_session(replayed) != session_text)
            throw io::InputError(base + ".mcap", 0, 0, "episode " + std::to_string(k) +
                                                         " run again with its world recorded gave another session: not written (a determinism bug)");
          std::ofstream mcap(base + ".mcap", std::ios::binary | std::ios::trunc);
          if (!mcap) throw io::InputError(base + ".mcap", 0, 0, "cannot write file");
          export_session_mcap(session, parse_outputs(text, base + ".outputs.txt.zst"), base + ".outputs.txt.zst", mcap, &world);
          mcap.close();
          if (!mcap) throw io::InputError(base + ".mcap", 0, 0, "cannot write file");
#endif
        } catch (const Cancelled&) {
        } catch (const std::exception& e) {
          std::lock_guard<std::mutex> lock(mu);
          errors.push_back(e.what());
        }
      }
      {
        std::lock_guard<std::mutex> lock(mu);
        finished.push_back(std::move(rec));
      }
      cv.notify_one();
    }
    {
      std::lock_guard<std::mutex> lock(mu);
      --running;
    }
    cv.notify_one();
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);

  // Whatever happens below, the workers are stopped and joined before this function leaves.
  struct Joiner {
    std::vector<std::thread>& pool;
    std::atomic<bool>& stop;
    ~Joiner() {
      stop.store(true);
      for (auto& t : pool)
        if (t.joinable()) t.join();
    }
  } joiner{pool, stop};
  int ok_before = 0;
  for (const auto& [k, j] : done) ok_before += j["success"].get<bool>() ? 1 : 0;
  int ok = ok_before, count = static_cast<int>(done.size());
  for (;;) {
    std::unique_lock<std::mutex> lock(mu);
    cv.wait(lock, [&] { return !finished.empty() || running == 0; });
    while (!finished.empty()) {
      json rec = std::move(finished.front());
      finished.pop_front();
      lock.unlock();
      log << rec.dump() << "\n";
      log.flush();  // appended as it finishes: a kill loses nothing that finished
      ok += rec["success"].get<bool>() ? 1 : 0;
      ++count;
      ++rep.episodes_run;
      if (!rec["success"].get<bool>() && !o.quiet)
        std::fprintf(stderr, "\r  episode %d failed: %s%*s\n", rec["episode"].get<int>(), rec["reason"].get<std::string>().c_str(), 10, "");
      const int k = rec["episode"].get<int>();
      done[k] = std::move(rec);
      if (!o.quiet) {
        const double el = std::chrono::duration<double>(Clock::now() - wall0).count();
        const int left = in_shard - count;
        const double eta = rep.episodes_run > 0 ? el / rep.episodes_run * left : 0;
        const int width = 40, filled = in_shard ? count * width / in_shard : width;
        std::fprintf(stderr, "\r[%s%s] %d/%d  success %d (%.1f %%)  %d jobs  eta %dm%02ds ", std::string(static_cast<std::size_t>(filled), '#').c_str(),
                     std::string(static_cast<std::size_t>(width - filled), '.').c_str(), count, in_shard, ok, count ? 100.0 * ok / count : 0.0,
                     jobs, static_cast<int>(eta) / 60, static_cast<int>(eta) % 60);
        std::fflush(stderr);
      }
      lock.lock();
    }
    if (running == 0) break;
  }
  for (auto& t : pool) t.join();
  if (!o.quiet) std::fprintf(stderr, "\n");
  log.close();
  for (const auto& e : errors) std::fprintf(stderr, "surgauto montecarlo: could not write a failure's files: %s\n", e.c_str());
  rep.interrupted = cancel && cancel->load();
  rep.complete = static_cast<int>(done.size()) == in_shard;
  rep.total = static_cast<int>(done.size());
  rep.successes = ok;
  finish(o.out, params, done, std::chrono::duration<double>(Clock::now() - wall0).count(), jobs);
  return rep;
}

MonteCarloReport merge_montecarlo(const std::vector<std::string>& dirs, const std::string& out) {
  if (dirs.empty()) throw io::InputError("merge", 0, 0, "no run directories given");
  json params;
  std::map<int, json> all;
  for (const auto& d : dirs) {
    const std::string run_path = d + "/run.json";
    json p;
    try {
      p = json::parse(slurp(run_path));
    } catch (const json::exception& e) {
      throw io::InputError(run_path, 0, 0, std::string("not JSON: ") + e.what());
    }
    if (params.is_null()) params = p;
    else if (p != params)
      throw io::InputError(run_path, 0, 0, "its run has other parameters than " + dirs.front() + "'s: not shards of one run");
    for (auto& [k, j] : read_episodes(d + "/episodes.jsonl")) {
      if (all.count(k) && all[k] != j) throw io::InputError(d + "/episodes.jsonl", 0, 0, "episode " + std::to_string(k) + " differs from another shard's");
      all[k] = j;
    }
  }
  make_dir(out);
  write_atomic(out + "/run.json", params.dump(2) + "\n");
  finish(out, params, all, 0.0, 0);
  MonteCarloReport rep;
  rep.total = static_cast<int>(all.size());
  for (const auto& [k, j] : all) rep.successes += j["success"].get<bool>() ? 1 : 0;
  rep.complete = rep.total == params["episodes"].get<int>();
  return rep;
}

}  // namespace surgauto::harness
