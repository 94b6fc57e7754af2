#include "surgauto/robot/joint_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/Exception.h>

#include "surgauto/robot/ik.hpp"  // RngState, next_unit

namespace surgauto::robot {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;

Joints joints_of(const ob::State* s) noexcept {
  return Eigen::Map<const Joints>(s->as<ob::RealVectorStateSpace::StateType>()->values);
}

// OMPL logs through one process-wide handler (stdout by default). While any plan runs, a handler
// that drops everything is installed; the previous one comes back when the last plan ends.
class QuietOmpl {
 public:
  QuietOmpl() {
    const std::lock_guard<std::mutex> lock(state().mutex);
    if (state().users++ == 0) {
      state().previous = ompl::msg::getOutputHandler();
      ompl::msg::useOutputHandler(&state().silent);
    }
  }
  ~QuietOmpl() {
    const std::lock_guard<std::mutex> lock(state().mutex);
    if (--state().users == 0) ompl::msg::useOutputHandler(state().previous);
  }
  QuietOmpl(const QuietOmpl&) = delete;
  QuietOmpl& operator=(const QuietOmpl&) = delete;

 private:
  struct Silent final : ompl::msg::OutputHandler {
    void log(const std::string&, ompl::msg::LogLevel, const char*, int) override {}
  };
  struct State {
    std::mutex mutex;
    int users = 0;
    ompl::msg::OutputHandler* previous = nullptr;
    Silent silent;
  };
  static State& state() {
    static State s;
    return s;
  }
};

// The search's deterministic budget and the wall-clock cap, read by the termination condition
// (once per RRT-Connect iteration) and by the checkers.
struct Budget {
  int max_iterations, max_checks;
  Clock::time_point deadline;
  int iterations = 0, checks = 0;
  bool timed_out = false;
  bool exhausted() const { return checks >= max_checks; }
  bool stop() {
    if (iterations >= max_iterations || exhausted()) return true;
    if (Clock::now() > deadline) {
      timed_out = true;
      return true;
    }
    ++iterations;
    return false;
  }
};

// Uniform samples within the soft limits from the request's own stream, so that no OMPL
// process-wide seed enters the result.
class SeededSampler final : public ob::StateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, RngState* rng, const Joints& lower, const Joints& upper)
      : ob::StateSampler(space), stream_(rng), lower_(lower), upper_(upper) {}
  void sampleUniform(ob::State* s) override {
    double* v = values(s);
    for (int i = 0; i < kJoints; ++i) v[i] = lower_[i] + next_unit(*stream_) * (upper_[i] - lower_[i]);
  }
  void sampleUniformNear(ob::State* s, const ob::State* near, double distance) override {
    double* v = values(s);
    const Joints c = joints_of(near);
    for (int i = 0; i < kJoints; ++i)
      v[i] = std::clamp(c[i] + distance * (2.0 * next_unit(*stream_) - 1.0), lower_[i], upper_[i]);
  }
  void sampleGaussian(ob::State* s, const ob::State* mean, double std_dev) override {
    double* v = values(s);
    const Joints c = joints_of(mean);
    for (int i = 0; i < kJoints; ++i) {  // Box-Muller
      const double u1 = 1.0 - next_unit(*stream_), u2 = next_unit(*stream_);
      const double z = std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
      v[i] = std::clamp(c[i] + std_dev * z, lower_[i], upper_[i]);
    }
  }

 private:
  static double* values(ob::State* s) { return s->as<ob::RealVectorStateSpace::StateType>()->values; }
  RngState* stream_;
  Joints lower_, upper_;
};

class StateCheck final : public ob::StateValidityChecker {
 public:
  StateCheck(ob::SpaceInformation* si, const CollisionWorld& world, double finger, double margin, Budget& budget)
      : ob::StateValidityChecker(si), world_(world), finger_(finger), margin_(margin), budget_(budget) {}
  bool isValid(const ob::State* s) const override {
    if (budget_.exhausted()) return false;  // out of budget: refuse, the search ends next iteration
    ++budget_.checks;
    return world_.is_free(joints_of(s), finger_, margin_);
  }

 private:
  const CollisionWorld& world_;
  double finger_, margin_;
  Budget& budget_;
};

// The certified segment check as OMPL's motion check. Out of budget, every motion is refused
// (the connect loop then stops at once and the termination condition ends the search).
class SegmentCheck final : public ob::MotionValidator {
 public:
  SegmentCheck(ob::SpaceInformation* si, const CollisionWorld& world, double finger, const SegmentOptions& options,
               Budget& budget, int& segment_checks)
      : ob::MotionValidator(si), world_(world), finger_(finger), options_(options), budget_(budget),
        segment_checks_(segment_checks) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    bool ok = false;
    if (!budget_.exhausted()) {
      ++budget_.checks;
      ++segment_checks_;
      ok = world_.check_segment(joints_of(a), joints_of(b), finger_, options_).free;
    }
    if (ok) ++valid_;
    else ++invalid_;
    return ok;
  }
  // Not used by RRT-Connect. Conservative: when the segment is not certified, the last valid
  // state reported is the first one.
  bool checkMotion(const ob::State* a, const ob::State* b, std::pair<ob::State*, double>& last_valid) const override {
    const bool ok = checkMotion(a, b);
    if (!ok) {
      if (last_valid.first != nullptr) si_->copyState(last_valid.first, a);
      last_valid.second = 0.0;
    }
    return ok;
  }

 private:
  const CollisionWorld& world_;
  double finger_;
  SegmentOptions options_;
  Budget& budget_;
  int& segment_checks_;
};

double path_length(const std::vector<Joints>& w) {
  double s = 0;
  for (std::size_t k = 1; k < w.size(); ++k) s += (w[k] - w[k - 1]).norm();
  return s;
}

bool valid_options(const PlannerOptions& o) {
  return o.max_iterations > 0 && o.max_checks > 0 && o.max_seconds > 0 && std::isfinite(o.max_seconds) &&
         o.range > 0 && std::isfinite(o.range) && o.shortcut_rounds >= 0 && std::isfinite(o.segment.margin) &&
         o.segment.min_step >= 0 && std::isfinite(o.segment.min_step) && o.segment.max_configurations >= 2;
}

}  // namespace

const char* plan_status_name(PlanStatus s) noexcept {
  switch (s) {
    case PlanStatus::kPlanned: return "planned";
    case PlanStatus::kDirect: return "direct";
    case PlanStatus::kStartInCollision: return "start_in_collision";
    case PlanStatus::kGoalInCollision: return "goal_in_collision";
    case PlanStatus::kNoPathWithinBudget: return "no_path_within_budget";
    case PlanStatus::kInvalidInput: return "invalid_input";
    case PlanStatus::kTimedOut: return "timed_out";
  }
  return "unknown";
}

JointPlanner::JointPlanner(const CollisionWorld& world, PlannerOptions options) : world_(world), options_(options) {}

bool JointPlanner::certified(const Joints& a, const Joints& b, double finger, int& checks) const noexcept {
  ++checks;
  return world_.check_segment(a, b, finger, options_.segment).free;
}

// Deterministic shortcutting: a greedy pass (from each kept waypoint, straight to the farthest
// later one that certifies), then `shortcut_rounds` tries joining two points drawn by arc length
// along the path (kept when the new piece and the two cut pieces all certify and it is shorter),
// then the greedy pass again. Draws from the request's seed; every piece it keeps was certified.
void JointPlanner::shortcut(std::vector<Joints>& w, double finger, uint64_t seed, int& checks) const {
  auto greedy = [&] {
    std::vector<Joints> out{w.front()};
    std::size_t i = 0;
    while (i + 1 < w.size()) {
      std::size_t j = w.size() - 1;
      while (j > i + 1 && !certified(w[i], w[j], finger, checks)) --j;
      out.push_back(w[j]);
      i = j;
    }
    w = std::move(out);
  };
  greedy();
  RngState rng{seed ^ 0xA0761D6478BD642Full};  // a stream apart from the search's
  std::vector<double> at;
  for (int round = 0; round < options_.shortcut_rounds && w.size() > 2; ++round) {
    at.assign(1, 0.0);
    for (std::size_t k = 1; k < w.size(); ++k) at.push_back(at.back() + (w[k] - w[k - 1]).norm());
    const double total = at.back();
    double t1 = next_unit(rng) * total, t2 = next_unit(rng) * total;
    if (t1 > t2) std::swap(t1, t2);
    auto piece = [&](double t) {
      const auto it = std::upper_bound(at.begin(), at.end(), t);
      return std::min<std::size_t>(static_cast<std::size_t>(it - at.begin()) - 1, w.size() - 2);
    };
    const std::size_t i = piece(t1), j = piece(t2);
    if (i == j) continue;
    auto point = [&](std::size_t k, double t) -> Joints {
      const double len = at[k + 1] - at[k];
      return len > 0 ? Joints(w[k] + ((t - at[k]) / len) * (w[k + 1] - w[k])) : w[k];
    };
    const Joints p1 = point(i, t1), p2 = point(j, t2);
    if (!((p2 - p1).norm() < (t2 - t1) - 1e-9)) continue;  // no shorter
    const bool keep_p1 = p1 != w[i], keep_p2 = p2 != w[j + 1];
    if (!certified(p1, p2, finger, checks)) continue;
    if (keep_p1 && !certified(w[i], p1, finger, checks)) continue;
    if (keep_p2 && !certified(p2, w[j + 1], finger, checks)) continue;
    std::vector<Joints> out(w.begin(), w.begin() + static_cast<std::ptrdiff_t>(i) + 1);
    if (keep_p1) out.push_back(p1);
    if (keep_p2) out.push_back(p2);
    out.insert(out.end(), w.begin() + static_cast<std::ptrdiff_t>(j) + 1, w.end());
    w = std::move(out);
  }
  greedy();
}

JointPath JointPlanner::plan(const PlanRequest& req) const {
  JointPath out;
  const Kinematics& kin = world_.kinematics();
  if (!valid_options(options_) || !req.from.allFinite() || !req.to.allFinite() || !kin.within_soft_limits(req.from) ||
      !kin.within_soft_limits(req.to) || !(req.finger >= 0.0 && req.finger <= world_.finger_max())) {
    out.status = PlanStatus::kInvalidInput;
    return out;
  }
  const double margin = options_.segment.margin;
  if (!world_.is_free(req.from, req.finger, margin)) {
    out.status = PlanStatus::kStartInCollision;
    return out;
  }
  if (!world_.is_free(req.to, req.finger, margin)) {
    out.status = PlanStatus::kGoalInCollision;
    return out;
  }
  const Clock::time_point deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options_.max_seconds));

  const SegmentReport direct = world_.check_segment(req.from, req.to, req.finger, options_.segment);
  ++out.segment_checks;
  if (direct.free) {
    out.status = PlanStatus::kDirect;
    out.waypoints = {req.from, req.to};
    out.length = (req.to - req.from).norm();
    out.min_clearance = direct.min_distance;
    out.clearance_bound = direct.clearance_bound;
    return out;
  }
  std::vector<Joints> path;
  {
    const QuietOmpl quiet;
    Budget budget{options_.max_iterations, options_.max_checks, deadline};
    RngState stream{req.seed};  // outlives every OMPL object below
    try {
      auto space = std::make_shared<ob::RealVectorStateSpace>(kJoints);
      ob::RealVectorBounds bounds(kJoints);
      for (int i = 0; i < kJoints; ++i) {
        bounds.setLow(i, kin.soft_lower()[i]);
        bounds.setHigh(i, kin.soft_upper()[i]);
      }
      space->setBounds(bounds);
      const Joints lower = kin.soft_lower(), upper = kin.soft_upper();
      space->setStateSamplerAllocator([&stream, lower, upper](const ob::StateSpace* s) -> ob::StateSamplerPtr {
        return std::make_shared<SeededSampler>(s, &stream, lower, upper);
      });
      auto si = std::make_shared<ob::SpaceInformation>(space);
      si->setStateValidityChecker(std::make_shared<StateCheck>(si.get(), world_, req.finger, margin, budget));
      si->setMotionValidator(
          std::make_shared<SegmentCheck>(si.get(), world_, req.finger, options_.segment, budget, out.segment_checks));
      si->setup();
      ob::ScopedState<ob::RealVectorStateSpace> start(space), goal(space);
      for (int i = 0; i < kJoints; ++i) {
        start[i] = req.from[i];
        goal[i] = req.to[i];
      }
      auto pdef = std::make_shared<ob::ProblemDefinition>(si);
      pdef->setStartAndGoalStates(start, goal);
      auto planner = std::make_shared<og::RRTConnect>(si);
      planner->setRange(options_.range);
      planner->setProblemDefinition(pdef);
      // The default (GNAT) draws from OMPL's process-wide generator when it splits a node.
      planner->setNearestNeighbors<ompl::NearestNeighborsLinear>();
      const ob::PlannerTerminationCondition ptc([&budget] { return budget.stop(); });
      const ob::PlannerStatus solved = planner->solve(ptc);
      out.iterations = budget.iterations;
      out.checks = budget.checks;
      if (budget.timed_out) {
        out.status = PlanStatus::kTimedOut;
        return out;
      }
      if (solved != ob::PlannerStatus::EXACT_SOLUTION) {
        out.status = PlanStatus::kNoPathWithinBudget;
        return out;
      }
      const auto* found = pdef->getSolutionPath()->as<og::PathGeometric>();
      for (std::size_t k = 0; k < found->getStateCount(); ++k) path.push_back(joints_of(found->getState(k)));
    } catch (const ompl::Exception&) {
      // OMPL throws on set-up errors only (bounds, dimensions), which the checks above exclude.
      out.status = PlanStatus::kInvalidInput;
      return out;
    }
    if (path.size() < 2 || path.front() != req.from || path.back() != req.to) {
      out.status = PlanStatus::kNoPathWithinBudget;  // not expected: OMPL copies the ends exactly
      return out;
    }
    shortcut(path, req.finger, req.seed, out.segment_checks);
    if (Clock::now() > deadline) {
      out.status = PlanStatus::kTimedOut;
      return out;
    }
    out.status = PlanStatus::kPlanned;
  }

  // Final certification of every piece, which also measures the clearance.
  out.min_clearance = std::numeric_limits<double>::infinity();
  out.clearance_bound = std::numeric_limits<double>::infinity();
  for (std::size_t k = 1; k < path.size(); ++k) {
    const SegmentReport r = world_.check_segment(path[k - 1], path[k], req.finger, options_.segment);
    ++out.segment_checks;
    if (!r.free) {  // not expected: each piece passed this same check before
      out.status = PlanStatus::kNoPathWithinBudget;
      return out;
    }
    out.min_clearance = std::min(out.min_clearance, r.min_distance);
    out.clearance_bound = std::min(out.clearance_bound, r.clearance_bound);
  }
  out.length = path_length(path);
  out.waypoints = std::move(path);
  return out;
}

}  // namespace surgauto::robot
