#pragma once
// The test's own judgement of a recorded verdict (session version 4), independent of the
// simulator's and the core's code: the board is read from the scenario file with yaml-cpp, and
// every ring must lie on its target peg (the file's `target`, else the peg of its colour) by plain geometry (the peg inside its
// hole, the ring flat and at rest on the board), with no collision and the
// task complete. An empty list of problems is a success.
#include <cmath>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "surgauto/core/status.hpp"
#include "surgauto/session/session.hpp"

namespace surgauto::testing {

struct BoardGeometry {
  struct Peg {
    std::string colour;
    double x = 0, y = 0, radius = 0, height = 0;
    std::string name;  ///< "" when the board names it not
  };
  struct Ring {
    std::string colour;
    double major_radius = 0, minor_radius = 0;
    std::string target;  ///< the colour, or the name, of the peg it is to end on
  };
  double table_height = 0;
  std::vector<Peg> pegs;
  std::vector<Ring> rings;
};

/// The board of a scenario YAML file (its `board:` map), read directly.
inline BoardGeometry read_board_geometry(const std::string& scenario_path) {
  const YAML::Node board = YAML::LoadFile(scenario_path)["board"];
  BoardGeometry g;
  g.table_height = board["table_height"].as<double>();
  for (const auto& p : board["pegs"])
    g.pegs.push_back({p["colour"].as<std::string>(), p["base"][0].as<double>(), p["base"][1].as<double>(),
                      p["radius"].as<double>(), p["height"].as<double>(), p["name"] ? p["name"].as<std::string>() : ""});
  for (const auto& r : board["rings"])
    g.rings.push_back({r["colour"].as<std::string>(), r["major_radius"].as<double>(), r["minor_radius"].as<double>(),
                       r["target"] ? r["target"].as<std::string>() : r["colour"].as<std::string>()});
  return g;
}

/// core colour ids (core/percept.hpp) by the names the board file uses.
inline std::string colour_word(int32_t colour) {
  static const char* names[] = {"red", "green", "blue", "yellow", "cyan", "magenta", "purple"};
  return colour >= 0 && colour < 7 ? names[colour] : "?";
}

/// What is wrong with a run by its recorded verdict; empty: every ring on its target peg,
/// no collision, task complete.
inline std::vector<std::string> verdict_problems(const session::Session& s, const BoardGeometry& board) {
  std::vector<std::string> bad;
  if (!s.verdict) return {"the session records no verdict"};
  const session::Verdict& v = *s.verdict;
  if (v.final_status != core::Status::kTaskDone)
    bad.push_back(std::string("final status ") + core::status_name(v.final_status) + ", not task_done");
  if (v.collisions != 0) bad.push_back(std::to_string(v.collisions) + " collision(s)");
  if (v.rings.size() != board.rings.size())
    bad.push_back(std::to_string(v.rings.size()) + " ring(s) recorded, the board has " + std::to_string(board.rings.size()));
  if (v.rings_placed != static_cast<int32_t>(board.rings.size()))
    bad.push_back("the simulator counted " + std::to_string(v.rings_placed) + " ring(s) placed of " + std::to_string(board.rings.size()));
  for (const auto& br : board.rings) {
    int seen = 0;
    for (const auto& r : v.rings) seen += colour_word(r.colour) == br.colour;
    if (seen != 1) bad.push_back("the " + br.colour + " ring is recorded " + std::to_string(seen) + " time(s)");
  }
  for (const auto& r : v.rings) {
    const std::string c = colour_word(r.colour);
    const BoardGeometry::Peg* peg = nullptr;
    const BoardGeometry::Ring* shape = nullptr;
    for (const auto& b : board.rings)
      if (b.colour == c) shape = &b;
    for (const auto& p : board.pegs)
      if (shape && (p.name == shape->target || (p.name.empty() && p.colour == shape->target))) peg = &p;
    if (!peg || !shape) {
      bad.push_back("no " + c + " peg or ring on the board");
      continue;
    }
    // On its peg: the peg inside the ring's hole, its axis within R - r - the peg's radius of the
    // ring's centre (18 mm on the paper board), 0.5 mm more for the soft contacts (a ring resting
    // against its peg in the physics world; the kinematic world put rings down centred). At rest: lying flat on the board, its centre one
    // tube radius above it, within 0.5 mm (the physics world's soft contacts let a ring at rest sink
    // about 20 um into the table; one on the peg's top or on another ring is centimetres up).
    const double off_axis = std::hypot(r.centre.x() - peg->x, r.centre.y() - peg->y);
    const double hole = shape->major_radius - shape->minor_radius - peg->radius + 5e-4;
    if (!(off_axis <= hole))
      bad.push_back("the " + c + " ring's centre is " + std::to_string(off_axis * 1e3) + " mm from its peg's axis (its hole holds the peg within " +
                    std::to_string(hole * 1e3) + " mm)");
    if (!(std::abs(r.centre.z() - (board.table_height + shape->minor_radius)) <= 5e-4))
      bad.push_back("the " + c + " ring is not at rest on the board (centre z " + std::to_string(r.centre.z()) + " m)");
    if (!(std::abs(r.axis.z()) >= std::cos(1e-3) * r.axis.norm()))
      bad.push_back("the " + c + " ring does not lie flat");
    if (!r.on_peg) bad.push_back("the simulator did not count the " + c + " ring on its peg");
  }
  return bad;
}

inline std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : "; ") + x;
  return s;
}

}  // namespace surgauto::testing
