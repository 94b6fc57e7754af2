// Colour tracking of the held ring (OpenCV), judged in 3-D: the paper's 70 px between the
// projected TCP and the blob's centroid is, at the 0.65 m it was measured at, 7.4 cm; the blob's
// position from depth is held against that distance, which means the same from every viewpoint.
// Where the gripper itself hides the ring (from above, the 20 cm hand covers a ring hanging under
// it), not seeing it says nothing by itself: the ring is then lost when it is seen elsewhere
// (fallen), or when wherever it could hang at the TCP some of it would be in view and is not.
#include <algorithm>
#include <array>
#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "ray_tests.hpp"
#include "surgauto/camera/perceiver.hpp"

namespace surgauto::camera {

namespace {

constexpr int kProbes = 32;          // points round a candidate ring where it is looked for
constexpr int kHeadings = 72;        // candidate headings of the ring about the TCP (TCP only)
constexpr int kMaxEmptyProbes = 1;   // more probes seen empty: the ring is not hanging there
constexpr double kProbeSlack = 0.003;  // beyond the noise, how much nearer than a probe an occluder is, m

}  // namespace

double Perceiver::track_window_px(const scene::CameraModel& cam, const Eigen::Vector3d& tcp,
                                  const PerceptionParams& params) {
  const Eigen::Vector3d p = cam.base_from_camera.inverse() * tcp;
  if (!(p.z() > 1e-9) || !p.allFinite()) return 0.0;
  return 1.5 * 0.5 * (cam.fx + cam.fy) * params.track_threshold_m / p.z();
}

bool Perceiver::tracking_box(const scene::CameraModel& cam, const Eigen::Vector3d& tcp, int colour, int& u0, int& v0, int& u1,
                             int& v1) const {
  double pu = 0, pv = 0;
  if (colour < 0 || colour >= core::kColourCount || !tcp.allFinite() || !project(cam, tcp, pu, pv)) return false;
  const double half = track_window_px(cam, tcp, params_);
  u0 = std::max(0, static_cast<int>(std::floor(pu - half)));
  u1 = std::min(cam.width, static_cast<int>(std::ceil(pu + half)) + 1);
  v0 = std::max(0, static_cast<int>(std::floor(pv - half)));
  v1 = std::min(cam.height, static_cast<int>(std::ceil(pv + half)) + 1);
  if (u0 >= u1 || v0 >= v1) return false;
  const Eigen::Vector3d foot(tcp.x(), tcp.y(), table_height_ + ring_minor_[static_cast<std::size_t>(colour)]);
  double fu = 0, fv = 0;
  const double fhalf = track_window_px(cam, foot, params_);
  if (project(cam, foot, fu, fv) && fhalf > 0) {
    u0 = std::min(u0, std::max(0, static_cast<int>(std::floor(fu - fhalf))));
    u1 = std::max(u1, std::min(cam.width, static_cast<int>(std::ceil(fu + fhalf)) + 1));
    v0 = std::min(v0, std::max(0, static_cast<int>(std::floor(fv - fhalf))));
    v1 = std::max(v1, std::min(cam.height, static_cast<int>(std::ceil(fv + fhalf)) + 1));
  }
  return true;
}

TrackResult Perceiver::track(const Frame& frame, const Eigen::Vector3d& tcp, int colour) const {
  return track_impl(frame, tcp, nullptr, colour);
}

TrackResult Perceiver::track(const Frame& frame, const GripperPose& gripper, int colour) const {
  const Eigen::Vector3d f = gripper_closing_axis(gripper);
  return track_impl(frame, gripper.tcp, &f, colour);
}

TrackResult Perceiver::track_impl(const Frame& frame, const Eigen::Vector3d& tcp, const Eigen::Vector3d* closing,
                                  int colour) const {
  TrackResult res;
  const auto& cam = frame.camera;
  if (colour < 0 || colour >= core::kColourCount || !tcp.allFinite()) return res;
  if (closing && !closing->allFinite()) return res;
  if (frame.xyz.size() != 3 * frame.pixels() || frame.rgb.size() != 3 * frame.pixels()) return res;
  double u0 = 0, v0 = 0;
  if (!project(cam, tcp, u0, v0)) return res;
  res.tcp_u = u0;
  res.tcp_v = v0;
  res.in_view = u0 >= 0 && v0 >= 0 && u0 < cam.width && v0 < cam.height;
  // Window: the threshold distance seen at the TCP's depth, plus half of it again, so that a blob
  // straddling the threshold is measured whole.
  const Eigen::Isometry3d cam_from_base = cam.base_from_camera.inverse();
  const Eigen::Vector3d tcp_cam = cam_from_base * tcp;
  const double focal = 0.5 * (cam.fx + cam.fy);
  const double half = track_window_px(cam, tcp, params_);
  const int ua = std::max(0, static_cast<int>(std::floor(u0 - half)));
  const int ub = std::min(cam.width, static_cast<int>(std::ceil(u0 + half)) + 1);
  const int va = std::max(0, static_cast<int>(std::floor(v0 - half)));
  const int vb = std::min(cam.height, static_cast<int>(std::ceil(v0 + half)) + 1);
  if (ua >= ub || va >= vb) return res;
  // The fallen ring is looked for where it falls too: the window around the point under the TCP on
  // the table (a ring dropped 10-20 cm moves out of the TCP's window seen from the side).
  int sua = ua, sub = ub, sva = va, svb = vb;
  {
    const Eigen::Vector3d foot(tcp.x(), tcp.y(), table_height_ + ring_minor_[colour]);
    double fu = 0, fv = 0;
    const double fhalf = track_window_px(cam, foot, params_);
    if (project(cam, foot, fu, fv) && fhalf > 0) {
      sua = std::min(sua, std::max(0, static_cast<int>(std::floor(fu - fhalf))));
      sub = std::max(sub, std::min(cam.width, static_cast<int>(std::ceil(fu + fhalf)) + 1));
      sva = std::min(sva, std::max(0, static_cast<int>(std::floor(fv - fhalf))));
      svb = std::max(svb, std::min(cam.height, static_cast<int>(std::ceil(fv + fhalf)) + 1));
      sub = std::max(sub, sua + 1);
      svb = std::max(svb, sva + 1);
    }
  }
  // What is read: every stride-th pixel (u and v multiples of it), each standing for stride^2
  // pixels. Grid index g is pixel g * stride; [grid(a), grid(b)) are the read pixels of [a, b).
  const int stride = track_stride(cam.width);
  const auto grid = [stride](int b) { return (b + stride - 1) / stride; };  // b >= 0
  const int gua = grid(ua), gub = grid(ub), gva = grid(va), gvb = grid(vb);
  const int sgua = grid(sua), sgub = grid(sub), sgva = grid(sva), sgvb = grid(svb);
  if (gua >= gub || gva >= gvb) return res;  // the window holds no read pixel

  const detail::DepthNoise noise{params_.stereo_subpixel / (focal * params_.stereo_baseline), params_.depth_step};
  const double k_sigma = params_.noise_sigmas;
  const double gate = params_.track_depth_gate + k_sigma * noise.sigma_z(tcp_cam.z());
  const Eigen::Matrix3d rot = cam.base_from_camera.linear();
  const Eigen::Vector3d eye = cam.base_from_camera.translation();
  // near: pixels of the ring's colour within the depth gate of the TCP (or without depth), in the
  // TCP's window; far (looked at only when near holds no blob): pixels of that colour with depth
  // beyond the gate, in the search box (that window and the one under the TCP). Pixels on a
  // calibrated peg are neither (the peg of the same colour is not the ring).
  // The masks are on the grid: mask (row, col) is pixel ((g_u0 + col) * stride, (g_v0 + row) * stride).
  cv::Mat1b near(gvb - gva, gub - gua, uchar(0)), far(sgvb - sgva, sgub - sgua, uchar(0));
  auto fill = [&](bool far_pass) {
    const int gu_lo = far_pass ? sgua : gua, gu_hi = far_pass ? sgub : gub;
    const int gv_lo = far_pass ? sgva : gva, gv_hi = far_pass ? sgvb : gvb;
    for (int gv = gv_lo; gv < gv_hi; ++gv) {
      uchar* row = far_pass ? far.ptr<uchar>(gv - sgva) : near.ptr<uchar>(gv - gva);
      const int v = gv * stride;
      for (int gu = gu_lo; gu < gu_hi; ++gu) {
        const int u = gu * stride;
        const std::size_t i = static_cast<std::size_t>(v) * cam.width + u;
        const uint8_t* c = &frame.rgb[3 * i];
        if (classify_colour(c[0], c[1], c[2], params_.colours) != colour) continue;
        const float* q = &frame.xyz[3 * i];
        if (!std::isfinite(q[2])) {
          if (!far_pass) row[gu - gu_lo] = 255;  // colour alone
          continue;
        }
        const Eigen::Vector3d p(q[0], q[1], q[2]);
        if (((p - tcp_cam).norm() > gate) != far_pass) continue;
        if (calibrated_) {
          const Eigen::Vector3d pb = rot * p + eye;
          const double range = p.norm();
          const Eigen::Vector3d dir = (pb - eye) / range;
          const double spread = k_sigma * noise.sigma_range(p.z(), range);
          bool on_peg = false;
          for (int k = 0; k < core::kMaxPegs && !on_peg; ++k) {
            const auto& pg = pegs_[k];
            const double m = params_.peg_filter_margin;
            on_peg = pg.found && detail::segment_meets_cylinder(pb, dir, spread, pg.top.x(), pg.top.y(),
                                                                peg_radius_[k] + m, -1e9, pg.top.z() + m);
          }
          if (on_peg) continue;
        }
        row[gu - gu_lo] = 255;
      }
    }
  };
  fill(false);
  // The largest blob of a mask by the area it covers (each read pixel (stride z / f)^2 at its
  // depth, the TCP's without depth), with the sum and count of its 3-D points.
  const double tcp_side = tcp_cam.z() * stride / focal;
  const double tcp_px_area = tcp_side * tcp_side;
  struct Blob {
    int label = -1;
    double area = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int with_depth = 0;
  };
  // (The mask's top left pixel is grid (gu_off, gv_off).)
  auto largest = [&](const cv::Mat1b& mask, int gu_off, int gv_off, cv::Mat& labels, cv::Mat& stats, cv::Mat& centroids) {
    const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
    std::vector<Blob> blobs(n);
    for (int row = 0; row < mask.rows; ++row) {
      const int* lab = labels.ptr<int>(row);
      const std::size_t v = static_cast<std::size_t>(gv_off + row) * stride;
      for (int col = 0; col < mask.cols; ++col) {
        const int k = lab[col];
        if (k <= 0) continue;
        const float* q = &frame.xyz[3 * (v * cam.width + static_cast<std::size_t>(gu_off + col) * stride)];
        if (std::isfinite(q[2])) {
          const double s = q[2] * stride / focal;
          blobs[k].area += s * s;
          blobs[k].sum += Eigen::Vector3d(q[0], q[1], q[2]);
          ++blobs[k].with_depth;
        } else {
          blobs[k].area += tcp_px_area;
        }
      }
    }
    Blob best;
    for (int k = 1; k < n; ++k)
      if (best.label < 0 || blobs[k].area > best.area) {
        best = blobs[k];
        best.label = k;
      }
    return best;
  };
  cv::Mat labels, stats, centroids;
  const Blob b = largest(near, gua, gva, labels, stats, centroids);
  if (b.label >= 0 && b.area >= params_.track_min_blob_area) {
    res.blob = true;
    res.blob_pixels = stats.at<int>(b.label, cv::CC_STAT_AREA) * stride * stride;
    res.blob_depth_pixels = b.with_depth;
    res.blob_u = (centroids.at<double>(b.label, 0) + gua) * stride;
    res.blob_v = (centroids.at<double>(b.label, 1) + gva) * stride;
    res.distance_px = std::hypot(res.blob_u - u0, res.blob_v - v0);
    if (b.with_depth > 0) {
      res.blob_centre = cam.base_from_camera * (b.sum / b.with_depth);
      res.distance_m = (res.blob_centre - tcp).norm();
    } else {
      // No depth at all (a failed depth stream): the same distance, seen at the TCP's depth.
      res.distance_m = res.distance_px * tcp_cam.z() / focal;
    }
    // The paper's distance, or the ring's reach from the fingers (2R + r) when that is more: the far
    // side of a large ring seen alone lies up to 7.6 cm from the TCP.
    res.valid = res.distance_m <= std::max(params_.track_threshold_m, 2 * ring_major_[colour] + ring_minor_[colour]);
    return res;
  }
  // No blob where the ring is held. Seen elsewhere (fallen, below): lost.
  fill(true);
  cv::Mat flabels, fstats, fcentroids;
  const Blob fb = largest(far, sgua, sgva, flabels, fstats, fcentroids);
  res.seen_elsewhere = fb.label >= 0 && fb.area >= params_.track_min_blob_area;
  if (res.seen_elsewhere) return res;
  // Not seen at all: still held if it can hang at the TCP (flat, its tube between the fingers,
  // its centre one major radius along the closing axis, either way) hidden by what is in front of
  // it. Probes on the tube's side facing the camera, round the ring: a probe is hidden when its
  // pixel (the nearest read one) shows something nearer (the gripper) or has no depth (nearer than
  // the camera's minimum range, or not rendered), or lies outside the search box (not read); else
  // it is in view, and empty unless its pixel has the ring's colour; the ring cannot hang where
  // more than kMaxEmptyProbes are empty.
  // With the closing axis unknown (TCP only), every heading is tried.
  const double R = ring_major_[colour], r = ring_minor_[colour];
  auto empty_probes = [&](const Eigen::Vector3d& heading) {
    const Eigen::Vector3d centre = tcp + R * heading;
    int empty = 0;
    for (int j = 0; j < kProbes; ++j) {
      const double phi = 2 * M_PI * j / kProbes;
      const Eigen::Vector3d core = centre + R * Eigen::Vector3d(std::cos(phi), std::sin(phi), 0);
      const Eigen::Vector3d probe = core + r * (eye - core).normalized();
      double pu = 0, pv = 0;
      if (!project(cam, probe, pu, pv)) continue;
      const int iu = static_cast<int>(std::lround(pu / stride)) * stride;
      const int iv = static_cast<int>(std::lround(pv / stride)) * stride;
      if (iu < sua || iv < sva || iu >= sub || iv >= svb) continue;  // not read: says nothing
      const std::size_t i = static_cast<std::size_t>(iv) * cam.width + iu;
      const float* q = &frame.xyz[3 * i];
      if (!std::isfinite(q[2])) continue;  // hidden, missing, or not rendered: says nothing
      const Eigen::Vector3d p(q[0], q[1], q[2]);
      const double predicted = (probe - eye).norm();
      const double slack = k_sigma * noise.sigma_range(p.z(), p.norm()) + kProbeSlack;
      if (p.norm() < predicted - slack) continue;  // hidden behind something nearer
      const uint8_t* c = &frame.rgb[3 * i];
      if (classify_colour(c[0], c[1], c[2], params_.colours) != colour) ++empty;  // in view, and not the ring
    }
    return empty;
  };
  int fewest = kProbes + 1;
  if (closing) {
    for (const double side : {1.0, -1.0}) fewest = std::min(fewest, empty_probes(side * *closing));
  } else {
    for (int k = 0; k < kHeadings && fewest > 0; ++k) {
      const double th = 2 * M_PI * k / kHeadings;
      fewest = std::min(fewest, empty_probes(Eigen::Vector3d(std::cos(th), std::sin(th), 0)));
    }
  }
  res.empty_probes = fewest;
  res.hidden = fewest <= kMaxEmptyProbes;
  res.valid = res.hidden;
  return res;
}

void Perceiver::track_into(core::Percept& p, const Frame& frame, const Eigen::Vector3d& tcp, int colour) const {
  write_track(p, track(frame, tcp, colour), colour);
}

void Perceiver::track_into(core::Percept& p, const Frame& frame, const GripperPose& gripper, int colour) const {
  write_track(p, track(frame, gripper, colour), colour);
}

void Perceiver::write_track(core::Percept& p, const TrackResult& r, int colour) {
  p.tracked_colour = colour;
  p.tracking_valid = r.valid;
  p.tracking_distance_px = r.blob ? r.distance_px : 0.0;
  if (r.valid)
    p.missing &= ~static_cast<uint32_t>(core::kPerceptTrackingLost);
  else
    p.missing |= core::kPerceptTrackingLost;
}

}  // namespace surgauto::camera
