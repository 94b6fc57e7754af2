#pragma once
// The camera side of the closed loop: frames at the camera's rate rendered from the plant as it is
// now (camera::SimulatedCamera), lost or late as the faults say, each percept's grasp candidates
// checked by the robot side (robot::GraspChecker), delivered to the controller when due.
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "fault_injector.hpp"
#include "scenario.hpp"
#include "simulation.hpp"
#include "surgauto/camera/simulated_camera.hpp"
#include "surgauto/robot/grasp_checker.hpp"
#include "surgauto/robot/sim_plant.hpp"

namespace surgauto::harness {

class CameraFeed {
 public:
  /// sc and opt outlive the feed.
  CameraFeed(const Scenario& sc, const robot::SimPlant& plant, const std::vector<robot::LinkPair>& skip,
             const core::ControllerSettings& settings, const RunOptions& opt);

  /// The grasp check places each ring over its peg of the stage the core is in (set again when the stage changes).
  void set_stage(int32_t stage, const core::TaskSettings& task);
  /// Takes the frames due by t (tracking track_colour) and delivers the percepts due by t; each
  /// delivered percept is appended to the session (when given). The first frame's picture is
  /// written when opt.pictures.
  void advance(int64_t t, const robot::SimPlant& plant, int32_t track_colour, const FaultInjector& faults, session::Session* session,
               StageTiming& tm);

  bool have_percept() const noexcept { return percept_index_ >= 0; }
  /// The last percept delivered (a default one before the first).
  const core::Percept& percept() const noexcept { return percept_; }
  /// Its index among the delivered percepts (the session's), -1 before the first.
  int32_t percept_index() const noexcept { return percept_index_; }
  const camera::SimulatedCamera& camera() const noexcept { return cam_; }

  /// What the camera sees when the run ends, and what perception makes of it, to `path`: the
  /// board with the plant's rings and gripper at time_ns (board: the run's, given up to the picture).
  void write_final_picture(const robot::SimPlant& plant, scene::Board board, int64_t time_ns, const std::string& path) const;

 private:
  struct Pending {
    int64_t due;
    core::Percept p;
  };
  const Scenario& sc_;
  const RunOptions& opt_;
  camera::SimulatedCamera cam_;
  robot::GraspChecker checker_;
  int32_t checker_stage_ = -1;
  std::deque<Pending> late_;
  core::Percept percept_;
  int32_t percept_index_ = -1;
  int64_t frame_k_ = 0;
};

}  // namespace surgauto::harness
