// The executor's phase table: printed as docs/controller.md shows it (the test fails when the two
// differ), every row reachable (no earlier row shadows it), and one row at most for each
// (phase, event, motion).
#include <gtest/gtest.h>

#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "surgauto/core/action_executor.hpp"

using namespace surgauto::core;

namespace {

std::string motions_text(uint8_t bits) {
  if (bits == kAllMotions) return "all";
  std::string s;
  for (int m = 0; m < kActionMotionCount; ++m)
    if (bits & motion_bit(static_cast<ActionMotion>(m))) s += (s.empty() ? "" : ", ") + std::string(motion_name(static_cast<ActionMotion>(m)));
  return s;
}

std::string print_table() {
  std::ostringstream o;
  o << "| from | event | motions | to | does |\n|---|---|---|---|---|\n";
  for (const PhaseTransition& t : kPhaseTable)
    o << "| " << (t.any_phase ? "any" : phase_name(t.from)) << " | " << event_name(t.event) << " | " << motions_text(t.motions)
      << " | " << phase_name(t.to) << " | " << effect_name(t.effect) << " |\n";
  return o.str();
}

}  // namespace

TEST(PhaseTable, DocsControllerShowsTheTableTheExecutorRuns) {
  const std::string printed = print_table();
  std::cout << printed;
  std::ifstream in(std::string(SURGAUTO_SOURCE_DIR) + "/docs/controller.md");
  ASSERT_TRUE(in) << "docs/controller.md";
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  const std::string begin = "<!-- phase table begin -->\n", end = "<!-- phase table end -->";
  const auto b = doc.find(begin), e = doc.find(end);
  ASSERT_NE(b, std::string::npos);
  ASSERT_NE(e, std::string::npos);
  EXPECT_EQ(doc.substr(b + begin.size(), e - b - begin.size()), printed) << "docs/controller.md's table is not the executor's";
}

TEST(PhaseTable, EveryRowIsReachableAndNoTwoRowsShareAKey) {
  for (std::size_t i = 0; i < kPhaseTable.size(); ++i) {
    const PhaseTransition& t = kPhaseTable[i];
    bool reached = false;
    for (int p = 0; p < kMotionPhaseCount; ++p) {
      if (!t.any_phase && p != static_cast<int>(t.from)) continue;
      for (int m = 0; m < kActionMotionCount; ++m) {
        const uint8_t bit = static_cast<uint8_t>(1u << m);
        if (!(t.motions & bit)) continue;
        reached = reached || find_transition(static_cast<MotionPhase>(p), t.event, bit) == &t;
      }
    }
    EXPECT_TRUE(reached) << "row " << i << " is shadowed by an earlier one";
    for (std::size_t j = 0; j < i; ++j) {
      const PhaseTransition& u = kPhaseTable[j];
      const bool same_from = t.any_phase == u.any_phase && (t.any_phase || t.from == u.from);
      EXPECT_FALSE(same_from && t.event == u.event && (t.motions & u.motions) != 0) << "rows " << j << " and " << i << " overlap";
    }
  }
}

TEST(PhaseTable, AnEventWithoutARowIsNoTransitionNotASilentStep) {
  EXPECT_EQ(find_transition(MotionPhase::kSettle, PhaseEvent::kOffPeg, motion_bit(ActionMotion::kGrasp)), nullptr);
  EXPECT_EQ(find_transition(MotionPhase::kClose, PhaseEvent::kArrived, motion_bit(ActionMotion::kGrasp)), nullptr);
  EXPECT_STREQ(phase_name(MotionPhase::kLift), "lift");
  EXPECT_STREQ(event_name(PhaseEvent::kLost), "lost");
}
