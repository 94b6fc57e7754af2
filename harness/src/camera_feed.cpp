// The camera side of the closed loop (camera_feed.hpp).
#include "camera_feed.hpp"

#include <array>
#include <chrono>
#include <utility>

#include "surgauto/camera/annotate.hpp"

namespace surgauto::harness {
namespace {
robot::GraspCheckOptions grasp_check_options(const core::ControllerSettings& settings, uint64_t seed) {
  robot::GraspCheckOptions go;
  go.pregrasp_height = settings.motion.pregrasp_height;
  go.min_grasp_height = settings.motion.min_grasp_height;
  go.heading_reference = settings.motion.heading_reference;
  go.release_clearance = settings.motion.release_clearance;
  go.prerelease_height = settings.motion.prerelease_height;
  go.open_finger = 0.5 * settings.task.gripper_open_width;
  go.seed = seed;
  return go;
}
}  // namespace

CameraFeed::CameraFeed(const Scenario& sc, const robot::SimPlant& plant, const std::vector<robot::LinkPair>& skip,
                       const core::ControllerSettings& settings, const RunOptions& opt)
    : sc_(sc),
      opt_(opt),
      cam_(sc.board, sc.camera_seed, sc.full_perception_every),
      // The robot side of choosing where to grasp: which of perception's candidates the arm reaches.
      checker_(plant.model(), skip, sc.board, plant.start_q(), grasp_check_options(settings, sc.ik_seed)) {}

void CameraFeed::set_stage(int32_t stage, const core::TaskSettings& task) {
  if (stage == checker_stage_) return;
  checker_stage_ = stage;
  std::array<int32_t, core::kMaxRings> target{};
  for (int i = 0; i < core::kMaxRings; ++i) target[static_cast<std::size_t>(i)] = i;
  for (int i = 0; i < task.ring_count; ++i) {
    const int rc = task.ring_colour[static_cast<std::size_t>(i)];
    if (rc >= 0 && rc < core::kMaxRings) target[static_cast<std::size_t>(rc)] = task.peg_colour_in(stage, i);
  }
  checker_.set_targets(target);
}

void CameraFeed::advance(int64_t t, const robot::SimPlant& plant, int32_t track_colour, const FaultInjector& faults,
                         session::Session* session, StageTiming& tm) {
  using Clock = std::chrono::steady_clock;
  // Frames at camera_hz, rendered from the world as it is now.
  auto frame_time = [&](int64_t k) { return (k * core::kNsPerS) / sc_.camera_hz; };
  while (frame_time(frame_k_) <= t) {
    const FaultInjector::FrameFault ff = faults.frame_fault(t);
    if (!ff.dropped) {
      camera::SceneSnapshot snap;
      snapshot_of(plant, t, track_colour, snap);
      core::Percept p;
      camera::Frame full;
      const bool want_picture = opt_.pictures && !opt_.picture_dir.empty() && frame_k_ == 0;
      if (cam_.frame(snap, frame_k_, p, want_picture ? &full : nullptr)) {
        if (want_picture) {
          camera::Segmentation seg;
          const core::Percept shown = cam_.perceiver().perceive(full, nullptr, &seg);
          camera::write_annotated_png(opt_.picture_dir + "/camera_view.png", full, shown, seg);
        }
        const auto g0 = Clock::now();
        checker_.check(p);
        tm.grasp_check += std::chrono::duration<double>(Clock::now() - g0).count();
        late_.push_back({t + ff.delay_ns, p});
      }
    }
    ++frame_k_;
  }
  while (!late_.empty() && late_.front().due <= t) {
    percept_ = late_.front().p;
    late_.pop_front();
    if (session) session->percepts.push_back(percept_);
    ++percept_index_;
  }
}

void CameraFeed::write_final_picture(const robot::SimPlant& plant, scene::Board board, int64_t time_ns, const std::string& path) const {
  camera::SimScene last;
  last.board = std::move(board);
  last.board.rings = plant.rings();
  camera::SceneSnapshot snap;
  snapshot_of(plant, time_ns, core::kColourNone, snap);
  last.gripper = snap.gripper;
  camera::RenderOptions ro;
  ro.seed = sc_.camera_seed * 1000003ull + 999999ull;
  ro.time_ns = time_ns;
  ro.stride = cam_.stride();
  const camera::Frame frame = camera::render(last, ro);
  camera::Segmentation seg;
  const core::Percept shown = cam_.perceiver().perceive(frame, &snap.gripper, &seg);
  camera::write_annotated_png(path, frame, shown, seg);
}

}  // namespace surgauto::harness
