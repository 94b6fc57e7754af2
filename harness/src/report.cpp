#include "report.hpp"

#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "motion_tools.hpp"
#include "plot.hpp"
#include "surgauto/core/controller.hpp"

namespace surgauto::harness {
namespace {

using nlohmann::json;

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// Colour id of a ring index, by the colour the ontology gives it (hasColor); blue when unknown.
int ring_colour_id(const LoopSetup& setup, int ring) {
  if (ring < 0 || ring >= static_cast<int>(setup.knowledge.ring_colours.size())) return 2;
  const auto c = scene::colour_from_name(setup.knowledge.ring_colours[static_cast<std::size_t>(ring)]);
  return c ? static_cast<int>(*c) : 2;
}

cv::Scalar bgr(int colour) {
  const auto c = scene::colour_rgb(static_cast<scene::Colour>(colour));
  return cv::Scalar(c[2], c[1], c[0]);
}

}  // namespace

std::string format_report(const Scenario& sc, const LoopSetup& setup, const RunResult& r, bool with_timing) {
  json j;
  j["scenario"] = sc.name;
  j["success"] = r.success;
  j["reason"] = r.reason;
  j["final_status"] = core::status_name(r.final_status);
  j["simulated_time_s"] = r.simulated_s;
  j["rings"] = r.rings;
  j["rings_placed"] = r.rings_placed;
  json finals = json::array();
  for (std::size_t i = 0; i < r.final_rings.size(); ++i) {
    const scene::Ring& g = r.final_rings[i];
    finals.push_back({{"ring", scene::colour_name(g.colour)}, {"centre", {g.centre.x(), g.centre.y(), g.centre.z()}},
                      {"on_its_peg", i < r.final_on_peg.size() && r.final_on_peg[i]}});
  }
  j["final_rings"] = finals;
  json seq = json::array(), transfers = json::array();
  for (std::size_t k = 0; k < sc.sequence.size(); ++k) seq.push_back(scene::colour_name(static_cast<scene::Colour>(sc.sequence[k])));
  // Per ring in sequence order; a task of stages, per stage then ring (with its stage, from 1).
  const std::size_t stages = sc.sequence.empty() ? 1 : std::max<std::size_t>(1, r.transfer_times.size() / sc.sequence.size());
  for (std::size_t st = 0; st < stages; ++st)
    for (std::size_t k = 0; k < sc.sequence.size(); ++k) {
      json e = {{"ring", scene::colour_name(static_cast<scene::Colour>(sc.sequence[k]))},
                {"transfer_time_s", num(st * sc.sequence.size() + k < r.transfer_times.size() ? r.transfer_times[st * sc.sequence.size() + k] : NAN)}};
      if (stages > 1) e["stage"] = st + 1;
      transfers.push_back(e);
    }
  j["sequence"] = seq;
  j["transfers"] = transfers;
  j["recoveries"] = {{"drops", r.drops}, {"regrasps", r.regrasps}, {"goal_changes", r.goal_changes},
                     {"faults_applied", r.faults_applied}};
  json tl = json::array();
  for (const auto& e : r.timeline) {
    json x = {{"t_s", core::seconds(e.time_ns)}, {"action", setup.action_name(e.action)}, {"status", e.status}};
    if (e.target_ring >= 0 && e.target_ring < static_cast<int>(setup.ring_names().size())) x["ring"] = setup.ring_names()[static_cast<std::size_t>(e.target_ring)];
    x["rule"] = e.rule.empty() ? json(nullptr) : json(e.rule);
    tl.push_back(x);
  }
  j["timeline"] = tl;
  json clear = json::object();
  for (const auto& p : sc.board.pegs)
    clear[scene::colour_name(p.colour)] = num(r.peg_clearance[static_cast<std::size_t>(p.colour)]);
  j["min_clearance_to_peg_m"] = clear;
  j["min_clearance_m"] = num(r.min_clearance);
  j["collisions"] = r.collisions;
  if (!r.first_collision.empty()) j["first_collision"] = r.first_collision;
  j["ik_failures"] = r.ik_failures;
  j["physics_use"] = {{"max_contacts", r.physics_max_contacts}, {"nconmax", r.physics_nconmax}, {"max_rows", r.physics_max_rows}, {"njmax", r.physics_njmax}};
  j["ik_obstructed"] = r.ik_obstructed;
  json faults = json::array();
  for (const auto& [t, what] : r.fault_marks) faults.push_back({{"t_s", core::seconds(t)}, {"fault", what}});
  j["faults"] = faults;
  if (with_timing) {
    const auto& t = r.timing;
    j["timing"] = {{"wall_s", t.total},
                   {"real_time_factor", t.total > 0 ? (r.simulated_s) / t.total : 0.0},
                   {"render_s", t.render},
                   {"perceive_s", t.perceive},
                   {"grasp_check_s", t.grasp_check},
                   
                   {"core_s", t.core},
                   {"ik_s", t.ik},
                   {"arm_and_checks_s", t.arm},
                   {"frames", t.frames},
                   {"full_frames", t.full_frames},
                   {"core_ticks", t.core_ticks},
                   {"core_mean_us", t.core_ticks ? 1e6 * t.core / static_cast<double>(t.core_ticks) : 0.0},
                   {"core_max_us", t.core_max_us},
                   {"ik_calls", t.ik_calls},
                   {"ik_sampled", t.ik_sampled}};
  }
  return j.dump(2) + "\n";
}

void write_pictures(const std::string& dir, const Scenario& sc, const LoopSetup& setup, const RunResult& r) {
  // Trajectories (the paper's Fig. 5, lower row): grasp motions black, place motions in the ring's colour.
  std::vector<PlotSeries> series;
  std::vector<PlotMarker> markers;
  bool first_grasp = true, first_carry = true;
  for (const auto& s : r.segments) {
    if (s.motion != core::ActionMotion::kGrasp && s.motion != core::ActionMotion::kPlace) continue;
    if (s.setpoints.size() < 2) continue;
    PlotSeries p;
    p.points = s.setpoints;
    p.thickness = 2;
    const int colour = ring_colour_id(setup, s.ring);
    if (s.motion == core::ActionMotion::kGrasp) {
      p.colour = cv::Scalar(20, 20, 20);
      p.dashed = false;
      p.label = first_grasp ? setup.action_name(s.action) : "";
      first_grasp = false;
    } else {
      p.colour = bgr(colour);
      p.label = first_carry ? setup.action_name(s.action) + " (ring colour)" : "";
      first_carry = false;
    }
    series.push_back(p);
    markers.push_back({s.goal, p.colour, ""});
  }
  std::vector<PlotPeg> pegs;
  for (const auto& g : sc.board.pegs) {
    PlotPeg pg;
    pg.base = g.base;
    pg.height = g.height;
    pg.radius = g.radius;
    pg.potential_radii = {0.03, 0.08};
    pg.colour = bgr(static_cast<int>(g.colour));
    pegs.push_back(pg);
  }
  write_png(dir + "/trajectories.png",
            draw_views("Executed set-points: MoveAndGrasp (black), CarryAndLeave (ring colour); dashed: 3 cm / 8 cm potentials", series, pegs, markers));

  // Timeline of actions and faults.
  const int W = 1400, H = 300, x0 = 150, x1 = W - 40;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const double T = std::max(1.0, r.simulated_s);
  auto X = [&](double t) { return x0 + static_cast<int>((x1 - x0) * t / T); };
  const char* names[] = {"MoveToStart", "MoveAndGrasp", "CarryAndLeave", "Drop", "End"};
  for (int a = 0; a < 5; ++a) {
    cv::putText(img, names[a], {10, 50 + a * 40}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    cv::line(img, {x0, 45 + a * 40}, {x1, 45 + a * 40}, cv::Scalar(230, 230, 230), 1);
  }
  for (std::size_t i = 0; i < r.timeline.size(); ++i) {
    const auto& e = r.timeline[i];
    const double t_end = i + 1 < r.timeline.size() ? core::seconds(r.timeline[i + 1].time_ns) : T;
    const int a = static_cast<int>(e.action);
    const cv::Scalar c = e.target_ring >= 0 ? bgr(ring_colour_id(setup, e.target_ring)) : cv::Scalar(120, 120, 120);
    cv::rectangle(img, cv::Point(X(core::seconds(e.time_ns)), 35 + a * 40), cv::Point(std::max(X(t_end), X(core::seconds(e.time_ns)) + 2), 55 + a * 40), c, cv::FILLED);
  }
  for (const auto& [t, what] : r.fault_marks) {
    cv::line(img, {X(core::seconds(t)), 25}, {X(core::seconds(t)), 235}, cv::Scalar(0, 0, 255), 1);
    cv::putText(img, what, {X(core::seconds(t)) + 3, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 255), 1, cv::LINE_AA);
  }
  for (int s = 0; s <= static_cast<int>(T); s += std::max(1, static_cast<int>(T / 15))) {
    cv::putText(img, std::to_string(s), {X(s) - 5, 260}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  }
  cv::putText(img, "time (s) -- actions chosen by the rules, coloured by target ring; red lines: faults", {x0, 285},
              cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  write_png(dir + "/timeline.png", img);
}

}  // namespace surgauto::harness
