// The camera side of the closed loop (camera_feed.hpp).
#include "camera_feed.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <utility>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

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

/// The pixels a full perception read (every stride-th of the full-size frame) as a small image:
/// the colour as JPEG, the depth along the camera's z in mm (0: none).
WorldTrace::Image traced_image(const camera::Frame& f, int stride, int64_t time_ns) {
  WorldTrace::Image im;
  im.time_ns = time_ns;
  im.width = (f.width() + stride - 1) / stride;
  im.height = (f.height() + stride - 1) / stride;
  cv::Mat bgr(im.height, im.width, CV_8UC3);
  im.depth_mm.assign(static_cast<std::size_t>(im.width) * static_cast<std::size_t>(im.height), 0);
  for (int j = 0; j < im.height; ++j)
    for (int i = 0; i < im.width; ++i) {
      const std::size_t p = static_cast<std::size_t>(j * stride) * static_cast<std::size_t>(f.width()) + static_cast<std::size_t>(i * stride);
      cv::Vec3b& px = bgr.at<cv::Vec3b>(j, i);
      px = cv::Vec3b(f.rgb[3 * p + 2], f.rgb[3 * p + 1], f.rgb[3 * p]);
      const float z = f.xyz[3 * p + 2];
      if (std::isfinite(z) && z > 0 && z < 65.5f)
        im.depth_mm[static_cast<std::size_t>(j * im.width + i)] = static_cast<uint16_t>(std::lround(z * 1000.0f));
    }
  cv::imencode(".jpg", bgr, im.jpeg, {cv::IMWRITE_JPEG_QUALITY, 90});
  return im;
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
      const bool want_full = want_picture || opt_.world_trace != nullptr;
      if (cam_.frame(snap, frame_k_, p, want_full ? &full : nullptr)) {
        // The run for Foxglove: what a full perception read (a tracking frame leaves `full` empty).
        if (opt_.world_trace != nullptr && !full.rgb.empty()) opt_.world_trace->images.push_back(traced_image(full, cam_.stride(), t));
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
