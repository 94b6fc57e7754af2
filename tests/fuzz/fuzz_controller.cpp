// Fuzz target: arbitrary byte strings become tick sequences fed to core::Controller::step,
// configured from the shipped fixtures (paper board, ontology, DMPs). A plant follows the
// set-point and a board of three rings and pegs is seen by a camera; the bytes decide, tick by
// tick, the period (nominal, zero, a jump, backwards, absurd), bursts of NaN / Inf / huge values
// or a non-unit quaternion in the measured state, a frozen arm, and the percept: a new frame of a
// given age (negative: from the future), a clock that jumps back, rings and pegs appearing and
// vanishing, and garbage in any field. Each tick checks:
//   - every number of the output is finite and the status is a documented code;
//   - the clock never runs backwards; the set-point never moves faster than limits.max_speed
//     (or limits.max_angular_speed), and not at all on a tick of zero elapsed time;
//   - a safe stop (any error status but a stale percept) stays latched: every later tick has the
//     same status, and a hold never sends a gripper command;
//   - step() allocates nothing (AllocGuard in a plain build, the sanitizer's malloc hook under
//     AddressSanitizer);
// and, for one input in 8, the whole sequence replayed after reset() gives the same outputs bit
// for bit. At most kMaxTicks (256) ticks per input.
//   Per tick: op byte, then what it asks for (bytes past the end read as 0); see tick().
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <vector>

#include "setpoint_limits.hpp"
#include "surgauto/config/controller_files.hpp"
#include "surgauto/core/controller.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define SURGAUTO_FUZZ_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SURGAUTO_FUZZ_ASAN 1
#endif
#endif

#ifdef SURGAUTO_FUZZ_ASAN
#include <sanitizer/allocator_interface.h>
#else
#include "alloc_guard.hpp"
#endif

using namespace surgauto;
using namespace surgauto::core;

namespace {

#ifdef SURGAUTO_FUZZ_ASAN
thread_local bool g_counting = false;
thread_local int64_t g_mallocs = 0;
void on_malloc(const volatile void*, size_t) {
  if (g_counting) ++g_mallocs;
}
void on_free(const volatile void*) {}
struct StepAllocations {
  StepAllocations() {
    g_mallocs = 0;
    g_counting = true;
  }
  ~StepAllocations() { g_counting = false; }
  int64_t allocations() const { return g_mallocs; }
};
#else
using StepAllocations = surgauto::testing::AllocGuard;
#endif

[[noreturn]] void violated(const char* what, int tick, const ControllerOutput& o) {
  std::fprintf(stderr, "fuzz_controller: invariant violated at tick %d (time %lld ns, status %s): %s\n", tick,
               static_cast<long long>(o.time_ns), status_name(o.status), what);
  std::abort();
}

struct Bytes {
  const uint8_t* d;
  size_t n;
  size_t at = 0;
  uint8_t u8() { return at < n ? d[at++] : 0; }
  uint16_t u16() { return static_cast<uint16_t>(u8() | (u8() << 8)); }
  bool done() const { return at >= n; }
};

const ControllerConfig& paper_config() {
  static const ControllerConfig c = [] {
    config::TaskOptions opt;
    opt.sequence = {"red", "blue", "green"};
    return config::load_controller_config(SURGAUTO_FIXTURES_DIR "/tasks/peg_and_ring/ontology.owx",
                                          SURGAUTO_FIXTURES_DIR "/tasks/peg_and_ring/dmps",
                                          SURGAUTO_FIXTURES_DIR "/tasks/peg_and_ring/scenes/paper.yaml", opt);
  }();
  return c;
}

Controller& controller() {
  static Controller* c = [] {
    auto* k = new Controller;
    if (k->configure(paper_config()) != Status::kOk) {
      std::fprintf(stderr, "fuzz_controller: the paper configuration is refused: %s\n", k->config_error().field);
      std::abort();
    }
    return k;
  }();
  return *c;
}

/// A value that breaks things: NaN, +-Inf, huge, tiny, or a plain offset.
double nasty(uint8_t sel, double base) {
  switch (sel % 8) {
    case 0: return std::numeric_limits<double>::quiet_NaN();
    case 1: return std::numeric_limits<double>::infinity();
    case 2: return -std::numeric_limits<double>::infinity();
    case 3: return 1e300;
    case 4: return -1e300;
    case 5: return std::numeric_limits<double>::denorm_min();
    case 6: return base * 1e6;
    default: return base + (static_cast<int>(sel) - 128) * 1e-3;
  }
}

bool finite(const ControllerOutput& o) {
  return all_finite(o.setpoint.position) && all_finite(o.setpoint.orientation.coeffs()) && all_finite(o.linear_velocity) &&
         all_finite(o.angular_velocity) && std::isfinite(o.gripper_width);
}

bool documented(Status s) {
  const int32_t v = static_cast<int32_t>(s);
  return (v >= 0 && v <= 4) || v == 20 || (v <= -1 && v >= -16) || (v <= -20 && v >= -22);
}

bool same(const ControllerOutput& a, const ControllerOutput& b) {
  auto eq = [](const auto& x, const auto& y) { return std::memcmp(x.data(), y.data(), sizeof(double) * static_cast<size_t>(x.size())) == 0; };
  return a.time_ns == b.time_ns && a.status == b.status && a.action == b.action && a.target_ring == b.target_ring &&
         a.target_peg == b.target_peg && a.phase == b.phase && eq(a.setpoint.position, b.setpoint.position) &&
         eq(a.setpoint.orientation.coeffs(), b.setpoint.orientation.coeffs()) && eq(a.linear_velocity, b.linear_velocity) &&
         eq(a.angular_velocity, b.angular_velocity) && a.gripper == b.gripper && a.gripper_event == b.gripper_event &&
         std::memcmp(&a.gripper_width, &b.gripper_width, sizeof(double)) == 0 && a.track_colour == b.track_colour &&
         a.decided_by == b.decided_by && a.fired_count == b.fired_count && a.fired == b.fired && a.clamped_mask == b.clamped_mask;
}

/// The simulated world: the paper's rings and pegs, an arm that is where it was sent.
struct World {
  static constexpr double kMajor = 0.03, kMinor = 0.006;
  Vec3 peg_top[3] = {Vec3(0.42, 0.25, 0.08), Vec3(0.60, -0.12, 0.08), Vec3(0.62, -0.22, 0.08)};
  Vec3 ring[3] = {Vec3(0.42, 0.12, kMinor), Vec3(0.42, -0.12, kMinor), Vec3(0.42, 0.0, kMinor)};
  Pose tcp{Vec3(0.40, 0.0, 0.30), tool_down(3.141592653589793)};
  double width = 0.08;
  bool closing = false;

  Percept percept(int64_t time_ns, uint8_t rings_shown, uint8_t pegs_shown, int32_t track) const {
    Percept p;
    p.time_ns = p.scene_time_ns = time_ns;
    const int32_t colour[3] = {kColourRed, kColourGreen, kColourBlue};
    for (int i = 0; i < 3; ++i) {
      const auto c = static_cast<std::size_t>(colour[i]);
      if (pegs_shown & (1u << i)) p.pegs[c] = PegPercept{true, colour[i], peg_top[i]};
      if (!(rings_shown & (1u << i))) continue;
      RingPercept& r = p.rings[c];
      r.found = true;
      r.colour = colour[i];
      r.centre = ring[i];
      r.axis = Vec3::UnitZ();
      r.grasp = ring[i] - Vec3(kMajor, 0, 0);
      r.points = 300;
      r.fit_rms = 0.001;
    }
    if (rings_shown != 7) p.missing |= kPerceptRingMissing;
    if (pegs_shown != 7) p.missing |= kPerceptPegMissing;
    p.tracked_colour = track;
    p.tracking_valid = track != kColourNone && closing && width < 0.02;
    return p;
  }
};

/// Garbage in one field of a percept.
void spoil(Percept& p, Bytes& b) {
  const uint8_t what = b.u8(), sel = b.u8();
  const auto slot = static_cast<std::size_t>(b.u8() % kMaxRings);
  RingPercept& r = p.rings[slot];
  PegPercept& g = p.pegs[slot % kMaxPegs];
  switch (what % 14) {
    case 0: r.centre[sel % 3] = nasty(sel, r.centre[sel % 3]); break;
    case 1: r.axis[sel % 3] = nasty(sel, r.axis[sel % 3]); break;
    case 2: r.grasp[sel % 3] = nasty(sel, r.grasp[sel % 3]); break;
    case 3: r.candidate_count = static_cast<int32_t>(static_cast<int8_t>(sel)); break;
    case 4: {
      GraspCandidate& c = r.candidates[sel % kMaxGraspCandidates];
      c.point[sel % 3] = nasty(b.u8(), c.point[sel % 3]);
      c.heading = nasty(b.u8(), c.heading);
      c.verdict = make_verdict((sel & 1) != 0, (sel & 2) != 0);
      break;
    }
    case 5: r.colour = static_cast<int32_t>(static_cast<int8_t>(sel)); break;
    case 6: r.found = !r.found; break;
    case 7: g.top[sel % 3] = nasty(sel, g.top[sel % 3]); break;
    case 8: g.colour = static_cast<int32_t>(static_cast<int8_t>(sel)); g.found = true; break;
    case 9: p.tracking_distance_px = nasty(sel, 1.0); break;
    case 10: p.tracked_colour = static_cast<int32_t>(static_cast<int8_t>(sel)); p.tracking_valid = sel & 1; break;
    case 11: p.missing = static_cast<uint32_t>(sel) << (b.u8() % 24); break;
    case 12: r.fit_rms = nasty(sel, r.fit_rms); r.points = static_cast<int32_t>(static_cast<int8_t>(b.u8())) * 1000; r.partial = sel & 1; break;
    default: p.scene_time_ns = p.time_ns - static_cast<int64_t>(static_cast<int8_t>(sel)) * 10 * kNsPerMs; break;
  }
}

constexpr int kMaxTicks = 256;  // 0.26 s at 1 kHz (longer with the periods the bytes choose): a longer sequence costs throughput

struct Run {
  std::vector<ControllerOutput> outs;
  int steps = 0;
};

/// One pass over the bytes; with `check`, the invariants are checked every tick.
void run(const uint8_t* data, size_t size, Run& result, bool check) {
  Controller& c = controller();
  const LimitSettings& lim = paper_config().settings.limits;
  c.reset();
  World w;
  Bytes b{data, size};
  ControllerInput in;
  ControllerOutput out, prev;
  in.percept = Percept{};
  surgauto::testing::SetpointLimits limits;
  bool started = false, have_prev = false;
  Status latched = Status::kOk;
  int64_t next_frame = 0;
  for (int tick = 0; !b.done() && tick < kMaxTicks; ++tick) {
    const uint8_t op = b.u8();
    // The period.
    switch (op & 7) {
      case 4: in.period_ns = 0; break;
      case 5: in.period_ns = static_cast<int64_t>(b.u16()) * 1000; break;  // 0 .. 65 ms
      case 6: in.period_ns = -static_cast<int64_t>(b.u16()) - 1; break;
      case 7: {
        const uint8_t s = b.u8();
        in.period_ns = s & 1 ? std::numeric_limits<int64_t>::max() : s & 2 ? std::numeric_limits<int64_t>::min()
                                                                            : static_cast<int64_t>(s) * 100 * kNsPerMs;
        break;
      }
      default: in.period_ns = paper_config().settings.control_period_ns; break;
    }
    // The measured state: where the arm is, unless the bytes spoil it.
    RobotState& r = in.robot;
    r.tcp_position = w.tcp.position;
    r.tcp_orientation = w.tcp.orientation;
    r.gripper_width = w.width;
    r.gripper_grasped = w.closing && w.width < 0.02;
    if (op & 8) {
      const uint8_t what = b.u8(), sel = b.u8();
      switch (what % 6) {
        case 0: r.tcp_position[sel % 3] = nasty(sel, r.tcp_position[sel % 3]); break;
        case 1: r.tcp_orientation.coeffs()[sel % 4] = nasty(sel, r.tcp_orientation.coeffs()[sel % 4]); break;
        case 2: r.tcp_orientation.coeffs() *= 1.0 + (static_cast<int>(sel) - 128) * 1e-5; break;  // slightly or clearly not unit
        case 3: r.gripper_width = nasty(sel, r.gripper_width); break;
        case 4: r.gripper_grasped = !r.gripper_grasped; break;
        default: r.tcp_position += Vec3(sel & 1 ? 0.05 : -0.05, sel & 2 ? 0.05 : -0.05, sel & 4 ? 0.05 : -0.05); break;
      }
    }
    const int64_t now = c.time_ns();  // the clock before this tick (percepts are stamped on it)
    // The percept: a new frame every 33 ms of the controller's clock, or when the bytes say so.
    if ((op & 16) || now >= next_frame) {
      uint8_t rings = 7, pegs = 7;
      int64_t age = 0;
      if (op & 16) {
        const uint8_t s = b.u8();
        rings = s & 7;
        pegs = (s >> 3) & 7;
        age = static_cast<int64_t>(static_cast<int8_t>(b.u8())) * 5 * kNsPerMs;  // negative: from the future
        if (s & 64) age = static_cast<int64_t>(b.u16()) * kNsPerMs;             // the clock jumps back
      }
      in.percept = w.percept(now - age, rings, pegs, out.track_colour);
      if (op & 32) spoil(in.percept, b);
      next_frame = now + 33 * kNsPerMs;
    }
    int64_t allocations = 0;
    {
      StepAllocations guard;
      c.step(in, out);
      allocations = guard.allocations();
    }
    ++result.steps;
    if (!check) {
      result.outs.push_back(out);
    } else {
      result.outs.push_back(out);
      if (allocations != 0) violated("step() allocated", tick, out);
      if (!finite(out)) violated("an output that is not finite", tick, out);
      if (!documented(out.status)) violated("an undocumented status", tick, out);
      if (have_prev && out.time_ns < prev.time_ns) violated("the clock ran backwards", tick, out);
      // The set-point moves within its speed limits from the first tick the arm's state is valid.
      if (!started && out.status != Status::kInvalidInput) started = true;
      if (started) {
        if (have_prev && out.time_ns == prev.time_ns && prev.status != Status::kInvalidInput &&
            (out.setpoint.position - prev.setpoint.position).norm() > 1e-12)
          violated("the set-point moved on a tick of zero elapsed time", tick, out);
        limits.add(out.time_ns, out.setpoint);
        if (limits.speed > lim.max_speed * (1 + 1e-6) + 1e-9) violated("the set-point moved faster than limits.max_speed", tick, out);
        if (limits.angular_speed > lim.max_angular_speed * (1 + 1e-6) + 1e-9)
          violated("the set-point turned faster than limits.max_angular_speed", tick, out);
      }
      // A safe stop stays.
      if (latched != Status::kOk && out.status != latched) violated("a latched stop was left", tick, out);
      if (latched == Status::kOk && !is_ok(out.status) && out.status != Status::kStalePercept) latched = out.status;
      if (!is_ok(out.status) && out.gripper_event != GripperAction::kNone) violated("a hold sent a gripper command", tick, out);
    }
    prev = out;
    have_prev = true;
    // The plant.
    if (!(op & 128)) w.tcp = out.setpoint;  // op & 128: the arm is stuck this tick
    const double dt = in.period_ns > 0 && in.period_ns < 100 * kNsPerMs ? seconds(in.period_ns) : 0.0;
    if (out.gripper_event == GripperAction::kClose) w.closing = true;
    if (out.gripper_event == GripperAction::kOpen) w.closing = false;
    w.width = w.closing ? std::max(2 * World::kMinor, w.width - 0.1 * dt) : std::min(0.08, w.width + 0.1 * dt);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
#ifdef SURGAUTO_FUZZ_ASAN
  static const bool hooked = [] {
    __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free);
    return true;
  }();
  (void)hooked;
#else
  if (!surgauto::testing::AllocGuard::active()) {
    std::fprintf(stderr, "fuzz_controller: the allocation guard is inactive in this build\n");
    std::abort();
  }
#endif
  static Run first, second;
  first.outs.clear();
  second.outs.clear();
  first.outs.reserve(kMaxTicks);
  second.outs.reserve(kMaxTicks);
  run(data, size, first, true);
  // The replay after reset() for one input in 8 (chosen by its size, so a rerun checks the same).
  if (size % 8 != 0) return 0;
  run(data, size, second, false);
  for (std::size_t i = 0; i < first.outs.size(); ++i)
    if (!same(first.outs[i], second.outs[i])) violated("the same ticks after reset() gave different outputs", static_cast<int>(i), second.outs[i]);
  return 0;
}
