// core::Controller on its own, without the camera or robot adapters: a scripted world (a robot
// that reaches every set-point, a gripper that closes on a ring's tube, percepts made from the
// true ring and peg positions) drives it through its phases, corrections before release, the ring
// that is never found, and every hold: invalid input, stale and future percepts, ticks with a bad
// period, goals outside the workspace; the first output is the measured pose, every output is
// finite, set-points stay within the limits while moving and while braking, the gripper is told
// once per command, and a configuration with a bad setting is refused naming it.
#include <fstream>
#include <sstream>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "setpoint_limits.hpp"
#include "surgauto/config/controller_files.hpp"
#include "surgauto/core/controller.hpp"
#include "surgauto/core/world_model.hpp"

using namespace surgauto;
using namespace surgauto::core;

namespace {

/// The shipped ontology's grasp action (its second; KnowledgeLoader checks the order).
constexpr ActionId kMoveAndGrasp = 1;
constexpr ActionId kStop = 5;      ///< ... its stop
constexpr ActionId kPushAway = 7;  ///< ... and its push

std::string fx(const std::string& p) { return std::string(SURGAUTO_FIXTURES_DIR) + "/" + p; }

ControllerConfig paper_config() {
  static const ControllerConfig c = [] {
    config::TaskOptions opt;
    opt.sequence = {"red", "blue", "green"};
    return config::load_controller_config(fx("tasks/peg_and_ring/ontology.owx"), fx("tasks/peg_and_ring/dmps"), fx("tasks/peg_and_ring/scenes/paper.yaml"), opt);
  }();
  return c;
}

/// The paper configuration with the named rules taken out of the shipped ontology (written to
/// `file` in the build directory): what the controller does is what the rules that are left say.
ControllerConfig config_without_rules(std::initializer_list<const char*> rules, const char* file) {
  std::ifstream in(fx("tasks/peg_and_ring/ontology.owx"));
  std::stringstream text;
  text << in.rdbuf();
  std::string owx = text.str();
  for (const char* rule : rules) {
    const std::size_t at = owx.find(std::string("<Literal>") + rule + "</Literal>");
    EXPECT_NE(at, std::string::npos) << rule;
    if (at == std::string::npos) continue;
    const std::size_t begin = owx.rfind("<DLSafeRule>", at), end = owx.find("</DLSafeRule>", at) + std::string("</DLSafeRule>").size();
    owx.erase(begin, end - begin);
  }
  const std::string path = std::string(SURGAUTO_BINARY_DIR) + "/" + file;
  std::ofstream(path) << owx;
  config::TaskOptions opt;
  opt.sequence = {"red", "blue", "green"};
  return config::load_controller_config(path, fx("tasks/peg_and_ring/dmps"), fx("tasks/peg_and_ring/scenes/paper.yaml"), opt);
}

bool finite(const ControllerOutput& o) {
  return all_finite(o.setpoint.position) && all_finite(o.setpoint.orientation.coeffs()) && all_finite(o.linear_velocity) &&
         all_finite(o.angular_velocity) && std::isfinite(o.gripper_width);
}

/// The scripted world: pegs and rings of the paper's board (ring index = colour order red, green,
/// blue), a robot whose TCP is where it was last sent, a gripper closing on the tube under the TCP.
struct World {
  static constexpr double kMajor = 0.03, kMinor = 0.006;
  std::array<Vec3, 4> peg_top{Vec3(0.42, 0.25, 0.08), Vec3(0.60, -0.12, 0.08), Vec3(0.62, -0.22, 0.08), Vec3(0.45, -0.25, 0.08)};
  bool yellow_peg = false;  ///< a fourth peg (yellow, peg_top[3]) is on the board and seen
  std::array<Vec3, 3> ring{Vec3(0.42, 0.12, kMinor), Vec3(0.42, -0.12, kMinor), Vec3(0.42, 0.0, kMinor)};
  int held = -1;
  Vec3 held_offset = Vec3::Zero();  ///< ring centre minus TCP while held
  double width = 0.08;
  bool closing = false;
  Pose tcp{Vec3(0.40, 0.0, 0.30), tool_down(3.141592653589793)};
  Vec3 grasp_slip = Vec3::Zero();  ///< the ring shifts in the fingers by this as they close
  bool hide_blue = false;
  bool hide_blue_under_hand = false;  ///< blue hidden while the hand is within 10 cm (in y) of the start
  bool hide_green_peg = false;
  bool frozen = false;                ///< the arm does not move (stuck): the TCP stays where it was
  double arm_speed = 0.0;             ///< > 0: the TCP follows the set-point at most this fast, m/s (a sluggish arm)
  double wrist_speed = 0.0;           ///< > 0: its orientation follows at most this fast, rad/s (a sluggish wrist)
  bool misfit_under_hand = false;     ///< a ring the hand is over is seen in part, its fit 3 cm off
  bool part_under_hand = false;       ///< a ring the hand is over is seen in part, its fit right
  bool red_candidates = false;        ///< red offered with two candidates: its near and far side
  bool red_near_blocked = false;      ///< ... the near one found unreachable by the robot-side check
  bool red_near_passes_in_part = false;  ///< ... but passed on a percept that sees red in part (a part fit's verdict)
  bool misfit_refused = false;        ///< red's candidates around a misfit (misfit_under_hand) all refused by the check
  /// Red, with the hand over it, seen in part and fitted 3 cm off in x and in y, so that one
  /// candidate of that fit lands on its near side's point (at another angle around the misfit: another
  /// pose), and the check refuses both of the misfit's candidates.
  bool misfit_aside_refused = false;
  /// Red offered with one candidate, on its side towards the robot's base (-x), the fingers'
  /// heading across x (pi/2): with the hand starting at heading -80 degrees the turn the wrist has
  /// room for is 190 degrees (through the heading of its middle), the shorter way 170.
  bool red_turned_candidate = false;
  double turned_shift = 0.0;  ///< rad added to that candidate's heading (the test turns it with motion.heading_reference)
  bool red_far_first = false;         ///< red's far side offered first, its near side second
  bool red_near_unchecked = false;    ///< red's near side left unchecked by the check (it stopped after others passed)
  bool red_slips_from_near = false;   ///< red, taken from its near side (y below its centre), slips out as the tool lifts it
  /// Red offered with two candidates the check refuses while red lies within 2 cm of where it began
  /// (no grasp reaches it there), passes once it was pushed farther; `red_never_reachable`: refused wherever.
  bool red_unreachable_here = false;
  bool red_never_reachable = false;
  Vec3 red_start = Vec3(0.42, 0.12, kMinor);
  int pushes_felt = 0;                ///< ticks the closed fingers dragged a ring
  double grasped_z = 0.0;             ///< the tool's height when it took the ring it holds
  int miss_grasps = 0;                ///< this many closings catch nothing (a missed grasp each)
  bool missing = false;               ///< the fingers now closing are one of those
  int64_t now = 0;

  static int colour_of(int i) { return i == 0 ? kColourRed : i == 1 ? kColourGreen : kColourBlue; }

  Percept percept(int32_t track_colour) const {
    Percept p;
    p.time_ns = p.scene_time_ns = now;
    for (int i = 0; i < 3; ++i) {
      PegPercept& g = p.pegs[static_cast<std::size_t>(colour_of(i))];
      g.found = !(i == 1 && hide_green_peg);
      g.colour = colour_of(i);
      g.top = peg_top[static_cast<std::size_t>(i)];
      if (!g.found) g = PegPercept{};
      if (i == 0 && yellow_peg) p.pegs[kColourYellow] = PegPercept{true, kColourYellow, peg_top[3]};
      if (i == 2 && (hide_blue || (hide_blue_under_hand && std::abs(tcp.position.y()) < 0.10))) continue;
      RingPercept& r = p.rings[static_cast<std::size_t>(colour_of(i))];
      r.found = true;
      r.colour = colour_of(i);
      r.centre = ring[static_cast<std::size_t>(i)];
      r.axis = Vec3::UnitZ();
      const Vec3 d = tcp.position - r.centre;
      if (misfit_under_hand && held != i && std::hypot(d.x(), d.y()) < 0.08 && d.z() > 0.015) {
        r.partial = true;
        r.centre.x() += 0.03;
      }
      if (part_under_hand && held != i && std::hypot(d.x(), d.y()) < 0.08 && d.z() > 0.015) r.partial = true;
      // The paper's grasp point: the point of the centre circle nearest the robot's x axis (where
      // the circle crosses it, the crossing nearer the robot).
      const Vec3 c = r.centre;
      r.grasp = std::abs(c.y()) < kMajor ? Vec3(c.x() - std::sqrt(kMajor * kMajor - c.y() * c.y()), 0.0, c.z())
                                         : Vec3(c.x(), c.y() - std::copysign(kMajor, c.y()), c.z());
      if (i == 0 && red_unreachable_here) {
        const bool moved = std::hypot(c.x() - red_start.x(), c.y() - red_start.y()) > 0.02;
        const Verdict v = moved && !red_never_reachable ? Verdict::kPassed : Verdict::kRefused;
        r.candidate_count = 2;
        r.candidates[0] = {c - Vec3(0, kMajor, 0), 3.141592653589793, v};
        r.candidates[1] = {c + Vec3(0, kMajor, 0), 0.0, v};
      }
      if (i == 0 && (red_candidates || red_turned_candidate)) {
        r.candidate_count = 2;
        r.candidates[0] = {c - Vec3(0, kMajor, 0), 3.141592653589793, make_verdict(true, !red_near_blocked || (r.partial && red_near_passes_in_part))};
        r.candidates[1] = {c + Vec3(0, kMajor, 0), 0.0, Verdict::kPassed};
        if (r.partial && misfit_refused) r.candidates[0].verdict = r.candidates[1].verdict = Verdict::kRefused;
        if (red_near_unchecked) r.candidates[0].verdict = Verdict::kUnchecked;
        if (red_far_first) std::swap(r.candidates[0], r.candidates[1]);
        if (red_turned_candidate) {
          r.candidate_count = 1;
          r.candidates[0] = {c - Vec3(kMajor, 0, 0), 1.5707963267948966 + turned_shift, Verdict::kPassed};
        }
        if (misfit_aside_refused && held != i && std::hypot(d.x(), d.y()) < 0.08 && d.z() > 0.015) {
          r.partial = true;
          r.centre = c - Vec3(kMajor, kMajor, 0);
          r.candidates[0] = {r.centre + Vec3(kMajor, 0, 0), -1.5707963267948966, Verdict::kRefused};
          r.candidates[1] = {r.centre - Vec3(kMajor, 0, 0), 1.5707963267948966, Verdict::kRefused};
        }
      }
    }
    p.tracked_colour = track_colour;
    p.tracking_valid = track_colour != kColourNone && held >= 0 && colour_of(held) == track_colour;
    return p;
  }

  RobotState state() const {
    RobotState s;
    s.time_ns = now;
    s.tcp_position = tcp.position;
    s.tcp_orientation = tcp.orientation;
    s.gripper_width = width;
    s.gripper_grasped = closing && held >= 0;
    return s;
  }

  void apply(const ControllerOutput& o, int64_t period_ns) {
    const double dt = seconds(period_ns);
    if (!frozen && (arm_speed > 0 || wrist_speed > 0)) {  // a sluggish robot: toward the set-point at its speeds
      const Vec3 d = o.setpoint.position - tcp.position;
      const double step = arm_speed > 0 ? arm_speed * dt : INFINITY;
      tcp.position += d.norm() <= step ? d : Vec3(d * (step / d.norm()));
      const double a = angle_between(tcp.orientation, o.setpoint.orientation), turn = wrist_speed * dt;
      tcp.orientation = wrist_speed > 0 && a > turn ? tcp.orientation.slerp(turn / a, o.setpoint.orientation) : o.setpoint.orientation;
    } else if (!frozen) {
      tcp = o.setpoint;  // a perfect robot: it is where it was sent
    }
    if (o.gripper_event == GripperAction::kClose) {
      closing = true;
      missing = miss_grasps > 0;
      if (missing) --miss_grasps;
    }
    if (o.gripper_event == GripperAction::kOpen) {
      closing = false;
      if (held >= 0) {  // released: drops straight down onto the table (or around its peg)
        ring[static_cast<std::size_t>(held)].z() = kMinor;
        held = -1;
      }
    }
    if (closing && held < 0) {
      width = std::max(0.0, width - 0.1 * dt);
      for (int i = 0; i < 3 && held < 0; ++i) {
        const Vec3 d = tcp.position - ring[static_cast<std::size_t>(i)];
        const double rho = std::hypot(d.x(), d.y());
        if (!missing && width <= 2 * kMinor && std::abs(rho - kMajor) < 0.004 && std::abs(d.z()) < 0.004) {
          held = i;
          grasped_z = tcp.position.z();
          held_offset = ring[static_cast<std::size_t>(i)] - tcp.position + grasp_slip;
          width = 2 * kMinor;
        }
      }
    } else if (!closing) {
      width = std::min(0.08, width + 0.1 * dt);
    }
    if (held >= 0) ring[static_cast<std::size_t>(held)] = tcp.position + held_offset;
    // Closed fingers (2 cm wide) low inside a ring's hole drag it along once they meet its tube.
    if (held < 0 && closing && width < 2 * kMinor)
      for (auto& x : ring) {
        const Vec3 d = tcp.position - x;
        const double rho = std::hypot(d.x(), d.y()), reach = kMajor - kMinor - 0.01;
        if (rho < kMajor - kMinor && d.z() < kMinor + 0.01 && rho > reach) {
          x.x() += d.x() * (1 - reach / rho);
          x.y() += d.y() * (1 - reach / rho);
          ++pushes_felt;
        }
      }
    if (red_slips_from_near && held == 0 && held_offset.y() > 0 && tcp.position.z() > grasped_z + 0.015) {
      ring[0].z() = kMinor;  // out of the fingers, back onto the table; they close on nothing
      held = -1;
    }
    now += period_ns;
  }

  bool on_peg(int i) const {
    const Vec3 d = ring[static_cast<std::size_t>(i)] - peg_top[static_cast<std::size_t>(i)];
    return held != i && std::hypot(d.x(), d.y()) < kMajor - kMinor - 0.006 && ring[static_cast<std::size_t>(i)].z() < peg_top[static_cast<std::size_t>(i)].z();
  }
};

/// Runs the controller in the scripted world; percepts every 33 ms.
struct ScriptedRun {
  Controller c;
  World w;
  ControllerOutput out;
  std::vector<ControllerOutput> outs;
  surgauto::testing::SetpointLimits limits;
  int gripper_events = 0;
  int64_t period_ns = kNsPerMs;

  explicit ScriptedRun(const ControllerConfig& cfg = paper_config()) { EXPECT_EQ(c.configure(cfg), Status::kOk) << c.config_error().field; }

  Status tick(bool first = false) {
    ControllerInput in;
    in.period_ns = first ? 0 : period_ns;
    in.robot = w.state();
    in.percept = last_percept_;
    if (w.now >= next_frame_) {
      last_percept_ = w.percept(out.track_colour);
      in.percept = last_percept_;
      next_frame_ += 33 * kNsPerMs;
    }
    const Status s = c.step(in, out);
    EXPECT_TRUE(finite(out)) << "at " << w.now;
    outs.push_back(out);
    limits.add(out.time_ns, out.setpoint);
    gripper_events += out.gripper_event != GripperAction::kNone;
    w.apply(out, period_ns);
    return s;
  }
  /// Ticks until `until` holds or the status is an error or the time runs out (simulated s).
  Status run_until(double seconds_limit, const std::function<bool()>& until = [] { return false; }) {
    Status s = Status::kOk;
    const bool first = outs.empty();
    if (first) s = tick(true);
    while (is_ok(s) && s != Status::kTaskDone && seconds(w.now) < seconds_limit && !until()) s = tick();
    return s;
  }

  void restart() {
    outs.clear();
    w.now = 0;
    next_frame_ = 0;
    last_percept_ = Percept{};
  }

 private:
  Percept last_percept_{};
  int64_t next_frame_ = 0;
};

TEST(Controller, FirstOutputIsTheMeasuredPose) {
  ScriptedRun r;
  r.w.tcp = Pose{Vec3(0.35, 0.05, 0.25), Quat(Eigen::AngleAxisd(0.4, Vec3(1, 1, 0).normalized())) * tool_down(1.0)};
  r.tick(true);
  EXPECT_EQ(r.out.time_ns, 0);
  EXPECT_EQ(r.out.setpoint.position, r.w.state().tcp_position);
  EXPECT_LT(angle_between(r.out.setpoint.orientation, r.w.state().tcp_orientation), 1e-15);
  EXPECT_EQ(r.out.linear_velocity, Vec3::Zero());
}

TEST(Controller, FullTaskThroughEveryPhaseInTheScriptedWorld) {
  ScriptedRun r;
  const Status s = r.run_until(60.0);
  EXPECT_EQ(s, Status::kTaskDone);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(r.w.on_peg(i)) << "ring " << i;
  // The phases of one transfer, in order, for the first ring.
  std::vector<MotionPhase> seen;
  for (const auto& o : r.outs)
    if (o.target_ring == 0 && (seen.empty() || seen.back() != o.phase)) seen.push_back(o.phase);
  const std::vector<MotionPhase> want = {MotionPhase::kDmp,  MotionPhase::kApproach, MotionPhase::kDescend, MotionPhase::kClose,
                                         MotionPhase::kLift, MotionPhase::kDmp,  MotionPhase::kApproach, MotionPhase::kDescend, MotionPhase::kSettle,
                                         MotionPhase::kOpen};
  ASSERT_GE(seen.size(), want.size());
  EXPECT_TRUE(std::equal(want.begin(), want.end(), seen.begin())) << "phases of ring 0 differ";
  EXPECT_EQ(r.limits.check(r.c.config().settings.limits), "");
  // The gripper is told once per command: open at the start, then close and open per ring.
  EXPECT_EQ(r.gripper_events, 1 + 2 * 3);
}


TEST(Controller, ASecondStageMovesEveryRingOnOnceAllAreSeenOnTheirFirstPegs) {
  // Two stages: every ring onto the peg of its colour, then (latched once all three were seen
  // there) each on: red (placed first) onto a fourth, yellow peg, blue onto the red peg red left,
  // green onto the blue peg blue left (the order red, blue, green: each target free when reached).
  ControllerConfig cfg = paper_config();
  cfg.settings.task.stage_count = 2;
  cfg.rules.stage_count = 2;
  const std::array<int, 3> stage2{3, 2, 0};  // ring i's peg (index into World::peg_top) in the second stage
  for (int i = 0; i < 3; ++i) {
    const int peg = stage2[static_cast<std::size_t>(i)];
    cfg.settings.task.later_peg_colour[0][static_cast<std::size_t>(i)] = peg == 3 ? kColourYellow : World::colour_of(peg);
    cfg.rules.stage_ring_peg[1][static_cast<std::size_t>(i)] = static_cast<int8_t>(peg == 3 ? 3 : cfg.rules.ring_peg[static_cast<std::size_t>(peg)]);
  }
  ScriptedRun r(cfg);
  r.w.yellow_peg = true;
  auto on = [&](int ring, int peg) {
    const Vec3 d = r.w.ring[static_cast<std::size_t>(ring)] - r.w.peg_top[static_cast<std::size_t>(peg)];
    return r.w.held != ring && std::hypot(d.x(), d.y()) < World::kMajor - World::kMinor - 0.006;
  };
  int advances = 0;
  int32_t stage = 0;
  bool all_first = false;       // every ring seen on its first peg at some tick
  bool finished_early = false;  // a finish began in the first stage
  const Status s = r.run_until(150.0, [&] {
    if (r.c.stage() != stage) {
      EXPECT_EQ(r.c.stage(), stage + 1) << "the stage only advances, one at a time";
      stage = r.c.stage();
      ++advances;
    }
    if (stage == 0 && on(0, 0) && on(1, 1) && on(2, 2)) all_first = true;
    if (stage == 0 && motion_of(cfg.rules, r.out.action) == ActionMotion::kFinish) finished_early = true;
    return false;
  });
  EXPECT_EQ(s, Status::kTaskDone) << status_name(s) << " at " << seconds(r.w.now);
  EXPECT_TRUE(all_first);
  EXPECT_FALSE(finished_early) << "all rings on their first pegs does not end a task with a later stage";
  EXPECT_EQ(advances, 1);
  EXPECT_EQ(r.c.stage(), 1);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(on(i, stage2[static_cast<std::size_t>(i)])) << "ring " << i << " on its second stage's peg";
  // In the second stage, a transfer names the second stage's peg.
  bool named = false;
  for (const auto& o : r.outs)
    if (motion_of(cfg.rules, o.action) == ActionMotion::kPlace && o.target_ring >= 0) {
      const int8_t first = cfg.rules.ring_peg[static_cast<std::size_t>(o.target_ring)];
      const int8_t second = cfg.rules.stage_ring_peg[1][static_cast<std::size_t>(o.target_ring)];
      EXPECT_TRUE(o.target_peg == first || o.target_peg == second) << "at " << o.time_ns;
      named = named || o.target_peg == second;
    }
  EXPECT_TRUE(named);
  EXPECT_EQ(r.limits.check(r.c.config().settings.limits), "");
  // Open at the start, then close and open per transfer: six transfers.
  EXPECT_GE(r.gripper_events, 1 + 2 * 6);
}
TEST(Controller, AnOffCentreRingIsCorrectedBeforeRelease) {
  ScriptedRun r;
  // The ring shifts 6 mm in the fingers as they close: at the release check it is off centre by
  // that much, and the controller corrects (at most max_corrections times).
  r.w.grasp_slip = Vec3(0.006, 0.0, 0.0);
  const Status s = r.run_until(12.0, [&] { return r.out.phase == MotionPhase::kOpen; });
  EXPECT_TRUE(is_ok(s)) << status_name(s) << " at " << seconds(r.w.now);
  int corrections = 0;
  MotionPhase last = MotionPhase::kIdle;
  for (const auto& o : r.outs) {
    if (o.phase == MotionPhase::kCorrect && last != MotionPhase::kCorrect) ++corrections;
    last = o.phase;
  }
  EXPECT_GE(corrections, 1);
  EXPECT_LE(corrections, r.c.config().settings.placement.max_corrections);
  EXPECT_EQ(r.out.phase, MotionPhase::kOpen);
}

TEST(Controller, ARingNeverSeenEndsInASafeStopWithTheReason) {
  ScriptedRun r;
  r.w.hide_blue = true;  // blue is second in the order
  const Status s = r.run_until(30.0);
  EXPECT_EQ(s, Status::kRingNotFound);
  EXPECT_EQ(r.c.awaited_ring(), 2) << "the stop names the ring it waited for";
  EXPECT_TRUE(r.w.on_peg(0)) << "the red ring is placed first";
  EXPECT_EQ(r.limits.check(r.c.config().settings.limits), "") << "the stop brakes within the limits";
  // Before it stopped, it looked from both places beside the start (the hand might have hidden
  // the ring), and no more.
  const MotionSettings& m = r.c.config().settings.motion;
  int visited = 0;
  for (const double side : {1.0, -1.0}) {
    const Vec3 p = m.start_position + Vec3(m.view_offset.x(), side * m.view_offset.y(), m.view_offset.z());
    visited += std::any_of(r.outs.begin(), r.outs.end(), [&](const ControllerOutput& o) { return (o.setpoint.position - p).norm() < 0.005; });
  }
  EXPECT_EQ(visited, 2);
}

/// How many of the two places beside the start the set-point reached (within 5 mm).
int look_places_visited(const ScriptedRun& r) {
  const MotionSettings& m = r.c.config().settings.motion;
  int visited = 0;
  for (const double side : {1.0, -1.0}) {
    const Vec3 p = m.start_position + Vec3(m.view_offset.x(), side * m.view_offset.y(), m.view_offset.z());
    visited += std::any_of(r.outs.begin(), r.outs.end(), [&](const ControllerOutput& o) { return (o.setpoint.position - p).norm() < 0.005; });
  }
  return visited;
}

TEST(Controller, TheLooksAsideAreTheOntologysMaximumAndItsRule) {
  // maxLookAttempts 1: one look, then the stop.
  ControllerConfig one = paper_config();
  one.thresholds.max_look_attempts = 1;
  ScriptedRun a(one);
  a.w.hide_blue = true;
  EXPECT_EQ(a.run_until(30.0), Status::kRingNotFound);
  EXPECT_EQ(look_places_visited(a), 1);
  // Without rule-7-look-aside the rules never choose a look: the wait ends in the stop at once.
  std::ifstream in(fx("tasks/peg_and_ring/ontology.owx"));
  std::stringstream text;
  text << in.rdbuf();
  std::string owx = text.str();
  const std::size_t at = owx.find("<Literal>rule-7-look-aside</Literal>");
  ASSERT_NE(at, std::string::npos);
  const std::size_t begin = owx.rfind("<DLSafeRule>", at), end = owx.find("</DLSafeRule>", at) + std::string("</DLSafeRule>").size();
  owx.erase(begin, end - begin);
  const std::string path = std::string(SURGAUTO_BINARY_DIR) + "/controller_no_look_rule.owx";
  std::ofstream(path) << owx;
  config::TaskOptions opt;
  opt.sequence = {"red", "blue", "green"};
  ScriptedRun b(config::load_controller_config(path, fx("tasks/peg_and_ring/dmps"), fx("tasks/peg_and_ring/scenes/paper.yaml"), opt));
  b.w.hide_blue = true;
  EXPECT_EQ(b.run_until(30.0), Status::kRingNotFound);
  EXPECT_EQ(look_places_visited(b), 0);
  ScriptedRun c;  // the shipped ontology: both places (ARingNeverSeenEndsInASafeStopWithTheReason)
  c.w.hide_blue = true;
  EXPECT_EQ(c.run_until(30.0), Status::kRingNotFound);
  EXPECT_EQ(look_places_visited(c), 2);
  EXPECT_LT(seconds(b.w.now), seconds(a.w.now));
  EXPECT_LT(seconds(a.w.now), seconds(c.w.now));
}

TEST(Controller, TheWaitForARingUnseenIsTheRulesConclusion) {
  // The shipped rules conclude AwaitsSighting for a ring not seen recently: wait, look from both
  // sides, then ring_not_found naming the ring (ARingNeverSeenEndsInASafeStopWithTheReason).
  // Without rule-2-await-ring nothing concludes the wait: no look and no ring_not_found; the task
  // stands still (Rule 2 still needs the ring seen) until the no-progress watchdog stops it.
  ScriptedRun r(config_without_rules({"rule-2-await-ring"}, "controller_no_await_ring.owx"));
  r.w.hide_blue = true;
  EXPECT_EQ(r.run_until(60.0), Status::kNoProgress);
  EXPECT_EQ(look_places_visited(r), 0);
  EXPECT_EQ(r.c.awaited_ring(), -1);
  EXPECT_TRUE(r.w.on_peg(0)) << "the red ring is placed first";
  EXPECT_TRUE(std::none_of(r.outs.begin(), r.outs.end(), [](const ControllerOutput& o) { return o.target_ring == 2; }))
      << "no grasp of the unseen blue ring began";
}

TEST(Controller, TheNextStageIsTheRulesConclusion) {
  // A task of two stages whose ontology lacks rule-8-next-stage never leaves its first: every ring
  // is placed on its first peg, no rule then ends the task (only the last stage's allRingsPlaced
  // does) and none begins the next: the no-progress stop, in stage 0
  // (ASecondStageMovesEveryRingOnOnceAllAreSeenOnTheirFirstPegs runs the same with the rule).
  ControllerConfig cfg = config_without_rules({"rule-8-next-stage"}, "controller_no_next_stage.owx");
  cfg.settings.task.stage_count = 2;
  cfg.rules.stage_count = 2;
  for (int i = 0; i < 3; ++i) {
    cfg.settings.task.later_peg_colour[0][static_cast<std::size_t>(i)] = World::colour_of((i + 1) % 3);
    cfg.rules.stage_ring_peg[1][static_cast<std::size_t>(i)] = cfg.rules.ring_peg[static_cast<std::size_t>((i + 1) % 3)];
  }
  ScriptedRun r(cfg);
  EXPECT_EQ(r.run_until(90.0), Status::kNoProgress);
  EXPECT_EQ(r.c.stage(), 0);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(r.w.on_peg(i)) << "ring " << i << " on its first peg";
}

TEST(Controller, ARingTheHandHidesIsSoughtFromTheSideAndThenPlaced) {
  ScriptedRun r;
  r.w.hide_blue_under_hand = true;  // blue is seen only while the hand is away from the board's middle
  r.w.ring[2] = Vec3(0.45, 0.0, World::kMinor);
  const Status s = r.run_until(90.0);
  EXPECT_EQ(s, Status::kTaskDone) << status_name(s) << " at " << seconds(r.w.now);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(r.w.on_peg(i)) << "ring " << i;
}

TEST(Controller, NoRingIsPickedUpWhileAPegIsUnseen) {
  ScriptedRun r;
  r.w.hide_green_peg = true;
  const Status s = r.run_until(30.0);
  EXPECT_EQ(s, Status::kPegNotFound) << status_name(s);
  EXPECT_LT(seconds(r.w.now), 15.0) << "after the looks aside, not at the time limit";
  EXPECT_TRUE(std::none_of(r.outs.begin(), r.outs.end(), [](const ControllerOutput& o) { return o.gripper == GripperAction::kClose; }))
      << "the fingers never closed";
  EXPECT_EQ(r.limits.check(r.c.config().settings.limits), "");
}

TEST(Controller, AnArmThatNeverArrivesEndsInANoProgressStop) {
  ScriptedRun r;
  r.w.frozen = true;  // the set-points go out, the arm stays where it is
  const Status s = r.run_until(60.0);
  EXPECT_EQ(s, Status::kNoProgress) << status_name(s);
  const double stall = seconds(r.c.config().settings.task.stall_timeout_ns);
  EXPECT_GT(seconds(r.w.now), stall);
  EXPECT_LT(seconds(r.w.now), stall + 2.0) << "bounded by the stall timeout";
}

TEST(Controller, AGestureWaitsForAnArmThatTrailsItsSetpoint) {
  // An arm at a fifth of the set-point's top speed: the gestures' clocks slow while it trails
  // (phase stopping on the measured pose), so it trails a gesture by at most robot_lag_stop plus
  // the set-point's braking distance, and the task still completes. Without it the set-point ran
  // 16.5 cm ahead (with: 4.2 cm).
  ScriptedRun r;
  r.w.arm_speed = 0.1;
  double worst = 0;
  const Status s = r.run_until(180.0, [&] {
    if (r.out.phase == MotionPhase::kDmp) worst = std::max(worst, (r.out.setpoint.position - r.w.tcp.position).norm());
    return false;
  });
  EXPECT_EQ(s, Status::kTaskDone) << status_name(s) << " at " << seconds(r.w.now);
  const LimitSettings& l = r.c.config().settings.limits;
  EXPECT_GT(worst, l.robot_lag_slow) << "the arm did trail";
  EXPECT_LT(worst, l.robot_lag_stop + l.max_speed * l.max_speed / (2 * l.max_acceleration)) << worst;
}

TEST(Controller, AGestureWaitsForAWristThatTrailsItsTurn) {
  // A wrist turning at a tenth of the set-point's top angular speed: the gestures' clocks slow
  // while the measured orientation trails the set-point's by more than 0.15 rad (stopping at 0.4),
  // so the tool does not arrive over the ring still turning, and the task completes. Without the
  // orientation lag in the phase stopping the wrist trailed by 1.38 rad.
  ScriptedRun r;
  r.w.wrist_speed = 0.1 * r.c.config().settings.limits.max_angular_speed;
  double worst = 0;
  const Status s = r.run_until(240.0, [&] {
    if (r.out.phase == MotionPhase::kDmp) worst = std::max(worst, angle_between(r.out.setpoint.orientation, r.w.tcp.orientation));
    return false;
  });
  EXPECT_EQ(s, Status::kTaskDone) << status_name(s) << " at " << seconds(r.w.now);
  EXPECT_GT(worst, 0.15) << "the wrist did trail";
  // Bound: the stop at 0.4 rad plus what the set-point turns while braking to a halt.
  const LimitSettings& l = r.c.config().settings.limits;
  EXPECT_LT(worst, 0.4 + l.max_angular_speed * l.max_angular_speed / (2 * l.max_angular_acceleration) + 0.05) << worst;
}

TEST(Controller, AHalfTurnOfTheFingersGoesTheWayTheWristHasRoomFor) {
  // The grasp's heading is 190 degrees from the hand's round the way through the wrist's middle
  // (the reference heading over each point: the Panda's hand closing across the line from its
  // base), 170 the other way. A quaternion DMP takes the shorter way, past the half turn from the
  // wrist's middle, where the arm's last joint runs out (a Monte Carlo episode: the arm unwound the
  // other way round and the 20 s no-progress stop came). The DMP turns 149 degrees the wrist's way
  // and the approach the rest: the heading relative to the wrist's middle stays within 120 degrees.
  ScriptedRun r;
  r.w.red_turned_candidate = true;
  constexpr double kPi = 3.141592653589793;
  const double ref_offset = r.c.config().settings.motion.heading_reference;
  // The headings below are the Panda's with the reference at pi; both turn with the reference (5 pi / 4
  // now), so that the turn is the same relative to the wrist's middle.
  r.w.turned_shift = ref_offset - kPi;
  r.w.tcp.orientation = tool_down(-80.0 * kPi / 180.0 + r.w.turned_shift);
  double worst = 0, first = 0, last = 0;
  bool seen = false, grasped = false;
  const Status s = r.run_until(240.0, [&] {
    if (r.out.target_ring == 0 && !grasped && r.out.phase != MotionPhase::kIdle) {
      const Vec3& p = r.out.setpoint.position;
      const double rel = std::remainder(finger_heading(r.out.setpoint.orientation) - std::atan2(p.y(), p.x()) - ref_offset, 2 * kPi);
      if (!seen) first = rel;
      seen = true;
      last = rel;
      worst = std::max(worst, std::abs(rel));
    }
    grasped = grasped || r.w.held == 0;
    return false;
  });
  EXPECT_EQ(s, Status::kTaskDone) << status_name(s) << " at " << seconds(r.w.now);
  ASSERT_TRUE(seen);
  EXPECT_TRUE(grasped);
  // Hand computations: start -80 - 180 (ref at bearing 0) = +100 degrees; the grasp at (0.39, 0.12),
  // bearing 17.1 degrees: 90 - 197.1 = -107.1 degrees.
  EXPECT_NEAR(first * 180 / kPi, 100.0, 1.0);
  EXPECT_NEAR(last * 180 / kPi, -107.1, 2.0);
  EXPECT_LT(worst * 180 / kPi, 120.0) << "the fingers turned past the wrist's far side";
}

TEST(Controller, ALongMoveStaysWithinTheLimitsWithoutAVelocityStop) {
  // Rings and pegs at opposite corners: the gestures are scaled to moves twice as long as their
  // demonstrations; the DMP's clock slows where the set-point (held to the limits) lags it.
  ScriptedRun r;
  r.w.ring = {Vec3(0.70, 0.30, World::kMinor), Vec3(0.70, -0.30, World::kMinor), Vec3(0.32, 0.28, World::kMinor)};
  r.w.peg_top = {Vec3(0.32, -0.28, 0.08), Vec3(0.33, 0.08, 0.08), Vec3(0.70, 0.05, 0.08)};
  const Status s = r.run_until(90.0);
  EXPECT_EQ(s, Status::kTaskDone) << status_name(s) << " at " << seconds(r.w.now);
  EXPECT_EQ(r.limits.check(r.c.config().settings.limits), "");
}


TEST(Controller, AGoalRaisedOverAPegMidGestureIsClimbedToNotJumpedTo) {
  // The red ring is pushed while the gesture is low on its way to it, so that its grasp point
  // comes within the hand's reach of the red peg: the pre-grasp is then raised over the peg's top,
  // above where the tool already is. The tool climbs there with the DMP; lifted there in one tick
  // (the floor "never below the lower end" rising under it), the set-point lagged 5 cm and the
  // task stopped with velocity_limit (a Monte Carlo episode did).
  ScriptedRun r;
  r.w.peg_top[0] = Vec3(0.42, 0.19, 0.11);  // a tall peg: the raised pre-grasp is 9.4 cm higher
  bool pushed = false;
  double lowest_before_push = 1.0;
  const Status s = r.run_until(90.0, [&] {
    const ControllerOutput& o = r.out;
    if (!pushed && o.action == kMoveAndGrasp && o.target_ring == 0 && o.phase == MotionPhase::kDmp) {
      lowest_before_push = std::min(lowest_before_push, o.setpoint.position.z());
      if (o.setpoint.position.z() < 0.075) {
        r.w.ring[0].y() += 0.01;  // grasp point 10 cm from the peg, then 9 cm: inside the hand's reach (9.6 cm)
        pushed = true;
      }
    }
    return false;
  });
  EXPECT_TRUE(pushed) << "the gesture went no lower than " << lowest_before_push;
  EXPECT_EQ(s, Status::kTaskDone) << status_name(s) << " at " << seconds(r.w.now);
  EXPECT_EQ(r.limits.check(r.c.config().settings.limits), "");
}


TEST(Controller, AMoveLeavingFromBelowATallPegItPassesClimbsStraightUpFirst) {
  // The first grasp of the red ring misses beside a tall peg: the fingers open and back up by
  // retreat_height, still below that peg's top, and the regrasp's gesture left from there, its
  // potentials bending the path around the peg but the open fingers sweeping over its top (a
  // Monte Carlo episode: a finger against the peg). Now every move that would leave from below the
  // top of a peg within the hand's reach of its path first climbs straight up to top_margin over it.
  ScriptedRun r;
  r.w.miss_grasps = 1;
  r.w.peg_top[0] = Vec3(0.42, 0.17, 0.11);  // red's peg, 8 cm from the red ring's grasp point: within the hand's reach (9.6 cm)
  const Status s = r.run_until(120.0);
  EXPECT_EQ(s, Status::kTaskDone) << status_name(s) << " at " << seconds(r.w.now);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(r.w.on_peg(i)) << "ring " << i;
  const ControllerSettings& set = r.c.config().settings;
  const double clear = 0.11 + set.obstacles.top_margin;
  int lifts = 0;
  for (std::size_t k = 1; k < r.outs.size(); ++k) {
    const ControllerOutput& o = r.outs[k];
    if (o.action != kMoveAndGrasp || o.phase != MotionPhase::kLift) continue;
    const ControllerOutput& prev = r.outs[k - 1];
    if (prev.phase != MotionPhase::kLift) ++lifts;
    // Straight up: the set-point keeps its place in the plane while it climbs.
    EXPECT_NEAR(o.setpoint.position.x(), prev.setpoint.position.x(), 1e-12) << "at " << o.time_ns;
    EXPECT_NEAR(o.setpoint.position.y(), prev.setpoint.position.y(), 1e-12) << "at " << o.time_ns;
    EXPECT_GE(o.setpoint.position.z(), prev.setpoint.position.z() - 1e-12) << "at " << o.time_ns;
    // ... up to the clearance before the gesture starts.
    if (k + 1 < r.outs.size() && r.outs[k + 1].phase != MotionPhase::kLift) {
      EXPECT_GE(o.setpoint.position.z(), clear - set.motion.arrive_tolerance) << "at " << o.time_ns;
    }
  }
  EXPECT_EQ(lifts, 1) << "one climb: before the regrasp of the red ring";
  EXPECT_EQ(r.limits.check(set.limits), "");
}
TEST(Controller, APartFitOfARingUnderTheHandMovesNoGrasp) {
  // Whenever the hand is over a ring, perception sees it in part and its fit lands 3 cm off.
  // The grasp goes where the ring was seen whole: the pre-grasp ignores the part fits, and the
  // descent goes onto the point the pre-grasp was set over (recomputed there from a part fit, the
  // fingers closed beside the tube; in the simulator, on its far side, and the ring was let go
  // 5 cm beside its peg).
  ScriptedRun r;
  r.w.misfit_under_hand = true;
  const Status s = r.run_until(90.0);
  EXPECT_EQ(s, Status::kTaskDone) << status_name(s) << " at " << seconds(r.w.now);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(r.w.on_peg(i)) << "ring " << i;
  int closes = 0;
  for (const auto& o : r.outs) closes += o.gripper_event == GripperAction::kClose;
  EXPECT_EQ(closes, 3) << "one grasp per ring, none missed";
}

TEST(Controller, APreGraspWhosePointTurnedUnreachableGoesOverToOneThatPassed) {
  // Red is offered at its near and far side, both passed by the robot-side check; once the tool
  // is on its straight approach to the near one's pre-grasp, the check finds the near one
  // unreachable (its ring moved, say, and the hand would meet a peg there). The fingers must
  // close on the far side, not go down where the check said no.
  ScriptedRun r;
  r.w.red_candidates = true;
  double close_y = 0;
  bool closed = false;
  const Status s = r.run_until(90.0, [&] {
    const ControllerOutput& o = r.out;
    if (o.action == kMoveAndGrasp && o.target_ring == 0 && o.phase == MotionPhase::kApproach) r.w.red_near_blocked = true;
    if (!closed && o.target_ring == 0 && o.gripper_event == GripperAction::kClose) {
      closed = true;
      close_y = o.setpoint.position.y();
    }
    return false;
  });
  EXPECT_EQ(s, Status::kTaskDone) << status_name(s) << " at " << seconds(r.w.now);
  EXPECT_TRUE(r.w.red_near_blocked);
  ASSERT_TRUE(closed);
  EXPECT_NEAR(close_y, 0.12 + World::kMajor, 0.003) << "closed on the far side (y 0.15), not the near one (0.09)";
  EXPECT_EQ(r.limits.check(r.c.config().settings.limits), "");
}

TEST(Controller, ARingThatSlipsOutAsItIsLiftedIsGraspedAtTheNextCandidateNextTime) {
  // Red is offered at its near and far side, both passed; taken from the near side it slips out
  // of the fingers as the place lifts it (a bad grasp that closed on the ring). The retry takes the
  // next candidate, as after a grasp that closed on nothing: the far side, and the task is done.
  // Counted as no bad grasp, every retry took the near side again until the attempts ran out
  // (Monte Carlo seed 6022141 episode 987: four slips at the lift, grasp_attempts_exhausted).
  ScriptedRun r;
  r.w.red_candidates = true;
  r.w.red_slips_from_near = true;
  std::vector<double> close_y;
  const Status s = r.run_until(120.0, [&] {
    if (r.out.target_ring == 0 && r.out.gripper_event == GripperAction::kClose) close_y.push_back(r.out.setpoint.position.y());
    return false;
  });
  EXPECT_EQ(s, Status::kTaskDone) << status_name(s) << " at " << seconds(r.w.now);
  ASSERT_EQ(close_y.size(), 2u);
  EXPECT_NEAR(close_y[0], 0.12 - World::kMajor, 0.003) << "first the near side";
  EXPECT_NEAR(close_y[1], 0.12 + World::kMajor, 0.003) << "then the far side";
  EXPECT_EQ(r.c.grasp_failures(0), 1);
  EXPECT_EQ(r.limits.check(r.c.config().settings.limits), "");
}

TEST(Controller, ARingNoGraspReachesIsPushedClearAndThenPlaced) {
  // The check refuses every grasp of red where it lies (beside something, say): the rules push it
  // (ringOutOfReach, rule-9-push-away), the closed fingers go down into its hole and drag it away
  // from the nearest thing in the way (the blue ring, 12 cm along -y: so along +y), and red is then
  // grasped where it came to rest and placed. Without the push this was the ring_out_of_reach stop.
  ScriptedRun r;
  r.w.red_unreachable_here = true;
  std::vector<MotionPhase> phases;
  int closes_while_pushing = 0;
  const Status s = r.run_until(120.0, [&] {
    const ControllerOutput& o = r.out;
    if (o.action == kPushAway && (phases.empty() || phases.back() != o.phase)) phases.push_back(o.phase);
    if (o.action == kPushAway && o.gripper_event == GripperAction::kClose) ++closes_while_pushing;
    return false;
  });
  EXPECT_EQ(s, Status::kTaskDone) << status_name(s) << " at " << seconds(r.w.now);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(r.w.on_peg(i)) << "ring " << i;
  EXPECT_EQ(r.c.push_attempts(0), 1);
  EXPECT_GT(r.w.pushes_felt, 0) << "the fingers dragged red";
  EXPECT_EQ(closes_while_pushing, 1) << "closed fingers for the push";
  const std::vector<MotionPhase> want = {MotionPhase::kDmp,  MotionPhase::kApproach, MotionPhase::kDescend,
                                         MotionPhase::kPush, MotionPhase::kRise,     MotionPhase::kHold};
  ASSERT_GE(phases.size(), want.size());
  EXPECT_TRUE(std::equal(want.begin(), want.end(), phases.begin())) << "the push's phases";
  EXPECT_EQ(r.limits.check(r.c.config().settings.limits), "");
}

TEST(Controller, ARingNoPushFreesEndsInTheStopThatNamesItAfterTheOntologysMaximum) {
  // The check refuses red wherever it lies: maxPushAttempts (2) pushes, then the stop
  // ring_out_of_reach (rule-9-out-of-reach), bounded, with the fingers open.
  ScriptedRun r;
  r.w.red_unreachable_here = r.w.red_never_reachable = true;
  const Status s = r.run_until(120.0);
  EXPECT_EQ(s, Status::kRingOutOfReach) << status_name(s) << " at " << seconds(r.w.now);
  EXPECT_EQ(r.c.push_attempts(0), r.c.config().thresholds.max_push_attempts);
  EXPECT_EQ(r.c.push_attempts(0), 2);
  EXPECT_EQ(r.out.action, kStop);
  EXPECT_EQ(r.out.target_ring, 0);
  EXPECT_EQ(r.c.grasp_attempts(0), 0) << "no grasp began on a ring no grasp reaches";
}

TEST(Controller, WithoutThePushRulesARingNoGraspReachesStopsAsBefore) {
  // The ontology decides: without rule-9-push-away the rules choose the grasp, which cannot begin.
  ScriptedRun r(config_without_rules({"rule-9-push-away"}, "no_push.owx"));
  r.w.red_unreachable_here = true;
  const Status s = r.run_until(60.0);
  EXPECT_EQ(s, Status::kRingOutOfReach) << status_name(s) << " at " << seconds(r.w.now);
  EXPECT_EQ(r.c.push_attempts(0), 0);
}

TEST(Controller, APointTurnedUnreachableIsLeftEvenWhenTheHandHidesPartOfItsRing) {
  // As above, but the ring under the hand is seen only in part (its fit right): the controller
  // waited for a whole view before leaving the point, and the hand went down where the check had
  // said no (a Monte Carlo episode: a moved ring, the palm against a peg). It must go over to the
  // far side the check passed, whatever the view.
  ScriptedRun r;
  r.w.red_candidates = true;
  r.w.part_under_hand = true;
  double close_y = 0;
  bool closed = false, partial_seen = false;
  const Status s = r.run_until(90.0, [&] {
    const ControllerOutput& o = r.out;
    if (o.action == kMoveAndGrasp && o.target_ring == 0 && o.phase == MotionPhase::kApproach) r.w.red_near_blocked = true;
    if (o.target_ring == 0 && o.phase == MotionPhase::kDescend && r.w.percept(kColourNone).rings[kColourRed].partial) partial_seen = true;
    if (!closed && o.target_ring == 0 && o.gripper_event == GripperAction::kClose) {
      closed = true;
      close_y = o.setpoint.position.y();
    }
    return false;
  });
  EXPECT_EQ(s, Status::kTaskDone) << status_name(s) << " at " << seconds(r.w.now);
  EXPECT_TRUE(partial_seen) << "the hand over the ring hid part of it";
  ASSERT_TRUE(closed);
  EXPECT_NEAR(close_y, 0.12 + World::kMajor, 0.003) << "closed on the far side (y 0.15), not the near one (0.09)";
  EXPECT_EQ(r.limits.check(r.c.config().settings.limits), "");
}

// Red moves 1.5 cm while the gesture carries the tool toward its near side; `at_new_place` then
// sets what the check says of the near point there. The hand over red sees it only in part. The
// run must end done, with the fingers closed on red's far side (y 0.15), never the near one (0.09).
void expect_moved_red_grasped_on_its_far_side(ScriptedRun& r, const std::function<void()>& at_new_place, const char* what) {
  r.w.red_candidates = true;
  r.w.part_under_hand = true;
  double close_y = 0;
  bool closed = false, moved = false;
  const Status s = r.run_until(90.0, [&] {
    const ControllerOutput& o = r.out;
    if (!moved && o.action == kMoveAndGrasp && o.target_ring == 0 && o.phase == MotionPhase::kDmp &&
        (o.setpoint.position - r.w.ring[0]).norm() > 0.15) {
      moved = true;
      r.w.ring[0].x() += 0.015;
      at_new_place();
    }
    if (!closed && o.target_ring == 0 && o.gripper_event == GripperAction::kClose) {
      closed = true;
      close_y = o.setpoint.position.y();
    }
    return false;
  });
  EXPECT_EQ(s, Status::kTaskDone) << status_name(s) << " at " << seconds(r.w.now);
  ASSERT_TRUE(moved);
  ASSERT_TRUE(closed);
  EXPECT_NEAR(close_y, 0.12 + World::kMajor, 0.003) << "closed on the far side (y 0.15), not the " << what << " near one (0.09)";
  EXPECT_EQ(r.limits.check(r.c.config().settings.limits), "");
}

TEST(Controller, ARingMovedOntoARefusedPointIsFollowedToOneThatPassed) {
  // The check of the new place refuses the near point. Followed there all the same, the hand was
  // over it when the percepts saw red only in part, one of them with the near point passed (a part
  // fit's verdict), and went down where the whole view had said no (a Monte Carlo episode: the
  // palm against a peg).
  ScriptedRun r;
  r.w.red_near_passes_in_part = true;
  expect_moved_red_grasped_on_its_far_side(r, [&] { r.w.red_near_blocked = true; }, "refused");
}

TEST(Controller, ARingMovedOntoAnUncheckedPointIsFollowedToOneThatPassed) {
  // At the new place the check leaves the near point unchecked (it stops once enough others
  // passed) and passes the far one: followed to the unchecked one, the hand, over the ring and
  // hiding part of it, went down there beside a peg (a Monte Carlo episode at seed 60221, a table
  // 7.6 cm low, 2 kHz).
  ScriptedRun r;
  expect_moved_red_grasped_on_its_far_side(r, [&] { r.w.red_near_unchecked = true; }, "unchecked");
}

TEST(Controller, APartFitWhoseCandidatesAllFailIsNoVerdictOnTheGraspTarget) {
  // Over red, the hand sees it in part, its fit 3 cm off, and the check refuses every candidate
  // around that fit (they lie where the ring is not). That says nothing about the point the
  // pre-grasp was set over: the descent goes on, and the task does not stop with red in reach (a
  // Monte Carlo episode, after the controller took a refusal at the same angle as one of it).
  ScriptedRun r;
  r.w.red_candidates = true;
  r.w.misfit_under_hand = true;
  r.w.misfit_refused = true;
  double close_y = 0;
  bool closed = false;
  const Status s = r.run_until(90.0, [&] {
    if (!closed && r.out.target_ring == 0 && r.out.gripper_event == GripperAction::kClose) {
      closed = true;
      close_y = r.out.setpoint.position.y();
    }
    return false;
  });
  EXPECT_EQ(s, Status::kTaskDone) << status_name(s) << " at " << seconds(r.w.now);
  ASSERT_TRUE(closed);
  EXPECT_NEAR(close_y, 0.12 - World::kMajor, 0.003) << "closed on the near side (y 0.09), the point chosen from the whole view";
  EXPECT_EQ(r.limits.check(r.c.config().settings.limits), "");
}

TEST(Controller, ARefusalOfAnotherPoseAtTheSamePointIsNoVerdictOnTheGraspTarget) {
  // Over red, the hand sees it in part, its fit 3 cm off in x and y; one candidate of that fit
  // lies on the very point the pre-grasp was set over, but at a right angle around the misfit: the
  // check refused another pose (the closing axis along x, not along y). The descent goes on onto
  // the near side, and the task does not stop with red in reach (a Monte Carlo episode with
  // DMPs learned from a single demonstration: ring_out_of_reach).
  ScriptedRun r;
  r.w.red_candidates = true;
  r.w.misfit_aside_refused = true;
  double close_y = 0;
  bool closed = false;
  const Status s = r.run_until(90.0, [&] {
    if (!closed && r.out.target_ring == 0 && r.out.gripper_event == GripperAction::kClose) {
      closed = true;
      close_y = r.out.setpoint.position.y();
    }
    return false;
  });
  EXPECT_EQ(s, Status::kTaskDone) << status_name(s) << " at " << seconds(r.w.now);
  ASSERT_TRUE(closed);
  EXPECT_NEAR(close_y, 0.12 - World::kMajor, 0.003) << "closed on the near side (y 0.09), the point chosen from the whole view";
  EXPECT_EQ(r.limits.check(r.c.config().settings.limits), "");
}

TEST(Controller, ACandidateBeyondTheWorkspaceEdgeIsPassedOverForOneInside) {
  // Red lies 2 cm inside the workspace's edge (y 0.35), as a missed grasp can push a ring; its
  // candidate offered first, on the far side, lies beyond the edge. The grasp takes the next one
  // instead of stopping with out_of_workspace (a Monte Carlo episode) while red is in reach.
  ScriptedRun r;
  r.w.ring[0] = Vec3(0.42, 0.33, World::kMinor);
  r.w.red_candidates = true;
  r.w.red_far_first = true;
  ASSERT_GT(0.33 + World::kMajor, r.c.config().settings.limits.workspace_max.y()) << "the far side is beyond the edge";
  double close_y = 0;
  bool closed = false;
  const Status s = r.run_until(90.0, [&] {
    if (!closed && r.out.target_ring == 0 && r.out.gripper_event == GripperAction::kClose) {
      closed = true;
      close_y = r.out.setpoint.position.y();
    }
    return false;
  });
  EXPECT_EQ(s, Status::kTaskDone) << status_name(s) << " at " << seconds(r.w.now);
  ASSERT_TRUE(closed);
  EXPECT_NEAR(close_y, 0.33 - World::kMajor, 0.003) << "closed on the near side, inside the workspace";
  EXPECT_EQ(r.limits.check(r.c.config().settings.limits), "");
}

TEST(Controller, NanRobotStateBrakesAndStaysLatched) {
  ScriptedRun r;
  r.run_until(1.0);
  ASSERT_TRUE(is_ok(r.out.status)) << status_name(r.out.status);
  ASSERT_GT(r.out.linear_velocity.norm(), 0.01) << "moving when the fault comes";
  const GripperAction gripper = r.out.gripper;
  r.w.tcp.position.x() = std::nan("");
  EXPECT_EQ(r.tick(), Status::kInvalidInput);
  r.w.tcp = r.out.setpoint;
  for (int k = 0; k < 500; ++k) {
    EXPECT_EQ(r.tick(), Status::kInvalidInput) << "latched until reset";
    EXPECT_EQ(r.out.gripper_event, GripperAction::kNone) << "opens nothing, closes nothing";
    EXPECT_EQ(r.out.gripper, gripper);
  }
  EXPECT_EQ(r.out.linear_velocity.norm(), 0.0) << "braked to rest";
  EXPECT_EQ(r.limits.check(r.c.config().settings.limits), "");
  r.c.reset();
  r.restart();  // the controller's clock starts again at 0, and so do the percepts' stamps
  EXPECT_TRUE(is_ok(r.tick(true))) << status_name(r.out.status);
}

TEST(Controller, PerceptFromTheFutureOrWithNanIsInvalid) {
  ScriptedRun a;
  a.tick(true);
  ControllerInput in;
  in.period_ns = kNsPerMs;
  in.robot = a.w.state();
  in.percept = a.w.percept(kColourNone);
  in.percept.time_ns = 500 * kNsPerMs;  // the controller's clock is at 1 ms
  in.percept.scene_time_ns = in.percept.time_ns;
  EXPECT_EQ(a.c.step(in, a.out), Status::kInvalidInput);
  EXPECT_TRUE(finite(a.out));
  ScriptedRun b;
  b.tick(true);
  in.percept = b.w.percept(kColourNone);
  in.percept.time_ns = in.percept.scene_time_ns = kNsPerMs;
  in.percept.rings[0].grasp.y() = std::nan("");
  EXPECT_EQ(b.c.step(in, b.out), Status::kInvalidInput);
  EXPECT_TRUE(finite(b.out));
}

TEST(Controller, StalePerceptHoldsThenResumes) {
  Controller c;
  ASSERT_EQ(c.configure(paper_config()), Status::kOk);
  World w;
  ControllerInput in;
  in.robot = w.state();
  in.percept = w.percept(kColourNone);
  ControllerOutput out;
  in.period_ns = 0;
  ASSERT_TRUE(is_ok(c.step(in, out)));
  in.period_ns = kNsPerMs;
  for (int t = 1; t <= 300; ++t) ASSERT_TRUE(is_ok(c.step(in, out))) << t;
  EXPECT_EQ(c.step(in, out), Status::kStalePercept);  // 301 ms old
  EXPECT_TRUE(finite(out));
  in.percept.time_ns = in.percept.scene_time_ns = c.time_ns();
  EXPECT_TRUE(is_ok(c.step(in, out))) << status_name(out.status);
}

TEST(Controller, TicksWithABadPeriodStopTheMotion) {
  for (const int64_t bad : {int64_t{-1}, 21 * kNsPerMs}) {
    ScriptedRun r;
    r.run_until(0.5);
    r.period_ns = bad;
    EXPECT_EQ(r.tick(), Status::kInvalidInput) << bad;
  }
  // A missed cycle or two (2-3 ms) is a normal tick that advances the clock by what it says.
  ScriptedRun r;
  r.run_until(0.2);
  const int64_t before = r.c.time_ns();
  r.period_ns = 3 * kNsPerMs;
  EXPECT_TRUE(is_ok(r.tick()));
  EXPECT_EQ(r.c.time_ns(), before + 3 * kNsPerMs);
}

TEST(Controller, AGoalOutsideTheWorkspaceStopsWithTheReasonAndTheSetpointStaysInside) {
  ControllerConfig cfg = paper_config();
  cfg.settings.limits.workspace_max.y() = 0.05;  // the red ring's grasp point (y = 0.09) is outside
  cfg.settings.motion.view_offset = Vec3::Zero();  // its places to look from would be outside too
  ScriptedRun r(cfg);
  const Status s = r.run_until(5.0);
  EXPECT_EQ(s, Status::kOutOfWorkspace);
  for (const auto& o : r.outs) EXPECT_LE(o.setpoint.position.y(), 0.05 + cfg.settings.limits.setpoint_margin);
}

TEST(Controller, TwoControllersSideBySideAndAfterResetGiveTheSameBits) {
  ScriptedRun a, b;
  a.run_until(8.0);
  b.run_until(8.0);
  ASSERT_EQ(a.outs.size(), b.outs.size());
  for (std::size_t i = 0; i < a.outs.size(); ++i) {
    ASSERT_EQ(a.outs[i].setpoint.position, b.outs[i].setpoint.position) << i;
    ASSERT_EQ(a.outs[i].setpoint.orientation.coeffs(), b.outs[i].setpoint.orientation.coeffs()) << i;
    ASSERT_EQ(a.outs[i].status, b.outs[i].status) << i;
  }
}

TEST(Controller, ConfigurationErrorsNameTheSetting) {
  Controller c;
  ControllerConfig cfg = paper_config();
  cfg.settings.control_period_ns = 100000;  // 10 kHz
  EXPECT_EQ(c.configure(cfg), Status::kInvalidInput);
  EXPECT_STREQ(c.config_error().field, "control_period_ns");
  cfg = paper_config();
  cfg.settings.limits.max_jerk = -1;
  EXPECT_EQ(c.configure(cfg), Status::kInvalidInput);
  EXPECT_STREQ(c.config_error().field, "limits.max_jerk");
  cfg = paper_config();
  cfg.settings.task.sequence = {0, 0, 1, 3};
  EXPECT_EQ(c.configure(cfg), Status::kInvalidInput);
  EXPECT_STREQ(c.config_error().field, "task.sequence");
  cfg = paper_config();
  cfg.settings.task.ring_count = 2;
  cfg.settings.task.sequence = {0, 1, 2, 3};
  EXPECT_EQ(c.configure(cfg), Status::kFactsOutOfTable);
  EXPECT_STREQ(c.config_error().field, "rules");
  ControllerOutput out;
  EXPECT_EQ(c.step(ControllerInput{}, out), Status::kNotConfigured);
  EXPECT_TRUE(finite(out));
}

}  // namespace

TEST(WorldModel, ARingOnItsPegIsJudgedOffItOnlyOnTwoAgreeingCleanPercepts) {
  const ControllerConfig cfg = paper_config();
  const ControllerSettings& s = cfg.settings;
  const RuleTable& rules = cfg.rules;
  World world;
  world.ring[0] = Vec3(world.peg_top[0].x() + 0.004, world.peg_top[0].y(), World::kMinor);  // threaded, a little off the axis
  auto at = [&](int64_t ms, int64_t scene_ms, const Vec3& shift, uint32_t missing) {
    Percept p = world.percept(kColourNone);
    p.time_ns = ms * kNsPerMs;
    p.scene_time_ns = scene_ms * kNsPerMs;
    p.rings[kColourRed].centre += shift;
    p.missing = missing;
    p.rings[kColourRed].partial = (missing & kPerceptRingPartial) != 0u;
    return p;
  };
  const Vec3 off(0.05, 0.0, 0.0);  // beside its peg
  // A clean full percept of the ring, shifted from its place on the peg, taken and ingested at ms.
  auto seen = [&](WorldModel& w, int64_t ms, const Vec3& shift) { w.ingest(at(ms, ms, shift, 0), ms * kNsPerMs, -1); };
  {
    WorldModel w;
    w.configure(s, rules);
    ASSERT_EQ(w.ingest(at(100, 100, Vec3::Zero(), 0), 100 * kNsPerMs, -1), Status::kOk);
    EXPECT_TRUE(w.ring_on_peg(0));
    w.ingest(at(200, 200, off, kPerceptRingPartial), 200 * kNsPerMs, -1);
    EXPECT_TRUE(w.ring_on_peg(0)) << "a ring seen in part does not leave its peg";
    w.ingest(at(300, 300, off, 0), 300 * kNsPerMs, -1);
    EXPECT_TRUE(w.ring_on_peg(0)) << "nor on one clean percept";
    w.ingest(at(333, 300, off, 0), 333 * kNsPerMs, -1);
    EXPECT_TRUE(w.ring_on_peg(0)) << "nor on the same frame's data again (a tracking frame)";
    w.ingest(at(400, 400, off + Vec3(0.002, 0, 0), 0), 400 * kNsPerMs, -1);
    EXPECT_FALSE(w.ring_on_peg(0)) << "two clean full percepts that agree take it off";
    EXPECT_NEAR(w.ring_centre(0).x(), world.ring[0].x() + 0.052, 1e-12);
  }
  {
    WorldModel w;
    w.configure(s, rules);
    seen(w, 100, Vec3::Zero());
    seen(w, 200, off);
    seen(w, 300, off + Vec3(0.0, 0.02, 0.0));
    EXPECT_TRUE(w.ring_on_peg(0)) << "two that disagree do not";
    seen(w, 400, Vec3::Zero());
    EXPECT_TRUE(w.ring_on_peg(0));
    EXPECT_NEAR(w.ring_centre(0).x(), world.ring[0].x(), 1e-12) << "seen on it again";
  }
  {
    // A ring still moving (riding an opening finger at 2.2 cm/s: 4.5 mm between full percepts) is
    // not at rest: not judged off its peg until two percepts find it still.
    WorldModel w;
    w.configure(s, rules);
    seen(w, 100, Vec3::Zero());
    seen(w, 300, off);
    seen(w, 500, off + Vec3(0.0, 0.0045, 0.0));
    EXPECT_TRUE(w.ring_on_peg(0)) << "moving";
    seen(w, 700, off + Vec3(0.0, 0.009, 0.0));
    EXPECT_TRUE(w.ring_on_peg(0)) << "still moving";
    seen(w, 900, off + Vec3(0.0, 0.0105, 0.0));
    EXPECT_FALSE(w.ring_on_peg(0)) << "come to rest (1.5 mm: within two fits' agreement) beside its peg";
  }
}
