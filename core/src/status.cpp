#include "surgauto/core/status.hpp"

namespace surgauto::core {

const char* status_name(Status s) noexcept {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kConverged: return "converged";
    case Status::kInsideObstacle: return "inside_obstacle";
    case Status::kHolding: return "holding";
    case Status::kTaskDone: return "task_done";
    case Status::kActionKept: return "action_kept";
    case Status::kNotConfigured: return "not_configured";
    case Status::kInvalidInput: return "invalid_input";
    case Status::kCapacityExceeded: return "capacity_exceeded";
    case Status::kIntegratorFailure: return "integrator_failure";
    case Status::kStepLimit: return "step_limit";
    case Status::kNotStarted: return "not_started";
    case Status::kStalePercept: return "stale_percept";
    case Status::kOutOfWorkspace: return "out_of_workspace";
    case Status::kVelocityLimit: return "velocity_limit";
    case Status::kNoAction: return "no_action";
    case Status::kRingNotFound: return "ring_not_found";
    case Status::kRingOutOfReach: return "ring_out_of_reach";
    case Status::kGraspAttemptsExhausted: return "grasp_attempts_exhausted";
    case Status::kPlacementUnseen: return "placement_unseen";
    case Status::kPegNotFound: return "peg_not_found";
    case Status::kNoProgress: return "no_progress";
    case Status::kGraspTargetUnsteady: return "grasp_target_unsteady";
    case Status::kRuleTableInvalid: return "rule_table_invalid";
    case Status::kRuleConflict: return "rule_conflict";
    case Status::kFactsOutOfTable: return "facts_out_of_table";
    case Status::kNoTransition: return "no_transition";
  }
  return "unknown";
}

}  // namespace surgauto::core
