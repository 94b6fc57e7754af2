// The grasp target (grasp_target.hpp).
#include "surgauto/core/grasp_target.hpp"

#include <cmath>

namespace surgauto::core {

void GraspTarget::reset() noexcept {
  use_candidate_ = false;
  angle_ = 0.0;
  target_ = offset_ = Vec3::Zero();
  target_angle_ = 0.0;
  refused_ = passed_ = false;
  reaims_ = 0;
}

bool GraspTarget::any_passed(const WorldModel& w, int ring) noexcept {
  for (int k = 0; k < w.candidate_count(ring); ++k)
    if (w.candidate(ring, k).passed()) return true;
  return false;
}

bool GraspTarget::at_target(const GraspCandidate& c) const noexcept {
  return std::hypot(c.point.x() - target_.x(), c.point.y() - target_.y()) < kSamePoint;
}

bool GraspTarget::usable(const GraspCandidate& c, bool passed_any) const noexcept {
  return !c.refused() && (!passed_any || c.checked()) && plan_->grasp_inside(c);
}

void GraspTarget::use(const WorldModel& w, int ring, const GraspCandidate& c) noexcept {
  use_candidate_ = true;
  angle_ = planar_angle(c.point - w.ring_centre(ring));
}

Status GraspTarget::choose(const WorldModel& w, int ring, int32_t failures) noexcept {
  use_candidate_ = false;
  reaims_ = 0;
  const int n = w.candidate_count(ring);
  if (n <= 0) return Status::kOk;
  if (const Status s = reach(w, ring); s != Status::kOk) return s;
  const bool passed_any = any_passed(w, ring);
  int count = 0;
  for (int k = 0; k < n; ++k) count += usable(w.candidate(ring, k), passed_any) ? 1 : 0;
  int want = failures % count;
  for (int k = 0; k < n; ++k) {
    const GraspCandidate& c = w.candidate(ring, k);
    if (!usable(c, passed_any)) continue;
    if (want-- == 0) {
      use(w, ring, c);
      return Status::kOk;
    }
  }
  return Status::kRingOutOfReach;
}

Status GraspTarget::reach(const WorldModel& w, int ring) const noexcept {
  const int n = w.candidate_count(ring);
  if (n <= 0) return Status::kOk;
  const bool passed_any = any_passed(w, ring);
  int count = 0, not_refused = 0;
  for (int k = 0; k < n; ++k) {
    const GraspCandidate& c = w.candidate(ring, k);
    not_refused += c.refused() ? 0 : 1;
    count += usable(c, passed_any) ? 1 : 0;
  }
  if (count == 0) return not_refused > 0 ? Status::kOutOfWorkspace : Status::kRingOutOfReach;
  return Status::kOk;
}

GraspTarget::Association GraspTarget::associate(const WorldModel& w, int ring) const noexcept {
  Association a;
  double best = 1e9;
  for (int k = 0; k < w.candidate_count(ring); ++k) {
    const GraspCandidate& c = w.candidate(ring, k);
    const double angle = planar_angle(c.point - w.ring_centre(ring));
    if (use_candidate_) {
      const double d = std::abs(wrap_angle(angle - angle_));
      if (d < best) {
        best = d;
        a.matched = &c;
      }
    }
    if (!at_target(c) || std::abs(wrap_angle(angle - target_angle_)) >= kSameDirection) continue;
    a.refused_here = a.refused_here || c.refused();
    a.passed_here = a.passed_here || c.passed();
  }
  return a;
}

Vec3 GraspTarget::point(const WorldModel& w, int ring) const noexcept {
  const GraspCandidate* c = associate(w, ring).matched;
  return c ? c->point : w.ring_grasp(ring);
}

bool GraspTarget::aim(const WorldModel& w, int ring, double current, double& heading) const noexcept {
  const GraspCandidate* c = associate(w, ring).matched;
  if (c && c->passed()) {
    heading = c->heading;
    return true;
  }
  const Vec3 p = point(w, ring);
  const Vec3 r = p - w.ring_centre(ring);
  if (std::hypot(r.x(), r.y()) < 1e-6) return false;
  heading = plan_->choose_heading(std::atan2(-r.x(), r.y()), p, current);
  return true;
}

void GraspTarget::take(const WorldModel& w, int ring, const Vec3& grasp) noexcept {
  offset_ = point(w, ring) - w.ring_centre(ring);
  target_ = grasp;
  target_angle_ = planar_angle(grasp - w.ring_centre(ring));
  refused_ = passed_ = false;
  note_verdicts(w, ring);
}

void GraspTarget::note_verdicts(const WorldModel& w, int ring) noexcept {
  const Association a = associate(w, ring);
  refused_ = refused_ || a.refused_here;
  passed_ = passed_ || a.passed_here;
}

GraspTarget::Update GraspTarget::follow(const WorldModel& w, int ring, const Vec3& hand, const Vec3& goal, Vec3& grasp,
                                        Vec3& pregrasp) noexcept {
  note_verdicts(w, ring);
  if ((hand - point(w, ring)).norm() < perception_->freeze_distance) return {Answer::kKeep, Reason::kCloseAbove};
  if (!w.ring_seen_whole(ring)) return {Answer::kKeep, Reason::kPartView};
  const double angle_before = angle_;
  Reason why = Reason::kMoved;
  const GraspCandidate* m = associate(w, ring).matched;
  const bool no_verdict_since_passed = m && passed_ && !m->checked() && at_target(*m);
  if (m && !m->passed() && !no_verdict_since_passed && any_passed(w, ring)) {
    for (int k = 0; k < w.candidate_count(ring); ++k) {
      const GraspCandidate& c = w.candidate(ring, k);
      if (!c.passed() || !plan_->grasp_inside(c)) continue;
      use(w, ring, c);
      why = Reason::kMovedToPassed;
      break;
    }
  }
  grasp = plan_->grasp_goal(point(w, ring));
  pregrasp = plan_->pregrasp_goal(w, grasp);
  const double jump = (pregrasp - goal).norm();
  if (!(jump > perception_->goal_update_distance && jump < perception_->max_goal_jump)) {
    angle_ = angle_before;
    return {Answer::kKeep, Reason::kSmallMove};
  }
  if (!plan_->inside_workspace(grasp)) return {Answer::kOutOfWorkspace, why};
  return {Answer::kRetarget, why};
}

GraspTarget::Update GraspTarget::on_arrival(const WorldModel& w, int ring, Vec3& grasp, Vec3& pregrasp) noexcept {
  const GraspCandidate* c = associate(w, ring).matched;
  note_verdicts(w, ring);
  const bool no_verdict_since_passed = passed_ && c && !c->checked();
  const bool not_passed =
      c && !c->passed() && !no_verdict_since_passed && w.ring_seen_whole(ring) && (c->checked() || any_passed(w, ring));
  if (!refused_ && !not_passed) return {Answer::kKeep, Reason::kGrasp};
  if (reaims_ >= max_reaims_) return {Answer::kUnsteady, Reason::kReaimLimit};
  const Reason why = refused_ ? Reason::kRefusedHere : Reason::kNotPassed;
  for (int k = 0; k < w.candidate_count(ring); ++k) {
    const GraspCandidate& o = w.candidate(ring, k);
    if (!o.passed() || !plan_->grasp_inside(o)) continue;
    if (refused_ && at_target(o)) continue;
    use(w, ring, o);
    grasp = plan_->grasp_goal(point(w, ring));
    pregrasp = plan_->pregrasp_goal(w, grasp);
    ++reaims_;
    return {Answer::kReaim, why};
  }
  return {Answer::kOutOfReach, Reason::kNonePassed};
}

}  // namespace surgauto::core
