// The run's record of the controller (run_record.hpp).
#include "run_record.hpp"

#include "surgauto/session/replay.hpp"

namespace surgauto::harness {

RunRecorder::RunRecorder(const LoopSetup& setup, const core::RuleTable& rules, RunResult& res, session::Session* session,
                         std::vector<std::string>* outputs)
    : setup_(setup), rules_(rules), res_(res), session_(session), outputs_(outputs), prev_action_(rules.initial_action) {}

void RunRecorder::tick(int64_t t, int64_t period, const core::ControllerInput& in, const core::ControllerOutput& out, int32_t percept_index,
                       int32_t stage, const core::Vec3& goal) {
  ++res_.ticks;
  if (session_) session_->ticks.push_back(session::tick_of(in, out.time_ns, percept_index));
  if (outputs_) outputs_->push_back(session::format_output(out, setup_.knowledge.action_names));

  // Timeline and segments.
  const core::ActionMotion motion = core::motion_of(rules_, out.action);
  if (out.action != prev_action_ || out.target_ring != prev_ring_) {
    const auto& names = setup_.rule_names();
    TimelineEntry e{t, out.action, out.target_ring,
                    out.decided_by >= 0 && out.decided_by < static_cast<int>(names.size()) ? names[static_cast<std::size_t>(out.decided_by)]
                                                                                        : std::string(),
                    core::status_name(out.status)};
    res_.timeline.push_back(e);
    if (motion == core::ActionMotion::kRelease) ++res_.drops;
    if (motion == core::ActionMotion::kGrasp && out.target_ring >= 0) {
      const auto r = static_cast<std::size_t>(out.target_ring);
      if (clock_.start[r] < 0 || clock_.stage[r] != stage) {
        clock_.start[r] = t;
        clock_.stage[r] = stage;
        grasps_[r] = 0;  // a later stage's first grasp of the ring is no regrasp
      }
      if (++grasps_[r] > 1) ++res_.regrasps;
    }
    res_.segments.push_back(RunResult::Segment{out.action, motion, out.target_ring, {}, goal});
    prev_action_ = out.action;
    prev_ring_ = out.target_ring;
    action_start_ = t;
  }
  if (!res_.segments.empty()) {
    res_.segments.back().goal = goal;
    if (t % (10 * core::kNsPerMs) < period) res_.segments.back().setpoints.push_back(out.setpoint.position);
  }
}

}  // namespace surgauto::harness
