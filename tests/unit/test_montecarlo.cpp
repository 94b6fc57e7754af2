// The Monte Carlo's distributions and its failure kinds (harness/src/distribution.hpp,
// montecarlo.hpp): episode k is a function of (distribution, seed, k) alone and reads back from
// its YAML; the wide distribution keeps what issue 10 asks of it (separations, the reachable
// region, the camera sector, object sizes) and draws only boards the camera wholly sees (checked
// here by projecting independently of out_of_view); failure reasons group into kinds without the
// ring, the peg, the time or a contact count.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "distribution.hpp"
#include "montecarlo.hpp"
#include "scenario.hpp"
#include "surgauto/scene/board.hpp"

using namespace surgauto;
using namespace surgauto::harness;

namespace {

constexpr double kPi = 3.141592653589793;

double planar(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return (a - b).head<2>().norm(); }

// A pinhole projection of a base-frame point written out here (not camera::project).
bool pixel(const scene::CameraModel& cam, const Eigen::Vector3d& p, double& u, double& v) {
  const Eigen::Vector3d c = cam.base_from_camera.inverse() * p;
  if (c.z() <= 1e-6) return false;
  u = cam.fx * c.x() / c.z() + cam.cx;
  v = cam.fy * c.y() / c.z() + cam.cy;
  return true;
}

TEST(MonteCarlo, AnEpisodeIsAFunctionOfSeedAndIndexAndReadsBackFromItsYaml) {
  const FaultRates rates;
  for (const Distribution d : {Distribution::kWide, Distribution::kPaper})
    for (int k = 0; k < 20; ++k) {
      const Scenario a = random_scenario(d, 7, k, rates), b = random_scenario(d, 7, k, rates);
      EXPECT_EQ(format_scenario(a), format_scenario(b)) << k;
      EXPECT_EQ(format_scenario(parse_scenario(format_scenario(a), a.name)), format_scenario(a)) << k;
      EXPECT_NE(format_scenario(a), format_scenario(random_scenario(d, 7, k + 1, rates))) << k;
      EXPECT_NE(format_scenario(a), format_scenario(random_scenario(d, 8, k, rates))) << k;
    }
}

// A run's parameters say the physics step, so that a run (or shard) in another world is neither
// resumed nor merged with it: the default, and a step given with --physics-step.
TEST(MonteCarlo, RunParametersNameThePhysicsStep) {
  MonteCarloOptions o;
  const auto plain = run_parameters(o);
  ASSERT_TRUE(plain.contains("physics_step"));
  EXPECT_NE(plain["physics_step"].get<std::string>().find("2 ms"), std::string::npos);
  o.physics_step_s = 0.001;
  const auto given = run_parameters(o);
  EXPECT_EQ(given["physics_step"].get<std::string>(), "0.001 s");
  EXPECT_NE(plain, given);
}

TEST(MonteCarlo, TheWideDistributionHoldsItsPromises) {
  const FaultRates rates;
  const PlacementRegion region;
  double table_min = 1e9, table_max = -1e9;
  int moved = 0, dropped = 0, missed = 0, frames = 0, combined = 0;
  std::map<int, int> robot_hz, camera_hz;
  double az_min = 1e9, az_max = -1e9, el_min = 1e9, el_max = -1e9, aim_max = 0;
  for (int k = 0; k < 300; ++k) {
    const Scenario s = random_scenario(Distribution::kWide, 3, k, rates);
    const scene::Board& b = s.board;
    const Eigen::Vector3d centre(0.5, 0.0, b.table_height);
    table_min = std::min(table_min, b.table_height), table_max = std::max(table_max, b.table_height);
    EXPECT_NEAR(b.workspace_min.z() - b.table_height, -0.01, 1e-12) << k << ": the workspace floor moves with the table";
    for (const auto& p : b.pegs) EXPECT_NEAR(p.base.z(), b.table_height, 1e-12) << k;
    ++robot_hz[s.robot_hz];
    ++camera_hz[s.camera_hz];
    for (std::size_t i = 0; i < b.pegs.size(); ++i)
      for (std::size_t j = i + 1; j < b.pegs.size(); ++j) EXPECT_GE(planar(b.pegs[i].base, b.pegs[j].base), 0.08) << k;
    for (const auto& r : b.rings)
      for (const auto& p : b.pegs) EXPECT_GE(planar(r.centre, p.base), 0.08) << k;
    for (std::size_t i = 0; i < b.rings.size(); ++i)
      for (std::size_t j = i + 1; j < b.rings.size(); ++j) EXPECT_GE(planar(b.rings[i].centre, b.rings[j].centre), 0.07) << k;
    auto in_region = [&](const Eigen::Vector3d& p) {
      const double rho = std::hypot(p.x(), p.y());
      return p.x() >= region.x_min && p.x() <= region.x_max && p.y() >= region.y_min && p.y() <= region.y_max &&
             rho >= region.r_min && rho <= region.r_max;
    };
    for (const auto& p : b.pegs) {
      EXPECT_TRUE(in_region(p.base)) << k;
      EXPECT_GE(p.height, 0.06) << k;
      EXPECT_LE(p.height, 0.10) << k;
    }
    for (const auto& r : b.rings) {
      EXPECT_TRUE(in_region(r.centre)) << k;
      EXPECT_NEAR(r.major_radius, 0.03, 0.03 * 0.15 + 1e-12) << k;
      EXPECT_NEAR(r.minor_radius, 0.006, 0.006 * 0.2 + 1e-12) << k;
      EXPECT_NEAR(r.centre.z(), b.table_height + r.minor_radius, 1e-12) << k;
    }
    // The camera: 0.5 .. 1.0 m from the board centre, on the sector, its optical axis through the
    // table's plane within 8 cm of the board centre in x and in y.
    const Eigen::Vector3d eye = b.camera.base_from_camera.translation(), d = eye - centre;
    EXPECT_GE(d.norm(), 0.5 - 1e-9) << k;
    EXPECT_LE(d.norm(), 1.0 + 1e-9) << k;
    const Eigen::Vector3d axis = b.camera.base_from_camera.linear().col(2);
    ASSERT_LT(axis.z(), 0.0) << k << ": looks down";
    const Eigen::Vector3d hit = eye + axis * ((centre.z() - eye.z()) / axis.z());
    EXPECT_LE(std::abs(hit.x() - centre.x()), 0.08 + 1e-9) << k << ": aimed near the centre";
    EXPECT_LE(std::abs(hit.y() - centre.y()), 0.08 + 1e-9) << k << ": aimed near the centre";
    aim_max = std::max(aim_max, (hit - centre).head<2>().norm());
    const double az = std::atan2(d.y(), d.x()) * 180 / kPi, el = std::asin(d.z() / d.norm()) * 180 / kPi;
    az_min = std::min(az_min, az), az_max = std::max(az_max, az), el_min = std::min(el_min, el), el_max = std::max(el_max, el);
    EXPECT_LE(std::abs(az), 120.0 + 1e-9) << k;
    EXPECT_GE(el, 25.0 - 1e-9) << k;
    EXPECT_LE(el, 88.0 + 1e-9) << k;
    // Wholly in the image, by a projection of our own: every peg's top and foot, every ring's rim.
    EXPECT_EQ(out_of_view(b), "") << k;
    for (const auto& p : b.pegs)
      for (const double z : {0.0, p.height}) {
        double u = 0, v = 0;
        ASSERT_TRUE(pixel(b.camera, p.base + Eigen::Vector3d(0, 0, z), u, v)) << k;
        EXPECT_TRUE(u >= 0 && u <= b.camera.width - 1 && v >= 0 && v <= b.camera.height - 1) << k << " peg at " << u << ", " << v;
      }
    for (const auto& r : b.rings)
      for (int a = 0; a < 12; ++a) {
        double u = 0, v = 0;
        const double th = a * kPi / 6;
        ASSERT_TRUE(pixel(b.camera, r.centre + (r.major_radius + r.minor_radius) * Eigen::Vector3d(std::cos(th), std::sin(th), 0), u, v));
        EXPECT_TRUE(u >= 0 && u <= b.camera.width - 1 && v >= 0 && v <= b.camera.height - 1) << k << " ring at " << u << ", " << v;
      }
    int kinds = 0;
    for (const auto& f : s.faults) {
      kinds += f.kind == FaultKind::kMoveRing || f.kind == FaultKind::kDropRing || f.kind == FaultKind::kMissGrasp ||
               f.kind == FaultKind::kLateFrames || f.kind == FaultKind::kDropFrames;
      moved += f.kind == FaultKind::kMoveRing;
      dropped += f.kind == FaultKind::kDropRing;
      missed += f.kind == FaultKind::kMissGrasp;
      frames += f.kind == FaultKind::kLateFrames || f.kind == FaultKind::kDropFrames;
      if (f.kind == FaultKind::kMoveRing) {
        EXPECT_GE(f.by.norm(), 0.02 - 1e-12) << k;
        EXPECT_LE(f.by.norm(), 0.04 + 1e-12) << k;
      }
    }
    combined += kinds >= 2;
  }
  // Every fault occurs, alone and combined, near its rate; the sector is covered.
  EXPECT_NEAR(dropped / 300.0, rates.drop, 0.08);
  EXPECT_GT(moved, 40);  // 0.3, less the draws where no move keeps the separations
  EXPECT_NEAR(missed / 300.0, rates.miss, 0.06);
  EXPECT_NEAR(frames / 300.0, rates.frames, 0.06);
  EXPECT_GT(combined, 30);
  EXPECT_LT(az_min, -90.0);
  EXPECT_GT(az_max, 90.0);
  EXPECT_LT(el_min, 35.0);
  EXPECT_GT(el_max, 78.0);
  EXPECT_GT(aim_max, 0.06) << "the aim point's offsets are drawn";
  // The table -8 .. +5 cm from the base plane, the range covered.
  EXPECT_GE(table_min, -0.08);
  EXPECT_LE(table_max, 0.05);
  EXPECT_LT(table_min, -0.07);
  EXPECT_GT(table_max, 0.04);
  // The rates users run at, each drawn (about 75 and 100 times in 300).
  EXPECT_EQ(robot_hz.size(), 4u);
  for (const int hz : {250, 500, 1000, 2000}) EXPECT_GT(robot_hz[hz], 45) << hz << " Hz";
  EXPECT_EQ(camera_hz.size(), 3u);
  for (const int hz : {15, 30, 60}) EXPECT_GT(camera_hz[hz], 65) << hz << " fps";
}

TEST(MonteCarlo, TheBoardDistributionMovesTheTasksBoardAsOneAndKeepsItInView) {
  // The task's own board (twelve named pegs, six rings around the left ones): each episode is a
  // function of (seed, index), reads back from its YAML, keeps every peg's name and every ring's
  // target, and moves pegs and rings together (their distances kept, each ring still around its
  // peg), at most 2 cm and 6 degrees, every peg and ring in the image (projected here).
  const scene::Board base = scene::load_board(SURGAUTO_FIXTURES_DIR "/tasks/fls_peg_transfer/scenes/board.yaml");
  const FaultRates rates;
  int moved_faults = 0;
  for (int k = 0; k < 60; ++k) {
    const Scenario s = board_scenario(base, 2, 11, k, rates);
    EXPECT_EQ(format_scenario(s), format_scenario(board_scenario(base, 2, 11, k, rates))) << k;
    EXPECT_EQ(format_scenario(parse_scenario(format_scenario(s), s.name)), format_scenario(s)) << k;
    EXPECT_NE(format_scenario(s), format_scenario(board_scenario(base, 2, 11, k + 1, rates))) << k;
    const scene::Board& b = s.board;
    ASSERT_EQ(b.pegs.size(), base.pegs.size());
    ASSERT_EQ(b.rings.size(), base.rings.size());
    EXPECT_GE(s.time_limit, 40.0 * 6 * 2);
    for (std::size_t i = 0; i < b.pegs.size(); ++i) {
      EXPECT_EQ(b.pegs[i].name, base.pegs[i].name);
      EXPECT_NEAR(b.pegs[i].base.z(), b.table_height, 1e-12) << k;
      for (std::size_t j = 0; j < b.pegs.size(); ++j)
        EXPECT_NEAR(planar(b.pegs[i].base, b.pegs[j].base), planar(base.pegs[i].base, base.pegs[j].base), 1e-9) << k;
      EXPECT_LT(planar(b.pegs[i].base, base.pegs[i].base), 0.02 * std::sqrt(2.0) + 0.35 * std::sin(6.0 * kPi / 180.0)) << k;
    }
    for (std::size_t i = 0; i < b.rings.size(); ++i) {
      EXPECT_EQ(b.rings[i].target, base.rings[i].target) << k;
      EXPECT_NEAR(planar(b.rings[i].centre, b.pegs[i].base), planar(base.rings[i].centre, base.pegs[i].base), 1e-9) << k;
      // In view: the rim's 16 points, inside the image.
      for (int a = 0; a < 16; ++a) {
        const double t = a * kPi / 8;
        const Eigen::Vector3d p = b.rings[i].centre + b.rings[i].major_radius * Eigen::Vector3d(std::cos(t), std::sin(t), 0.0);
        double u = 0, v = 0;
        ASSERT_TRUE(pixel(b.camera, p, u, v)) << k;
        EXPECT_TRUE(u >= 0 && v >= 0 && u < b.camera.width && v < b.camera.height) << k << " ring " << i << " " << u << "," << v;
      }
    }
    for (const Fault& f : s.faults)
      if (f.kind == FaultKind::kMoveRing) {
        ++moved_faults;
        for (const auto& r : b.rings)
          if (static_cast<int>(r.colour) == f.ring) {
            scene::Ring after = r;
            after.centre += Eigen::Vector3d(f.by.x(), f.by.y(), 0.0);
            bool around = false;
            for (const auto& p : b.pegs) around = around || (scene::ring_threaded_on(r, p) && scene::ring_threaded_on(after, p));
            EXPECT_TRUE(around) << k << ": a ring moved off the peg it was around";
          }
      }
  }
  EXPECT_GT(moved_faults, 5);
}

TEST(MonteCarlo, OutOfViewNamesWhatTheCameraDoesNotSee) {
  Scenario s = paper_scenario();
  EXPECT_EQ(out_of_view(s.board), "");
  s.board.rings[0].centre.y() = 3.0;  // far off to the side
  EXPECT_NE(out_of_view(s.board).find(std::string(scene::colour_name(s.board.rings[0].colour)) + " ring"), std::string::npos)
      << out_of_view(s.board);
}

TEST(MonteCarlo, FailureKindsLeaveOutTheRingThePegTheTimeAndTheCount) {
  EXPECT_EQ(reason_kind("safe stop: the green ring was not seen for 1 s when the rules wanted it, at t = 21.967 s during Drop"),
            "safe stop: a ring was not seen for 1 s when the rules wanted it during Drop");
  EXPECT_EQ(reason_kind("safe stop: the blue peg was not seen after looking from the side (peg_not_found), at t = 1.001 s during MoveToStart"),
            "safe stop: a peg was not seen after looking from the side (peg_not_found) during MoveToStart");
  EXPECT_EQ(reason_kind("all rings placed, but the arm collided 120 time(s)"), "all rings placed, but the arm collided");
  EXPECT_EQ(reason_kind("time limit of 120 s reached during End"), "time limit during End");
  EXPECT_EQ(reason_kind("safe stop: the red ring is out of reach (no grasp candidate passed the reachability check) (it lies around the "
                        "green peg: no top-down grasp clears that peg), at t = 25.482 s"),
            "safe stop: a ring is out of reach (no grasp candidate passed the reachability check) (it lies around a peg: no top-down "
            "grasp clears that peg)");
  EXPECT_EQ(reason_kind("safe stop: the blue ring is out of reach (no grasp candidate passed the reachability check) (it lies tilted 59 "
                        "degrees beside the green peg: the hand, closing across the tube, cannot come down without meeting that peg), at t "
                        "= 27.4 s"),
            "safe stop: a ring is out of reach (no grasp candidate passed the reachability check) (it lies tilted beside a peg: the "
            "hand, closing across the tube, cannot come down without meeting that peg)");
}

}  // namespace
