#pragma once
// The random situations of the knowledge cross-checks: the Konclude test and the clingo test
// check the SAME situations (same seed, same count). SURGAUTO_KONCLUDE_SITUATIONS=N sets the count
// for both (default 1,200); 5/6 of them come from random observations through core's predicates,
// with widths and distances on and next to the thresholds, 1/6 are arbitrary fact vectors. The
// rings are the task's (k.table.ring_count); for three rings the draws are the ones the tests
// made when they knew only three-ring tasks.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <vector>

#include <gtest/gtest.h>

#include "surgauto/core/random.hpp"
#include "test_knowledge_support.hpp"

namespace surgauto::testing {

// The core's seeded generator (SplitMix64), with the draws the situations need.
struct Rng {
  core::SplitMix64 g;
  uint64_t next() { return g.next(); }
  int below(int n) { return static_cast<int>(next() % static_cast<uint64_t>(n)); }
  bool coin() { return next() & 1u; }
};

struct RandomSituation {
  core::TaskFacts facts;
  double width = 0.0, distance = 0.0;
  bool observed = false;  // made from an observation: the oracle applies
  core::TaskObservation o;
};

/// How many situations: SURGAUTO_KONCLUDE_SITUATIONS (the long run, e.g. 10000), else 1,200.
inline int situation_count() {
  const char* env = std::getenv("SURGAUTO_KONCLUDE_SITUATIONS");
  if (!env || !*env) return 1200;
  char* end = nullptr;
  const long n = std::strtol(env, &end, 10);
  if (*end != '\0' || n < 12 || n > 1000000) {
    ADD_FAILURE() << "SURGAUTO_KONCLUDE_SITUATIONS must be an integer in 12 .. 1000000, not '" << env << "'";
    return 1200;
  }
  return static_cast<int>(n);
}

/// The first `total` situations of seed 20261212, made for the compiled ontology `k` (its rings,
/// thresholds and targeted actions).
inline std::vector<RandomSituation> random_situations(int total, const knowledge::CompiledKnowledge& k) {
  using surgauto::testing::TaskAction;
  namespace st = surgauto::testing;
  const int rings = k.table.ring_count;
  EXPECT_TRUE(rings >= 1 && rings <= core::kMaxRings) << rings;
  const int from_observations = total - total / 6;  // consistent facts, through the predicates (1,000 of 1,200)
  Rng rng{core::SplitMix64(20261212)};
  // The facts of the waits (wait expired, looks left, awaits a placement, pegs known, each ring seen
  // recently) from a generator of their own, so that the older draws stay as they were.
  Rng waits{core::SplitMix64(20261213)};
  // ... and the push's (the push current, each ring out of reach and its pushes, the motion done).
  Rng pushes{core::SplitMix64(20261214)};
  const int64_t recent = k.thresholds.ring_recent_ns;
  std::vector<RandomSituation> situations;
  situations.reserve(static_cast<std::size_t>(total));
  for (int n = 0; n < total; ++n) {
    RandomSituation x;
    core::TaskFacts& facts = x.facts;
    if (n < from_observations) {
      st::RingOrder seq{};
      for (int i = 0; i < rings; ++i) seq[static_cast<std::size_t>(i)] = static_cast<int8_t>(i);
      for (int i = rings - 1; i > 0; --i) std::swap(seq[static_cast<std::size_t>(i)], seq[static_cast<std::size_t>(rng.below(i + 1))]);
      auto current = static_cast<TaskAction>(rng.below(kCurrentActionCount));
      if (pushes.below(8) == 0) current = TaskAction::kPushAway;
      const bool needs =
          current == TaskAction::kMoveAndGrasp || current == TaskAction::kCarryAndLeave || current == TaskAction::kPushAway;
      const int target = needs ? rng.below(rings) : rng.below(rings + 1) - 1;
      const bool tracking = rng.coin();
      st::RingFlags on_peg{};
      for (int r = 0; r < rings; ++r) on_peg[static_cast<std::size_t>(r)] = rng.coin();
      const bool moving = rng.coin();
      auto o = st::task_observation(k, current, target, st::Grip::kOpen, tracking, on_peg, false, moving, seq);
      // Grasp attempts on both sides of the ontology's maximum (the engine sees the exhausted flag).
      for (int r = 0; r < rings; ++r)
        o.grasp_attempts[static_cast<std::size_t>(r)] =
            rng.coin() ? k.thresholds.max_grasp_attempts + rng.below(3) : rng.below(k.thresholds.max_grasp_attempts);
      // Numbers on and next to the thresholds, and anywhere in the range: Konclude decides the
      // datatype restrictions on the same doubles that core's predicates compare.
      const double widths[] = {0.0, std::nextafter(0.004, 0.0), 0.004, 0.008, std::nextafter(0.04, 0.0), 0.04, 0.045, 0.08,
                               0.08 * static_cast<double>(rng.below(1000)) / 999.0};
      const double distances[] = {0.0, 0.001, 0.005, std::nextafter(0.005, 1.0), 0.02,
                                  0.02 * static_cast<double>(rng.below(1000)) / 999.0};
      o.gripper_width = widths[rng.below(8)];
      o.start_position = core::Vec3::Zero();
      o.ee_position = core::Vec3(distances[rng.below(6)], 0.0, 0.0);
      x.width = o.gripper_width;
      x.distance = (o.ee_position - o.start_position).norm();
      // A wait ran out in a quarter of them; looks begun 0 .. 3 (the maximum is 2), nowhere to look
      // from in an eighth; ages of the sightings on and next to the threshold.
      o.wait_expired = waits.below(4) == 0;
      o.look_attempts = waits.below(4);
      o.can_look = waits.below(8) != 0;
      o.awaits_placement = waits.coin();
      o.pegs_known = waits.below(4) != 0;
      for (int r = 0; r < rings; ++r) {
        const int64_t ages[] = {-1, 0, recent, recent + 1, static_cast<int64_t>(waits.below(1000)) * (recent / 500 + 1)};
        o.ring_sighting_age_ns[static_cast<std::size_t>(r)] = ages[waits.below(5)];
      }
      // The stage: a stage before the last in a quarter, every place seen or not (drawn after the
      // older draws, so that they stay as they were).
      o.final_stage = waits.below(4) != 0;
      o.placements_seen = waits.coin();
      for (int r = 0; r < rings; ++r) {
        o.ring_out_of_reach[static_cast<std::size_t>(r)] = pushes.below(3) == 0;
        o.push_attempts[static_cast<std::size_t>(r)] = pushes.below(k.thresholds.max_push_attempts + 2);
      }
      o.motion_done = pushes.coin();
      x.observed = true;
      x.o = o;
      EXPECT_EQ(core::compute_facts(o, k.thresholds, facts), core::Status::kOk);
    } else {
      facts.ring_count = static_cast<int8_t>(rings);
      for (int f : {core::kFactEeAtStart, core::kFactGripperOpen, core::kFactGripperHoldsRing, core::kFactGripperMoving,
                    core::kFactTrackingValid, core::kFactAllRingsPlaced})
        facts.bits.set(f, rng.coin());
      // One width can only be open, on a ring or empty; the numbers realize the bits.
      if (facts.bits.test(core::kFactGripperOpen)) facts.bits.set(core::kFactGripperHoldsRing, false);
      x.width = facts.bits.test(core::kFactGripperOpen) ? 0.08 : (facts.bits.test(core::kFactGripperHoldsRing) ? 0.01 : 0.001);
      x.distance = facts.bits.test(core::kFactEeAtStart) ? 0.002 : 0.1;
      for (int r = 0; r < rings; ++r) {
        facts.bits.set(core::kFactRingOnPeg + r, rng.coin());
        facts.bits.set(core::kFactNextRing + r, rng.coin());
        facts.bits.set(core::kFactRingExhausted + r, rng.coin());
      }
      for (int f : {core::kFactPegsKnown, core::kFactAwaitsPlacement}) facts.bits.set(f, waits.coin());
      facts.bits.set(core::kFactWaitExpired, waits.below(4) == 0);
      facts.bits.set(core::kFactLooksExhausted, waits.coin());
      for (int r = 0; r < rings; ++r) facts.bits.set(core::kFactRingSeenRecently + r, waits.coin());
      for (int f : {core::kFactStageRingsPlaced, core::kFactFinalStage, core::kFactPlacementsSeen}) facts.bits.set(f, waits.coin());
      facts.current_action = static_cast<TaskAction>(rng.below(kCurrentActionCount));
      if (pushes.below(8) == 0) facts.current_action = TaskAction::kPushAway;
      for (int r = 0; r < rings; ++r) {
        facts.bits.set(core::kFactRingOutOfReach + r, pushes.below(3) == 0);
        facts.bits.set(core::kFactPushesExhausted + r, pushes.coin());
      }
      facts.bits.set(core::kFactMotionDone, pushes.coin());
      facts.bits.set(core::kFactCurrentAction + static_cast<int>(facts.current_action));
      facts.target_ring = static_cast<int8_t>(rng.below(rings + 1) - 1);
      if (facts.target_ring >= 0) facts.bits.set(core::kFactTargetRing + facts.target_ring);
    }
    situations.push_back(x);
  }
  return situations;
}

}  // namespace surgauto::testing
