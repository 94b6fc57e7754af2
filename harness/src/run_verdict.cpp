// The simulator's verdict of a run (run_verdict.hpp).
#include "run_verdict.hpp"

#include "surgauto/sim/physics_arm.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ring_lookup.hpp"
#include "stop_reason.hpp"
#include "surgauto/io/number_format.hpp"

namespace surgauto::harness {

PegClearance::PegClearance(const robot::RobotModel& model, const scene::Board& board) {
  std::vector<std::string> links;
  for (const auto& sh : model.shapes)
    if (std::find(links.begin(), links.end(), sh.link) == links.end()) links.push_back(sh.link);
  std::vector<robot::LinkPair> all_pairs;
  for (std::size_t a = 0; a < links.size(); ++a)
    for (std::size_t b = a + 1; b < links.size(); ++b) all_pairs.push_back({links[a], links[b]});
  for (const auto& p : board.pegs) {
    scene::Board one;
    one.pegs = {p};
    one.table_height = -10.0;
    auto w = std::make_unique<robot::CollisionWorld>(model, all_pairs);
    w->set_board(one);
    worlds_.push_back(std::move(w));
    colours_.push_back(static_cast<int>(p.colour));
  }
}

void PegClearance::update(const robot::Joints& q, double finger, std::array<double, core::kMaxPegs>& out) const {
  for (std::size_t p = 0; p < worlds_.size(); ++p) {
    const auto r = worlds_[p]->check(q, finger);
    auto& c = out[static_cast<std::size_t>(colours_[p])];
    c = std::min(c, r.min_distance);
  }
}

RunVerdict::RunVerdict(const Scenario& sc, const core::TaskSettings& task, const robot::SimPlant& plant, RunResult& res)
    : sc_(sc),
      task_(task),
      res_(res),
      clearance_(plant.model(), sc.board),
      peg_slot_(scene::peg_slots(sc.board)),
      visits_(plant.rings().size()),
      placed_(plant.rings().size(), false) {
  res_.peg_clearance.fill(INFINITY);
  res_.min_clearance = INFINITY;
  res_.rings = static_cast<int>(plant.rings().size());
  // One transfer per ring and stage (stage-major): MoveAndGrasp's first start for the ring in that
  // stage to the ring threaded on its peg of the stage.
  const int stages = std::max(1, task_.stage_count);
  res_.transfer_times.assign(sc_.sequence.size() * static_cast<std::size_t>(stages), NAN);
  note_visits(plant, -1, GraspClock{});
  physics_ = dynamic_cast<const sim::PhysicsArm*>(&plant.arm());
  // Contacts are read from the physics world: a plant of another world would be judged free of them.
  if (physics_ == nullptr) throw std::logic_error("RunVerdict: the plant's world is not the physics world (harness::make_plant)");
  handled_.assign(plant.rings().size(), false);
}

void RunVerdict::after_tick(const robot::SimPlant& plant, int64_t t, int64_t period, const GraspClock& grasps,
                            int target_colour) {
  // Rings threaded on their pegs; one stage: a ring's transfer ends when it is first on its peg
  // after its grasp began.
  for (std::size_t i = 0; i < plant.rings().size(); ++i) {
    const bool on = plant.ring_placed(static_cast<int>(i));
    if (on && !placed_[i] && task_.stage_count <= 1) {
      const int colour = static_cast<int>(plant.rings()[i].colour);
      const int ring = task_ring_of_colour(task_, colour);
      for (std::size_t k = 0; k < sc_.sequence.size(); ++k)
        if (sc_.sequence[k] == colour && ring >= 0 && grasps.start[static_cast<std::size_t>(ring)] >= 0)
          res_.transfer_times[k] = core::seconds(t + period - grasps.start[static_cast<std::size_t>(ring)]);
    }
    placed_[i] = on;
  }
  if (task_.stage_count > 1) note_visits(plant, t + period, grasps);
  physics_contacts(plant, t + period, target_colour);
  if (t % (10 * core::kNsPerMs) < period) {
    clearance_.update(plant.q(), std::min(plant.world().finger_max(), 0.5 * plant.state().gripper_width), res_.peg_clearance);
    for (double c : res_.peg_clearance) res_.min_clearance = std::min(res_.min_clearance, c);
  }
}

void RunVerdict::physics_contacts(const robot::SimPlant& plant, int64_t t, int target_colour) {
  const sim::SimWorld& w = physics_->world();
  const auto robot_part = [](sim::BodyKind k) {
    return k == sim::BodyKind::kArm || k == sim::BodyKind::kPalm || k == sim::BodyKind::kPad;
  };
  const int target = target_colour >= 0 ? plant_ring_of_colour(plant.rings(), target_colour) : -1;
  // A ring stays handled while the robot touches it without a break since it was held or targeted.
  std::array<bool, core::kMaxRings> touched{};
  for (int i = 0; i < w.contact_count(); ++i) {
    const sim::Contact c = w.contact(i, false);  // the bodies only: no force needed here
    const int r = c.kind1 == sim::BodyKind::kRing && robot_part(c.kind2)   ? c.index1
                  : c.kind2 == sim::BodyKind::kRing && robot_part(c.kind1) ? c.index2
                                                                            : -1;
    if (r >= 0 && r < static_cast<int>(touched.size())) touched[static_cast<std::size_t>(r)] = true;
  }
  for (std::size_t r = 0; r < handled_.size() && r < touched.size(); ++r)
    handled_[r] = static_cast<int>(r) == plant.held_ring() || static_cast<int>(r) == target || (handled_[r] && touched[r]);
  bool hit = false;
  for (int i = 0; i < w.contact_count(); ++i) {
    sim::Contact c = w.contact(i);
    if (!robot_part(c.kind1)) {
      std::swap(c.kind1, c.kind2);
      std::swap(c.index1, c.index2);
    }
    if (!robot_part(c.kind1) || robot_part(c.kind2)) continue;
    if (c.kind2 == sim::BodyKind::kTable || c.kind2 == sim::BodyKind::kFloor) {
      res_.table_force_max_n = std::max(res_.table_force_max_n, c.normal_force_n);
      if (c.normal_force_n <= kTableContactLimit_n) continue;
    } else if (c.kind2 == sim::BodyKind::kRing && c.index2 >= 0 && c.index2 < static_cast<int>(handled_.size()) &&
               handled_[static_cast<std::size_t>(c.index2)]) {
      continue;
    }
    if (!hit && res_.collisions == 0) {
      const auto part = [&](sim::BodyKind k, int index) {
        std::string n = sim::body_kind_name(k);
        if (k == sim::BodyKind::kPeg && index >= 0 && index < static_cast<int>(sc_.board.pegs.size()))
          return n + " " + scene::peg_label(sc_.board, peg_slot_[static_cast<std::size_t>(index)]);
        if (k == sim::BodyKind::kRing && index >= 0 && index < static_cast<int>(plant.rings().size()))
          return std::string(scene::colour_name(plant.rings()[static_cast<std::size_t>(index)].colour)) + " ring";
        return k == sim::BodyKind::kTable || k == sim::BodyKind::kFloor || k == sim::BodyKind::kPalm ? n : n + " " + std::to_string(index);
      };
      res_.first_collision = part(c.kind1, c.index1) + " and " + part(c.kind2, c.index2) + " at t = " + at_time(t) + " s (depth " +
                             io::format_double(std::round(c.depth_m * 1e5) / 100) + " mm, force " +
                             io::format_double(std::round(c.normal_force_n * 100) / 100) + " N)";
    }
    hit = true;
  }
  if (hit) ++res_.collisions;
}

// The pegs each ring is threaded on, in order; a ring threaded on its peg of the stage it was
// taken in ends that stage's transfer (t >= 0).
void RunVerdict::note_visits(const robot::SimPlant& plant, int64_t t, const GraspClock& grasps) {
  for (std::size_t i = 0; i < plant.rings().size(); ++i) {
    if (plant.held_ring() == static_cast<int>(i)) continue;
    for (std::size_t k = 0; k < sc_.board.pegs.size(); ++k) {
      const int slot = peg_slot_[k];
      if (slot < 0 || !plant.arm().ring_on_peg(static_cast<int>(i), sc_.board.pegs[k]) || (!visits_[i].empty() && visits_[i].back() == slot))
        continue;
      visits_[i].push_back(slot);
      if (t < 0) continue;
      const int colour = static_cast<int>(plant.rings()[i].colour);
      const int ring = task_ring_of_colour(task_, colour);
      if (ring < 0) continue;
      const auto r = static_cast<std::size_t>(ring);
      if (grasps.start[r] < 0 || grasps.stage[r] < 0 || slot != task_.peg_colour_in(grasps.stage[r], ring)) continue;
      for (std::size_t s = 0; s < sc_.sequence.size(); ++s)
        if (sc_.sequence[s] == colour) {
          double& v = res_.transfer_times[static_cast<std::size_t>(grasps.stage[r]) * sc_.sequence.size() + s];
          if (std::isnan(v)) v = core::seconds(t - grasps.start[r]);
        }
    }
  }
}

// A task of stages: each ring on its peg of every stage, in turn (it ends where the last stage
// puts it, which may be where it began).
std::string RunVerdict::stage_missed(const robot::SimPlant& plant) const {
  if (task_.stage_count <= 1) return {};
  for (int i = 0; i < task_.ring_count; ++i) {
    const int rc = task_.ring_colour[static_cast<std::size_t>(i)];
    const int ri = plant_ring_of_colour(plant.rings(), rc);
    if (ri < 0) continue;
    const auto& v = visits_[static_cast<std::size_t>(ri)];
    std::size_t at = 0;
    for (int st = 0; st < task_.stage_count; ++st) {
      const int want = task_.peg_colour_in(st, i);
      while (at < v.size() && v[at] != want) ++at;
      if (at >= v.size())
        return std::string("the ") + scene::colour_name(static_cast<scene::Colour>(rc)) + " ring was never on " +
               scene::peg_label(sc_.board, want) + " (its peg of stage " + std::to_string(st + 1) + ")";
      ++at;
    }
  }
  return {};
}

void RunVerdict::finish(const robot::SimPlant& plant, core::Status final_status, const std::string& action, session::Session* session) {
  res_.rings_placed = plant.rings_on_pegs();
  res_.final_rings = plant.rings();
  res_.physics_max_contacts = physics_->world().max_contacts_used();
  res_.physics_max_rows = physics_->world().max_rows_used();
  res_.physics_nconmax = physics_->world().settings().nconmax;
  res_.physics_njmax = physics_->world().settings().njmax;
  res_.final_on_peg.clear();
  for (std::size_t i = 0; i < plant.rings().size(); ++i) res_.final_on_peg.push_back(plant.ring_placed(static_cast<int>(i)));
  if (session) {
    // The simulator's verdict, recorded with the inputs: the board as the run left it.
    session::Verdict v;
    v.final_status = final_status;
    v.rings_placed = res_.rings_placed;
    v.collisions = res_.collisions;
    for (std::size_t i = 0; i < plant.rings().size(); ++i) {
      const scene::Ring& r = plant.rings()[i];
      v.rings.push_back({static_cast<int32_t>(r.colour), r.centre, r.axis, plant.ring_placed(static_cast<int>(i))});
    }
    session->verdict = v;
  }
  const std::string missed = stage_missed(plant);
  if (final_status == core::Status::kTaskDone && !missed.empty()) {
    res_.reason = "the core declared the task done but " + missed;
  } else if (final_status == core::Status::kTaskDone) {
    if (res_.rings_placed == res_.rings) {
      res_.success = res_.collisions == 0;
      res_.reason = res_.success ? "all rings on their pegs" : "all rings placed, but the arm collided " + std::to_string(res_.collisions) + " time(s)";
    } else {
      res_.reason = "the core declared the task done but only " + std::to_string(res_.rings_placed) + " of " + std::to_string(res_.rings) +
                    " rings are on their pegs";
    }
  } else if (res_.reason.empty()) {
    res_.reason = "time limit of " + io::format_double(sc_.time_limit) + " s reached during " + action;
  }
}

}  // namespace surgauto::harness
