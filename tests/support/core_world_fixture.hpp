#pragma once
// A WorldModel of the paper's board for the executor's units (GraspTarget, SettleJudge,
// MotionPlan): the shipped ontology and settings, percepts written by hand.
// Ring indices are the task's (red 0, green 1, blue 2); colour slots are the percept's.
#include <string>

#include "surgauto/config/controller_files.hpp"
#include "surgauto/core/controller_config.hpp"
#include "surgauto/core/percept.hpp"
#include "surgauto/core/world_model.hpp"

namespace surgauto::testing {

inline const core::ControllerConfig& paper_config() {
  static const core::ControllerConfig c = [] {
    const std::string fx = SURGAUTO_FIXTURES_DIR;
    config::TaskOptions opt;
    opt.sequence = {"red", "blue", "green"};
    return config::load_controller_config(fx + "/tasks/peg_and_ring/ontology.owx", fx + "/tasks/peg_and_ring/dmps",
                                          fx + "/tasks/peg_and_ring/scenes/paper.yaml", opt);
  }();
  return c;
}

/// The paper's pegs, 8 cm tall (red, green, blue), and rings lying flat 13 cm before them.
struct HandWorld {
  core::ControllerConfig cfg = paper_config();
  core::WorldModel world;
  core::Percept p;
  int64_t now = 0;
  std::array<core::Vec3, 3> peg_top{core::Vec3(0.42, 0.25, 0.08), core::Vec3(0.60, -0.12, 0.08), core::Vec3(0.62, -0.22, 0.08)};

  HandWorld() {
    world.configure(cfg.settings, cfg.rules);
    for (int c = 0; c < 3; ++c) {
      p.pegs[static_cast<std::size_t>(c)].found = true;
      p.pegs[static_cast<std::size_t>(c)].colour = c;
      p.pegs[static_cast<std::size_t>(c)].top = peg_top[static_cast<std::size_t>(c)];
    }
    set_ring(core::kColourRed, core::Vec3(0.42, 0.12, 0.006));
  }
  core::RingPercept& ring(int colour) { return p.rings[static_cast<std::size_t>(colour)]; }
  void set_ring(int colour, const core::Vec3& centre) {
    core::RingPercept& r = ring(colour);
    r.found = true;
    r.colour = colour;
    r.centre = centre;
    r.grasp = centre + core::Vec3(-0.03, 0, 0);
    r.points = 500;
  }
  /// A candidate at `angle` around the ring's centre, on its tube's centre circle.
  void add_candidate(int colour, double angle, core::Verdict v, double heading = 0.0) {
    core::RingPercept& r = ring(colour);
    core::GraspCandidate& c = r.candidates[static_cast<std::size_t>(r.candidate_count++)];
    c.point = r.centre + 0.03 * core::Vec3(std::cos(angle), std::sin(angle), 0.0);
    c.heading = heading;
    c.verdict = v;
  }
  /// A new frame, 33 ms after the last, ingested.
  core::Status see() {
    now += 33 * core::kNsPerMs;
    p.time_ns = p.scene_time_ns = now;
    return world.ingest(p, now, -1);
  }
};

}  // namespace surgauto::testing
