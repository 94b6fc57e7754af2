// Colour tracking of the held ring (OpenCV): the paper's 70-pixel test.
#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "surgauto/camera/perceiver.hpp"

namespace surgauto::camera {

TrackResult Perceiver::track(const Frame& frame, const Eigen::Vector3d& tcp, int colour) const {
  TrackResult res;
  const auto& cam = frame.camera;
  if (colour < 0 || colour >= core::kColourCount || !tcp.allFinite()) return res;
  if (frame.xyz.size() != 3 * frame.pixels() || frame.rgb.size() != 3 * frame.pixels()) return res;
  double u0 = 0, v0 = 0;
  if (!project(cam, tcp, u0, v0)) return res;
  res.tcp_u = u0;
  res.tcp_v = v0;
  res.in_view = u0 >= 0 && v0 >= 0 && u0 < cam.width && v0 < cam.height;
  // Window: the threshold plus half of it again around the projected TCP, so that a blob
  // straddling the threshold circle is measured whole.
  const double half = 1.5 * params_.track_threshold_px;
  const int ua = std::max(0, static_cast<int>(std::floor(u0 - half)));
  const int ub = std::min(cam.width, static_cast<int>(std::ceil(u0 + half)) + 1);
  const int va = std::max(0, static_cast<int>(std::floor(v0 - half)));
  const int vb = std::min(cam.height, static_cast<int>(std::ceil(v0 + half)) + 1);
  if (ua >= ub || va >= vb) return res;

  const Eigen::Isometry3d cam_from_base = cam.base_from_camera.inverse();
  const Eigen::Vector3f tcp_cam = (cam_from_base * tcp).cast<float>();
  const float gate2 = static_cast<float>(params_.track_depth_gate * params_.track_depth_gate);
  const Eigen::Matrix3d rot = cam.base_from_camera.linear();
  const Eigen::Vector3d eye = cam.base_from_camera.translation();
  cv::Mat1b mask(vb - va, ub - ua, uchar(0));
  for (int v = va; v < vb; ++v) {
    uchar* row = mask.ptr<uchar>(v - va);
    for (int u = ua; u < ub; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * cam.width + u;
      const uint8_t* c = &frame.rgb[3 * i];
      if (classify_colour(c[0], c[1], c[2], params_.colours) != colour) continue;
      const float* q = &frame.xyz[3 * i];
      if (std::isfinite(q[2])) {
        const Eigen::Vector3f p(q[0], q[1], q[2]);
        if ((p - tcp_cam).squaredNorm() > gate2) continue;
        if (calibrated_) {  // the peg of the same colour is not the ring
          const Eigen::Vector3d pb = rot * p.cast<double>() + eye;
          bool on_peg = false;
          for (int k = 0; k < core::kColourCount && !on_peg; ++k) {
            const auto& pg = pegs_[k];
            on_peg = pg.found && (pb.head<2>() - pg.top.head<2>()).norm() < peg_radius_[k] + params_.peg_filter_margin &&
                     pb.z() < pg.top.z() + params_.peg_filter_margin;
          }
          if (on_peg) continue;
        }
      }
      row[u - ua] = 255;
    }
  }
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  int best = -1, best_area = 0;
  for (int k = 1; k < n; ++k) {
    const int area = stats.at<int>(k, cv::CC_STAT_AREA);
    if (area > best_area) {
      best = k;
      best_area = area;
    }
  }
  if (best < 0 || best_area < params_.track_min_blob_px) return res;
  res.blob = true;
  res.blob_pixels = best_area;
  res.blob_u = centroids.at<double>(best, 0) + ua;
  res.blob_v = centroids.at<double>(best, 1) + va;
  res.distance_px = std::hypot(res.blob_u - u0, res.blob_v - v0);
  res.valid = res.distance_px <= params_.track_threshold_px;
  return res;
}

void Perceiver::track_into(core::Percept& p, const Frame& frame, const Eigen::Vector3d& tcp, int colour) const {
  const TrackResult r = track(frame, tcp, colour);
  p.tracked_colour = colour;
  p.tracking_valid = r.valid;
  p.tracking_distance_px = r.blob ? r.distance_px : 0.0;
  if (r.valid)
    p.missing &= ~static_cast<uint32_t>(core::kPerceptTrackingLost);
  else
    p.missing |= core::kPerceptTrackingLost;
}

}  // namespace surgauto::camera
