// Why a closed-loop run stopped (stop_reason.hpp). The texts are in reports and Monte Carlo
// summaries: change one only on purpose.
#include "stop_reason.hpp"

#include <cmath>

#include "surgauto/io/number_format.hpp"

namespace surgauto::harness {

std::string at_time(int64_t ns) { return io::format_double(core::seconds(ns)); }

StopFacts stop_facts(const core::ControllerSettings& settings, const scene::Board& board, const core::Controller& controller,
                     const core::ControllerOutput& out, const core::Percept& percept, int64_t t, const std::string& action) {
  const core::TaskSettings& task = settings.task;
  StopFacts f;
  f.time_ns = t;
  f.action = action;
  f.unseen_wait_ns = settings.perception.ring_not_found_ns;
  f.stall_timeout_ns = task.stall_timeout_ns;
  f.max_reaims = settings.motion.max_reaims;
  const bool awaited = out.status == core::Status::kRingNotFound || out.status == core::Status::kPegNotFound ||
                       out.status == core::Status::kRingOutOfReach;
  const int named = awaited && controller.awaited_ring() >= 0 ? controller.awaited_ring() : out.target_ring;
  const int rc = named >= 0 ? task.ring_colour[static_cast<std::size_t>(named)] : -1;
  if (named >= 0) f.ring = std::string(scene::colour_name(static_cast<scene::Colour>(rc))) + " ring";
  if (named >= 0) f.attempts = controller.grasp_attempts(named);
  for (int a = 0; a < controller.config().rules.action_count; ++a)
    f.can_push = f.can_push || controller.config().rules.actions[static_cast<std::size_t>(a)].motion == core::ActionMotion::kPush;
  if (named >= 0) f.pushes = controller.push_attempts(named);
  f.max_pushes = controller.config().thresholds.max_push_attempts;
  // Where the ring lies: around another ring's peg (the hand, closing across the tube, would meet
  // it), or beside one (within the 8 cm the wide distribution keeps between rings and pegs).
  constexpr double kBesidePeg = 0.08;
  const core::RingPercept* rp = rc >= 0 && rc < core::kMaxRings ? &percept.rings[static_cast<std::size_t>(rc)] : nullptr;
  if (rp && rp->found) f.tilt_deg = std::acos(std::fmin(1.0, std::abs(rp->axis.normalized().z()))) * 180.0 / 3.141592653589793;
  for (int i = 0; i < task.ring_count && rp && rp->found && controller.pegs_calibrated(); ++i) {
    const core::Vec3 d = rp->centre - controller.peg_top(i);
    const double off = std::hypot(d.x(), d.y());
    if (i != named && peg_through_hole(rp->centre, rp->axis, controller.peg_top(i), task.ring_major_radius[static_cast<std::size_t>(named)])) {
      f.near = StopFacts::NearPeg::kAround;
      f.near_peg = scene::peg_label(board, task.peg_colour_in(controller.stage(), i));
    } else if (f.near == StopFacts::NearPeg::kNone && off < kBesidePeg) {
      f.near = StopFacts::NearPeg::kBeside;
      f.near_peg = scene::peg_label(board, task.peg_colour_in(controller.stage(), i));
    }
  }
  // Tangled with another ring: the centre circles cross, the centres at about one height.
  for (int i = 0; i < task.ring_count && rp && rp->found && f.tangled_ring.empty(); ++i) {
    const int oc = task.ring_colour[static_cast<std::size_t>(i)];
    if (i == named || oc < 0 || oc >= core::kMaxRings) continue;
    const core::RingPercept& o = percept.rings[static_cast<std::size_t>(oc)];
    if (!o.found) continue;
    const core::Vec3 d = rp->centre - o.centre;
    const double a = task.ring_major_radius[static_cast<std::size_t>(named)], b = task.ring_major_radius[static_cast<std::size_t>(i)];
    const double plan = std::hypot(d.x(), d.y());
    if (plan < a + b && plan > std::abs(a - b) && std::abs(d.z()) <= 0.5 * task.ring_minor_radius)
      f.tangled_ring = std::string(scene::colour_name(static_cast<scene::Colour>(oc))) + " ring";
  }
  // Near no peg: over another ring found (a ring dropped onto it).
  for (int i = 0; i < task.ring_count && rp && rp->found && f.near == StopFacts::NearPeg::kNone && f.over_ring.empty(); ++i) {
    const int oc = task.ring_colour[static_cast<std::size_t>(i)];
    if (i == named || oc < 0 || oc >= core::kMaxRings) continue;
    const core::RingPercept& o = percept.rings[static_cast<std::size_t>(oc)];
    if (!o.found) continue;
    const core::Vec3 d = rp->centre - o.centre;
    if (std::hypot(d.x(), d.y()) >= task.ring_major_radius[static_cast<std::size_t>(named)] + task.ring_major_radius[static_cast<std::size_t>(i)])
      continue;
    f.over_ring = std::string(scene::colour_name(static_cast<scene::Colour>(oc))) + " ring";
    f.on_top = d.z() >= 0;
  }
  // Perception leaves out a ring or peg the image border cuts (its fit would be off), and the
  // looks aside move the hand, not the camera.
  f.object_at_edge = (percept.missing & core::kPerceptObjectAtImageEdge) != 0u;
  for (int st = 0; st < task.stage_count && f.missing_peg.empty(); ++st)
    for (int i = 0; i < task.ring_count && f.missing_peg.empty(); ++i) {
      const int c = task.peg_colour_in(st, i);
      if (c >= 0 && c < static_cast<int>(percept.pegs.size()) && !percept.pegs[static_cast<std::size_t>(c)].found)
        f.missing_peg = scene::peg_label(board, c);
    }
  return f;
}

bool peg_through_hole(const core::Vec3& centre, const core::Vec3& axis, const core::Vec3& peg, double major) {
  const double dx = peg.x() - centre.x(), dy = peg.y() - centre.y();
  const core::Vec3 n = axis.normalized();
  if (!(std::abs(n.z()) > 0.1)) return false;  // on edge: the vertical axis runs along its plane
  const double dz = -(n.x() * dx + n.y() * dy) / n.z();  // where the peg's axis meets the ring's plane
  return std::sqrt(dx * dx + dy * dy + dz * dz) < major;
}

std::string stop_reason(core::Status status, const StopFacts& f) {
  const std::string at = ", at t = " + at_time(f.time_ns) + " s";
  const std::string wait = io::format_double(core::seconds(f.unseen_wait_ns));
  switch (status) {
    case core::Status::kGraspAttemptsExhausted:
      return "safe stop: the " + f.ring + " cannot be grasped after " + std::to_string(f.attempts) + " attempts (the ontology's maximum)" + at;
    case core::Status::kRingOutOfReach: {
      // A steep ring has few top-down grasps (the pads meet its tube's slope): the tilt is named.
      const bool tilted = f.tilt_deg >= StopFacts::kNamedTilt;
      const std::string lies = tilted ? " (it lies tilted " + std::to_string(static_cast<int>(std::lround(f.tilt_deg))) + " degrees" : " (it lies";
      std::string near = tilted ? lies + ")" : "";
      if (f.near == StopFacts::NearPeg::kAround) near = lies + " around " + f.near_peg + ": no top-down grasp clears that peg)";
      if (f.near == StopFacts::NearPeg::kBeside)
        near = lies + " beside " + f.near_peg + ": the hand, closing across the tube, cannot come down without meeting that peg)";
      if (f.near == StopFacts::NearPeg::kNone && !f.over_ring.empty())
        near = lies + (f.on_top ? " on" : " under") + " the " + f.over_ring + ": no finger comes down beside its tube without meeting that ring)";
      if (!f.tangled_ring.empty())
        near = " (it is tangled with the " + f.tangled_ring + ", neither on top: lifting it would drag that ring along)";
      std::string pushed;
      if (f.can_push && f.pushes >= f.max_pushes)
        pushed = ", pushed " + std::to_string(f.pushes) + " time" + (f.pushes == 1 ? "" : "s") + " (the ontology's maximum)";
      else if (f.can_push)
        pushed = ", and no push clears it (the hand would meet a peg, or the ring another peg or ring, whichever way)";
      return "safe stop: the " + f.ring + " is out of reach (no grasp candidate passed the reachability check)" + near + pushed + at;
    }
    case core::Status::kGraspTargetUnsteady:
      return "safe stop: the " + f.ring + " was not grasped: the hand re-aimed " + std::to_string(f.max_reaims) +
             " times above it without descending, the reachability check's verdicts on its grasp candidates changing as it moved (grasp_target_unsteady)" + at;
    case core::Status::kRingNotFound:
      return "safe stop: the " + f.ring + " was not seen for " + wait + " s at each of three places when the rules wanted it (ring_not_found; " +
             (f.object_at_edge ? "the last frame had an object cut by the image border, which perception does not report" : "is it in the camera's view?") +
             ")" + at + " during " + f.action;
    case core::Status::kPegNotFound:
      return "safe stop: " + (f.missing_peg.empty() ? std::string("a peg") : f.missing_peg) +
             " was not seen after looking from the side, and no ring is picked up before every peg was (peg_not_found)" + at + " during " + f.action;
    case core::Status::kNoProgress:
      return "safe stop: no action began for " + io::format_double(core::seconds(f.stall_timeout_ns)) + " s (no_progress)" + at + " during " + f.action;
    case core::Status::kPlacementUnseen:
      return "safe stop: every ring was let go over its peg but not every one was seen there within " + wait +
             " s at the start location and at two places aside (placement_unseen)" + at;
    default:
      return std::string("safe stop: ") + core::status_name(status) + " at t = " + at_time(f.time_ns) + " s during " + f.action;
  }
}

std::string stale_percept_reason(int64_t t) { return "no fresh percept for 2 s (t = " + at_time(t) + " s)"; }

std::string arm_stop_reason(robot::IkStatus status, const std::string& obstruction, int64_t t, const std::string& action,
                            core::MotionPhase phase) {
  return std::string("the arm cannot follow the set-point (IK: ") +
         (static_cast<int>(status) >= 0 ? "only far configurations" : robot::ik_status_name(status)) +
         (obstruction.empty() ? "" : ", " + obstruction) + ") at t = " + at_time(t) + " s during " + action + " " + core::phase_name(phase);
}

}  // namespace surgauto::harness
