// SettleJudge on its own: when a held ring over its peg is let go, corrected, or given up on.
#include <gtest/gtest.h>

#include "core_world_fixture.hpp"
#include "surgauto/core/settle_judge.hpp"

using namespace surgauto;
using namespace surgauto::core;
using surgauto::testing::HandWorld;

namespace {

constexpr int kRed = 0;

struct Fixture {
  HandWorld h;
  SettleJudge j;
  const PlacementSettings& p = h.cfg.settings.placement;
  Fixture() {
    j.configure(h.cfg.settings.placement, h.cfg.settings.perception.on_peg_radius);
    j.reset();
    EXPECT_EQ(h.see(), Status::kOk);  // calibrates the pegs
    EXPECT_TRUE(h.world.pegs_calibrated());
  }
  /// The red ring seen `off` from its peg's axis at the next frame.
  SettleAnswer seen_off(const Vec3& off) {
    h.set_ring(kColourRed, Vec3(h.peg_top[0].x(), h.peg_top[0].y(), 0.09) + off);
    EXPECT_EQ(h.see(), Status::kOk);
    return j.judge(h.now, h.world, kRed);
  }
};

}  // namespace

TEST(SettleJudge, ARingCentredOverItsPegIsLetGoConfirmed) {
  Fixture f;
  f.j.start(f.h.now);
  f.h.now += f.p.settle_ns;  // percepts from before settle_ns are not fresh
  EXPECT_EQ(f.seen_off(Vec3(0.001, 0, 0)), SettleAnswer::kSettled);
  EXPECT_TRUE(f.j.release_confirmed());
}

TEST(SettleJudge, APerceptTakenBeforeTheArmSettledIsNotJudged) {
  Fixture f;
  f.j.start(f.h.now);
  EXPECT_EQ(f.seen_off(Vec3(0.001, 0, 0)), SettleAnswer::kWait);
}

TEST(SettleJudge, TwoAgreeingPerceptsOffTheAxisAskForTheirMeanAsACorrection) {
  Fixture f;
  f.j.start(f.h.now);
  f.h.now += f.p.settle_ns;
  EXPECT_EQ(f.seen_off(Vec3(0.006, 0, 0)), SettleAnswer::kWait) << "one percept is no basis";
  EXPECT_EQ(f.seen_off(Vec3(0.008, 0, 0)), SettleAnswer::kCorrect);
  EXPECT_NEAR(f.j.correction().x(), 0.007, 1e-12);
  EXPECT_EQ(f.j.corrections(), 1);
}

TEST(SettleJudge, DisagreeingPerceptsAreGivenUpOnAfterThreeAndAnErrorNoSlipMakesIsNotCorrected) {
  Fixture f;
  f.j.start(f.h.now);
  f.h.now += f.p.settle_ns;
  EXPECT_EQ(f.seen_off(Vec3(0.006, 0, 0)), SettleAnswer::kWait);
  EXPECT_EQ(f.seen_off(Vec3(0.0, 0.006, 0)), SettleAnswer::kWait);
  EXPECT_EQ(f.seen_off(Vec3(-0.006, 0, 0)), SettleAnswer::kSettled);
  EXPECT_TRUE(f.j.release_confirmed()) << "6 mm off is within a threaded ring's reach of the axis";

  Fixture g;
  g.j.start(g.h.now);
  g.h.now += g.p.settle_ns;
  const double big = g.p.max_correction + 0.002;
  EXPECT_EQ(g.seen_off(Vec3(big, 0, 0)), SettleAnswer::kWait);
  EXPECT_EQ(g.seen_off(Vec3(big, 0, 0)), SettleAnswer::kSettled);
  EXPECT_EQ(g.j.corrections(), 0);
}

TEST(SettleJudge, NoFreshPerceptIsATimeoutAndTheCorrectionsAreBounded) {
  Fixture f;
  f.j.start(f.h.now);
  EXPECT_EQ(f.j.judge(f.h.now + f.p.settle_timeout_ns, f.h.world, kRed), SettleAnswer::kWait);
  EXPECT_EQ(f.j.judge(f.h.now + f.p.settle_timeout_ns + 1, f.h.world, kRed), SettleAnswer::kTimeout);

  Fixture g;
  g.j.start(g.h.now);
  for (int k = 0; k < g.p.max_corrections; ++k) {
    g.h.now += g.p.settle_ns;
    EXPECT_EQ(g.seen_off(Vec3(0.005, 0, 0)), SettleAnswer::kWait);
    EXPECT_EQ(g.seen_off(Vec3(0.005, 0, 0)), SettleAnswer::kCorrect);
    g.j.restart(g.h.now);
  }
  g.h.now += g.p.settle_ns;
  EXPECT_EQ(g.seen_off(Vec3(0.005, 0, 0)), SettleAnswer::kSettled) << "after max_corrections: let go as it is";
}
