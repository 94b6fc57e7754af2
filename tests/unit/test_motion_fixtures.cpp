// The committed demonstrations and DMPs (fixtures/tasks/peg_and_ring/demos, fixtures/tasks/peg_and_ring/dmps): regenerating them gives
// the same bytes, and each learned DMP, replayed for a demonstration's own start, goal and
// duration (position) and its own start and goal pose (orientation), stays near that
// demonstration (an independent check that the fixture is sensible, not just that it is
// unchanged); each demonstration learned alone is reproduced closely, and the wrist motion the
// generator promises (exact ends, no jumps, the tilt and turn ranges) is there.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "demo_generator.hpp"
#include "motion_tools.hpp"
#include "surgauto/core/dmp_learning.hpp"
#include "surgauto/core/pose.hpp"
#include "surgauto/io/csv.hpp"
#include "surgauto/io/dmp_json.hpp"

using namespace surgauto;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const char* const kGestures[] = {"MoveAndGrasp", "CarryAndLeave"};

constexpr double kPi = 3.141592653589793;
constexpr double kDeg = kPi / 180.0;

harness::Gesture gesture(int g) { return g == 0 ? harness::Gesture::kMoveAndGrasp : harness::Gesture::kCarryAndLeave; }

core::Quat q_at(const io::Demonstration& d, int k) {
  return core::Quat(d.q[4 * k], d.q[4 * k + 1], d.q[4 * k + 2], d.q[4 * k + 3]);
}
core::Pose pose_at(const io::Demonstration& d, int k) {
  return core::Pose{core::Vec3(d.x[3 * k], d.x[3 * k + 1], d.x[3 * k + 2]), q_at(d, k).normalized()};
}

TEST(MotionFixtures, DemonstrationsRegenerateBitForBit) {
  // The files' bytes, comments included (the command in fixtures/tasks/peg_and_ring/demos/README.md).
  const std::string cmd = "surgauto demos --gesture both --count 15 --seed 1 --rate 100 --out fixtures/tasks/peg_and_ring/demos";
  for (int g = 0; g < 2; ++g) {
    harness::DemoOptions opt;
    for (int i = 0; i < 15; ++i) {
      const auto d = harness::generate_demonstration(gesture(g), i, opt);
      char name[64];
      std::snprintf(name, sizeof name, "/tasks/peg_and_ring/demos/%s/demo_%02d.csv", kGestures[g], i + 1);
      const auto committed = io::read_demonstration(std::string(SURGAUTO_FIXTURES_DIR) + name);
      ASSERT_EQ(committed.t, d.t) << name;
      ASSERT_EQ(committed.x, d.x) << name;
      ASSERT_EQ(committed.q, d.q) << name;
      ASSERT_EQ(io::format_demonstration(d, {std::string("SYNTHETIC demonstration (not recorded human data) of ") + kGestures[g],
                                            "regenerate with: " + cmd}),
                slurp(std::string(SURGAUTO_FIXTURES_DIR) + name))
          << name;
    }
  }
}

TEST(MotionFixtures, TheWristMotionIsTheOnePromised) {
  // demo_generator.hpp: every demonstration carries the orientation; it starts and ends exactly
  // at tool_down(heading) (tool z straight down), moves without a jump, and between the ends it
  // tilts (2-5 degrees approaching, 4-8 carrying) and turns (+-70, +-20 degrees).
  for (int g = 0; g < 2; ++g) {
    harness::DemoOptions opt;
    for (int i = 0; i < 15; ++i) {
      const auto d = harness::generate_demonstration(gesture(g), i, opt);
      const int last = d.samples() - 1;
      ASSERT_EQ(d.q.size(), 4 * d.t.size());
      const core::Quat a = q_at(d, 0), b = q_at(d, last);
      // Tool z straight down at both ends, exactly as far as tool_down() is exact.
      for (const core::Quat& q : {a, b}) EXPECT_LT((q.toRotationMatrix().col(2) + core::Vec3::UnitZ()).norm(), 1e-15);
      double max_step = 0, max_tilt = 0;
      for (int k = 0; k <= last; ++k) {
        const core::Quat q = q_at(d, k);
        EXPECT_NEAR(q.norm(), 1.0, 1e-15);
        if (k > 0) {
          max_step = std::max(max_step, (q.coeffs() - q_at(d, k - 1).coeffs()).norm());  // no sign flip either
        }
        max_tilt = std::max(max_tilt, std::acos(std::clamp(-q.toRotationMatrix().col(2).z(), -1.0, 1.0)));
      }
      EXPECT_LT(max_step, 0.03) << kGestures[g] << " " << i;
      const double turn = std::abs(std::remainder(core::finger_heading(b) - core::finger_heading(a), 2 * kPi));
      if (g == 0) {
        EXPECT_GT(max_tilt, 2.0 * kDeg * 0.99);
        EXPECT_LT(max_tilt, 5.0 * kDeg * 1.01);
        EXPECT_LT(turn, 70.0 * kDeg);
      } else {
        EXPECT_GT(max_tilt, 4.0 * kDeg * 0.99);
        EXPECT_LT(max_tilt, 8.0 * kDeg * 1.01);
        EXPECT_LT(turn, 20.0 * kDeg);
      }
    }
  }
}

TEST(MotionFixtures, LearningFromTheDemonstrationsGivesTheCommittedDmps) {
  for (const char* g : kGestures) {
    const auto demos = harness::read_demonstrations({}, std::string(SURGAUTO_FIXTURES_DIR) + "/tasks/peg_and_ring/demos/" + g);
    ASSERT_EQ(demos.size(), 15u);
    std::vector<core::DemonstrationView> views;
    for (const auto& d : demos) views.push_back(d.view());
    io::DmpFile f;
    f.gesture = g;
    core::DmpParams p;
    p.basis_count = 50;
    ASSERT_EQ(f.model.configure(p), core::Status::kOk);
    core::LearnReport rep;
    ASSERT_EQ(core::learn(f.model, views, &rep), core::Status::kOk);
    EXPECT_TRUE(f.model.has_orientation) << g;
    f.fit_rms = rep.fit_rms;
    f.orientation_fit_rms = rep.orientation_fit_rms;
    EXPECT_EQ(io::format_dmp(f), slurp(std::string(SURGAUTO_FIXTURES_DIR) + "/tasks/peg_and_ring/dmps/" + g + ".dmp.json")) << g;
  }
}

TEST(MotionFixtures, LearnedDmpsStayCloseToEveryDemonstration) {
  for (const char* g : kGestures) {
    const auto file = io::read_dmp(std::string(SURGAUTO_FIXTURES_DIR) + "/tasks/peg_and_ring/dmps/" + g + ".dmp.json");
    const auto demos = harness::read_demonstrations({}, std::string(SURGAUTO_FIXTURES_DIR) + "/tasks/peg_and_ring/demos/" + g);
    core::DmpRollout r;
    ASSERT_EQ(r.configure(file.model), core::Status::kOk);
    double worst_rms = 0;
    for (const auto& d : demos) {
      const int last = d.samples() - 1;
      const core::Vec3 a(d.x[0], d.x[1], d.x[2]), b(d.x[3 * last], d.x[3 * last + 1], d.x[3 * last + 2]);
      const double T = d.t[last] - d.t[0];
      const auto res = harness::run_rollout(r, a, b, T, nullptr);
      ASSERT_EQ(res.status, core::Status::kConverged);
      // Compare at the demonstration's samples (rollout at 10 ms, demos at 100 Hz) until the stop.
      double se = 0;
      int n = 0;
      for (std::size_t k = 0; k < res.samples.size() && static_cast<int>(k) <= last; ++k) {
        const core::Vec3 ref(d.x[3 * k], d.x[3 * k + 1], d.x[3 * k + 2]);
        se += (res.samples[k].x - ref).squaredNorm();
        ++n;
      }
      const double rms = std::sqrt(se / n);
      worst_rms = std::max(worst_rms, rms / (b - a).norm());
    }
    // One DMP for 15 different demonstrations: the shape is shared, the details are not. The
    // relative RMS error (RMS / movement length) stays below 12 %.
    EXPECT_LT(worst_rms, 0.12) << g;
  }
}

// The largest angle between a pose rollout's orientation and the demonstration's at the
// demonstration's samples (the rollout's dt is the demonstrations' 10 ms), until either ends,
// and the pose rollout's positions against the position-only rollout's.
struct OrientationFit {
  double worst_angle = 0;     ///< rad
  double final_excess = 0;    ///< rad: angle to the goal at the end minus the stop rule's allowance
  double position_diff = 0;   ///< m, pose rollout against position rollout
  core::Status status = core::Status::kOk;
};
OrientationFit replay_orientation(const core::DmpModel& model, const io::Demonstration& d) {
  core::DmpRollout r;
  EXPECT_EQ(r.configure(model), core::Status::kOk);
  const int last = d.samples() - 1;
  const double T = d.t[last] - d.t[0];
  const auto res = harness::run_rollout(r, pose_at(d, 0), pose_at(d, last), T, nullptr);
  OrientationFit out;
  out.status = res.status;
  for (std::size_t k = 0; k < res.samples.size() && static_cast<int>(k) <= last; ++k) {
    EXPECT_TRUE(res.samples[k].has_orientation);
    out.worst_angle = std::max(out.worst_angle, core::angle_between(res.samples[k].q, q_at(d, static_cast<int>(k)).normalized()));
  }
  // The stop rule (dmp_model.hpp): within orientation_tolerance of the start's angle to the
  // goal, or within orientation_floor.
  const double allowed = std::max(model.params.orientation_tolerance * core::angle_between(q_at(d, 0).normalized(), q_at(d, last).normalized()),
                                  model.params.orientation_floor);
  out.final_excess = core::angle_between(res.samples.back().q, q_at(d, last).normalized()) - allowed;
  core::DmpRollout rp;
  EXPECT_EQ(rp.configure(model), core::Status::kOk);
  const auto pos = harness::run_rollout(rp, pose_at(d, 0).position, pose_at(d, last).position, T, nullptr);
  for (std::size_t k = 0; k < pos.samples.size() && k < res.samples.size(); ++k)
    out.position_diff = std::max(out.position_diff, (pos.samples[k].x - res.samples[k].x).norm());
  return out;
}

TEST(MotionFixtures, LearnedDmpsFollowEveryDemonstrationsOrientation) {
  // Each committed DMP replayed with a demonstration's own start and goal pose
  // (DmpRollout::start(Pose, Pose, tau)) and duration. One DMP for 15 wrist motions whose turns
  // differ in size and sign: the attractor brings each to its own goal, the forcing term's turn
  // about z scales with each turn (dmp_model.hpp), and what is left is how the 15 differ from
  // their common shape (tilts of 2-8 degrees, timings of their own). Measured (worst over the 15,
  // gcc Release): MoveAndGrasp 4.27 degrees, CarryAndLeave 3.49 (with f_o unscaled, before: 9.17
  // and 7.97, the turns' timing averaged away); bounds 6 and 5 degrees.
  const double bound_deg[] = {6.0, 5.0};
  for (int g = 0; g < 2; ++g) {
    const auto file = io::read_dmp(std::string(SURGAUTO_FIXTURES_DIR) + "/tasks/peg_and_ring/dmps/" + kGestures[g] + ".dmp.json");
    ASSERT_TRUE(file.model.has_orientation) << kGestures[g];
    const auto demos = harness::read_demonstrations({}, std::string(SURGAUTO_FIXTURES_DIR) + "/tasks/peg_and_ring/demos/" + kGestures[g]);
    double worst = 0, worst_final = -1, worst_pos = 0;
    for (const auto& d : demos) {
      const OrientationFit fit = replay_orientation(file.model, d);
      EXPECT_EQ(fit.status, core::Status::kConverged) << d.source;
      worst = std::max(worst, fit.worst_angle);
      worst_final = std::max(worst_final, fit.final_excess);
      worst_pos = std::max(worst_pos, fit.position_diff);
    }
    std::printf("%s: worst orientation error %.3f deg, at the end %.3f deg beyond the stop rule, pose vs position rollout %.3g m\n", kGestures[g],
                worst / kDeg, worst_final / kDeg, worst_pos);
    EXPECT_LT(worst, bound_deg[g] * kDeg) << kGestures[g];
    // Converged means within the stop rule's allowance of the demonstration's goal orientation.
    EXPECT_LE(worst_final, 1e-12) << kGestures[g];
    // The orientation does not change the position's integration (same ODE, same steps).
    EXPECT_EQ(worst_pos, 0.0) << kGestures[g];
  }
}

TEST(MotionFixtures, EachDemonstrationLearnedAloneIsReproduced) {
  // A DMP learned from one demonstration and replayed with its own start, goal pose and duration
  // reproduces its orientation (the core's quaternion DMP against the generator's wrist motion).
  // Measured (worst over the 15 of each gesture, gcc Release): MoveAndGrasp 0.022 degrees,
  // CarryAndLeave 0.002; bound 0.1 degrees.
  for (int g = 0; g < 2; ++g) {
    const auto demos = harness::read_demonstrations({}, std::string(SURGAUTO_FIXTURES_DIR) + "/tasks/peg_and_ring/demos/" + kGestures[g]);
    double worst = 0;
    for (const auto& d : demos) {
      core::DmpModel m;
      core::DmpParams p;
      p.basis_count = 50;
      ASSERT_EQ(m.configure(p), core::Status::kOk);
      const core::DemonstrationView v = d.view();
      ASSERT_EQ(core::learn(m, {&v, 1}), core::Status::kOk);
      const OrientationFit fit = replay_orientation(m, d);
      worst = std::max(worst, fit.worst_angle);
    }
    std::printf("%s: each demonstration alone: worst orientation error %.4f deg\n", kGestures[g], worst / kDeg);
    EXPECT_LT(worst, 0.1 * kDeg) << kGestures[g];
  }
}

}  // namespace
