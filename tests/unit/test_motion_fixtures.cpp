// The committed demonstrations and DMPs (fixtures/demos, fixtures/dmps): regenerating them gives
// the same bytes, and each learned DMP, replayed for a demonstration's own start, goal and
// duration, stays near that demonstration (an independent check that the fixture is sensible,
// not just that it is unchanged).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "demo_generator.hpp"
#include "motion_tools.hpp"
#include "surgauto/core/dmp_learning.hpp"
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

TEST(MotionFixtures, DemonstrationsRegenerateBitForBit) {
  for (int g = 0; g < 2; ++g) {
    harness::DemoOptions opt;
    for (int i = 0; i < 15; ++i) {
      const auto d = harness::generate_demonstration(g == 0 ? harness::Gesture::kMoveAndGrasp : harness::Gesture::kCarryAndLeave, i, opt);
      char name[64];
      std::snprintf(name, sizeof name, "/demos/%s/demo_%02d.csv", kGestures[g], i + 1);
      const auto committed = io::read_demonstration(std::string(SURGAUTO_FIXTURES_DIR) + name);
      ASSERT_EQ(committed.t, d.t) << name;
      ASSERT_EQ(committed.x, d.x) << name;
    }
  }
}

TEST(MotionFixtures, LearningFromTheDemonstrationsGivesTheCommittedDmps) {
  for (const char* g : kGestures) {
    const auto demos = harness::read_demonstrations({}, std::string(SURGAUTO_FIXTURES_DIR) + "/demos/" + g);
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
    f.fit_rms = rep.fit_rms;
    EXPECT_EQ(io::format_dmp(f), slurp(std::string(SURGAUTO_FIXTURES_DIR) + "/dmps/" + g + ".dmp.json")) << g;
  }
}

TEST(MotionFixtures, LearnedDmpsStayCloseToEveryDemonstration) {
  for (const char* g : kGestures) {
    const auto file = io::read_dmp(std::string(SURGAUTO_FIXTURES_DIR) + "/dmps/" + g + ".dmp.json");
    const auto demos = harness::read_demonstrations({}, std::string(SURGAUTO_FIXTURES_DIR) + "/demos/" + g);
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

}  // namespace
