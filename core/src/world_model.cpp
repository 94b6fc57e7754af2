// Percept fusion and peg calibration (world_model.hpp).
#include "surgauto/core/world_model.hpp"

#include <cmath>

#include "surgauto/core/action_spec.hpp"

namespace surgauto::core {
namespace {

/// Two full percepts that would take a ring off its peg agree when their centres are this close, m:
/// the ring at rest, as two fits of one still ring agree (about 1 mm each). 5 mm let a released ring
/// still riding the opening finger (2.7 cm/s: 4.2 mm between full percepts 0.2 s apart) be judged
/// off its peg in mid-air, a moment before it fell onto the peg (physics Monte Carlo, seed 8675309,
/// episode 55: the regrasp then found no grasp around the peg and stopped).
constexpr double kLeaveAgreement = 0.0025;

bool percept_finite(const Percept& p) noexcept {
  for (const auto& r : p.rings)
    if (r.found && (!all_finite(r.centre) || !all_finite(r.axis) || !all_finite(r.grasp) || !is_finite(r.fit_rms)))
      return false;
  for (const auto& r : p.rings) {
    if (!r.found) continue;
    if (r.candidate_count < 0 || r.candidate_count > kMaxGraspCandidates) return false;
    for (int i = 0; i < r.candidate_count; ++i) {
      const GraspCandidate& c = r.candidates[static_cast<std::size_t>(i)];
      if (!all_finite(c.point) || !is_finite(c.heading)) return false;
    }
  }
  for (const auto& g : p.pegs)
    if (g.found && !all_finite(g.top)) return false;
  return is_finite(p.tracking_distance_px);
}

}  // namespace

void WorldModel::configure(const ControllerSettings& settings, const RuleTable& rules) noexcept {
  actions_ = &rules;
  s_ = &settings;
  reset();
}

void WorldModel::reset() noexcept {
  have_percept_ = false;
  percept_time_ = 0;
  pegs_calibrated_ = calibrated_now_ = false;
  place_count_ = 0;
  stage_ = 0;
  sequence_known_ = s_ != nullptr && !s_->task.sequence_from_percept;
  for (int i = 0; i < kMaxRings; ++i)
    sequence_[static_cast<std::size_t>(i)] = s_ ? static_cast<int8_t>(s_->task.sequence[static_cast<std::size_t>(i)]) : 0;
  ring_seen_.fill(false);
  ring_on_peg_.fill(false);
  assumed_.fill(false);
  candidate_count_.fill(0);
  ring_time_.fill(0);
  ring_whole_.fill(false);
  leaving_.fill(false);
  leaving_time_.fill(-1);
  tracking_valid_ = false;
}

Status WorldModel::ingest(const Percept& p, int64_t now_ns, int8_t target_ring) noexcept {
  calibrated_now_ = false;
  if (have_percept_ && p.time_ns == percept_time_) return Status::kOk;  // nothing new
  if (p.time_ns > now_ns) return Status::kInvalidInput;                 // from the future
  if (p.scene_time_ns > p.time_ns) return Status::kInvalidInput;         // rings seen after the frame's time
  if (!percept_finite(p)) return Status::kInvalidInput;
  have_percept_ = true;
  percept_time_ = p.time_ns;
  const TaskSettings& task = s_->task;
  const int n = task.ring_count;
  auto colour = [&](int i) { return static_cast<std::size_t>(task.ring_colour[static_cast<std::size_t>(i)]); };
  auto peg_colour = [&](int stage, int i) { return static_cast<std::size_t>(task.peg_colour_in(stage, i)); };
  // Pegs are calibrated once, from the first percept that shows every peg of the task (each ring's
  // peg of every stage, by its colour).
  if (!pegs_calibrated_) {
    bool all = true;
    for (int st = 0; st < task.stage_count; ++st)
      for (int i = 0; i < n; ++i) all = all && p.pegs[peg_colour(st, i)].found;
    if (all) {
      place_count_ = 0;
      std::array<bool, kMaxPegs> placed{};
      for (int st = 0; st < task.stage_count; ++st)
        for (int i = 0; i < n; ++i) {
          const std::size_t slot = peg_colour(st, i);
          slot_top_[slot] = p.pegs[slot].top;
          if (!placed[slot]) place_top_[static_cast<std::size_t>(place_count_++)] = p.pegs[slot].top;
          placed[slot] = true;
        }
      for (int i = 0; i < n; ++i) peg_top_[static_cast<std::size_t>(i)] = slot_top_[peg_colour(stage_, i)];
      pegs_calibrated_ = calibrated_now_ = true;
    }
  }
  for (int i = 0; i < n; ++i) {
    const RingPercept& r = p.rings[colour(i)];
    if (!r.found) continue;  // occluded or carried out of view: keep what we knew
    const auto k = static_cast<std::size_t>(i);
    // A ring on its peg is judged off it only on two full percepts in a row that agree, and with
    // the ring not seen in part (a half-hidden ring's fit can land centimetres away, beside its peg).
    if (pegs_calibrated_ && ring_on_peg_[k] && !on_its_peg(i, r.centre)) {
      const bool clean = !r.partial;
      const bool again = leaving_[k] && p.scene_time_ns != leaving_time_[k] && (r.centre - leaving_centre_[k]).norm() <= kLeaveAgreement;
      if (!clean || !again) {
        if (clean && p.scene_time_ns != leaving_time_[k]) {
          leaving_[k] = true;
          leaving_centre_[k] = r.centre;
          leaving_time_[k] = p.scene_time_ns;
        }
        continue;
      }
    }
    leaving_[k] = false;
    ring_seen_[k] = true;
    assumed_[k] = false;  // seen: its place rests on this percept now
    ring_time_[k] = p.scene_time_ns;  // when the ring data was perceived (a tracking frame carries older data)
    ring_whole_[k] = !r.partial;
    ring_centre_[k] = r.centre;
    ring_grasp_[k] = r.grasp;
    candidate_count_[k] = r.candidate_count;
    candidates_[k] = r.candidates;
    if (pegs_calibrated_) {
      ring_on_peg_[k] = on_its_peg(i, r.centre);
    }
  }
  if (!sequence_known_) {
    bool all = true;
    for (int i = 0; i < n; ++i) all = all && ring_seen_[static_cast<std::size_t>(i)];
    if (all) {  // left to right as seen from the robot: larger y first; ties by index
      for (int i = 0; i < n; ++i) sequence_[static_cast<std::size_t>(i)] = static_cast<int8_t>(i);
      for (int i = 1; i < n; ++i)
        for (int j = i; j > 0 && ring_centre_[static_cast<std::size_t>(sequence_[static_cast<std::size_t>(j)])].y() >
                                      ring_centre_[static_cast<std::size_t>(sequence_[static_cast<std::size_t>(j - 1)])].y();
             --j) {
          const int8_t t = sequence_[static_cast<std::size_t>(j)];
          sequence_[static_cast<std::size_t>(j)] = sequence_[static_cast<std::size_t>(j - 1)];
          sequence_[static_cast<std::size_t>(j - 1)] = t;
        }
      sequence_known_ = true;
    }
  }
  const int32_t want = target_ring >= 0 ? task.ring_colour[static_cast<std::size_t>(target_ring)] : kColourNone;
  tracking_valid_ = p.tracked_colour != kColourNone && p.tracked_colour == want && p.tracking_valid;
  return Status::kOk;
}

void WorldModel::advance_stage() noexcept {
  if (final_stage() || !pegs_calibrated_) return;
  ++stage_;
  const TaskSettings& task = s_->task;
  for (int i = 0; i < task.ring_count; ++i) {
    const auto k = static_cast<std::size_t>(i);
    peg_top_[k] = slot_top_[static_cast<std::size_t>(task.peg_colour_in(stage_, i))];
    ring_on_peg_[k] = ring_seen_[k] && on_its_peg(i, ring_centre_[k]);
    leaving_[k] = false;
    leaving_time_[k] = -1;
    assumed_[k] = false;
  }
}

bool WorldModel::fresh(int64_t now_ns) const noexcept {
  return have_percept_ && now_ns - percept_time_ <= s_->perception.max_percept_age_ns;
}

bool WorldModel::on_its_peg(int ring, const Vec3& centre) const noexcept {
  const auto k = static_cast<std::size_t>(ring);
  return std::hypot(centre.x() - peg_top_[k].x(), centre.y() - peg_top_[k].y()) <= s_->task.ring_major_radius[k] &&
         centre.z() < peg_top_[k].z();
}

Vec3 WorldModel::ring_peg_offset(int ring) const noexcept {
  const auto k = static_cast<std::size_t>(ring);
  return {ring_centre_[k].x() - peg_top_[k].x(), ring_centre_[k].y() - peg_top_[k].y(), 0.0};
}

Status WorldModel::peg_obstacles(ObstacleField& field) const noexcept {
  field.clear();
  const ObstacleSettings& o = s_->obstacles;
  for (int i = 0; i < place_count_; ++i) {
    Obstacle ob;
    const Vec3 base = place_top_[static_cast<std::size_t>(i)] - Vec3(0, 0, o.peg_height);
    ob.shape = peg_superquadric(base, o.peg_height, o.finger_radius, o.top_margin);
    // Each action's own radius (the ontology's data:obstacle_radius).
    for (int a = 0; a < kMaxActions; ++a)
      ob.radius_by_action[static_cast<std::size_t>(a)] =
          a < actions_->action_count ? actions_->actions[static_cast<std::size_t>(a)].obstacle_radius : o.finger_radius;
    const Status s = field.add(ob);
    if (s != Status::kOk) return s;
  }
  return Status::kOk;
}

}  // namespace surgauto::core
