#include "surgauto/camera/annotate.hpp"

#include <cmath>
#include <cstdio>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "surgauto/camera/frame_io.hpp"

namespace surgauto::camera {

namespace {

cv::Scalar bgr_of(int colour) {
  if (colour < 0) return {255, 0, 255};
  const auto c = scene::colour_rgb(static_cast<scene::Colour>(colour));
  return {static_cast<double>(c[2]), static_cast<double>(c[1]), static_cast<double>(c[0])};
}

bool to_pixel(const scene::CameraModel& cam, const Eigen::Vector3d& p, cv::Point& out) {
  double u, v;
  if (!project(cam, p, u, v) || std::abs(u) > 1e5 || std::abs(v) > 1e5) return false;
  out = cv::Point(static_cast<int>(std::lround(u)), static_cast<int>(std::lround(v)));
  return true;
}

}  // namespace

std::vector<uint8_t> annotate(const Frame& frame, const core::Percept& percept, const Segmentation& seg,
                              const TrackResult* tracking, double threshold_px) {
  const int w = frame.width(), h = frame.height();
  cv::Mat img(h, w, CV_8UC3);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const uint8_t* s = &frame.rgb[3 * (static_cast<std::size_t>(v) * w + u)];
      img.at<cv::Vec3b>(v, u) = cv::Vec3b(s[2], s[1], s[0]);
    }
  // Segmented points: rings white-edged dots, pegs cyan, unknown magenta; the table dimmed.
  for (const std::size_t i : seg.table_pixels) {
    auto& px = img.at<cv::Vec3b>(static_cast<int>(i / w), static_cast<int>(i % w));
    px = cv::Vec3b(px[0] / 2, px[1] / 2 + 40, px[2] / 2);
  }
  for (const auto& s : seg.segments) {
    const cv::Vec3b mark = s.kind == Segment::kRing ? cv::Vec3b(255, 255, 255)
                         : s.kind == Segment::kPeg ? cv::Vec3b(255, 255, 0)
                                                   : cv::Vec3b(255, 0, 255);
    for (const std::size_t i : s.pixels) img.at<cv::Vec3b>(static_cast<int>(i / w), static_cast<int>(i % w)) = mark;
  }
  const auto& cam = frame.camera;
  for (const auto& r : percept.rings) {
    if (!r.found) continue;
    const double R = (r.grasp - r.centre).norm();
    const Eigen::Vector3d u = r.axis.unitOrthogonal(), wv = r.axis.cross(u);
    std::vector<cv::Point> poly;
    for (int k = 0; k < 48; ++k) {
      const double th = 2 * M_PI * k / 48;
      cv::Point p;
      if (to_pixel(cam, r.centre + R * (std::cos(th) * u + std::sin(th) * wv), p)) poly.push_back(p);
    }
    if (poly.size() > 2) cv::polylines(img, poly, true, bgr_of(r.colour), 2, cv::LINE_AA);
    cv::Point g, above, c;
    if (to_pixel(cam, r.grasp, g) && to_pixel(cam, r.grasp + Eigen::Vector3d(0, 0, 0.05), above)) {
      cv::arrowedLine(img, above, g, cv::Scalar(0, 0, 0), 2, cv::LINE_AA, 0, 0.25);  // approach
      cv::drawMarker(img, g, cv::Scalar(0, 0, 0), cv::MARKER_CROSS, 14, 2);
      cv::drawMarker(img, g, cv::Scalar(255, 255, 255), cv::MARKER_CROSS, 10, 1);
    }
    if (to_pixel(cam, r.centre, c))
      cv::putText(img, scene::colour_name(static_cast<scene::Colour>(r.colour)), c + cv::Point(-18, -28),
                  cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
  }
  for (const auto& p : percept.pegs) {
    cv::Point t;
    if (!p.found || !to_pixel(cam, p.top, t)) continue;
    cv::circle(img, t, 6, bgr_of(p.colour), 2, cv::LINE_AA);
    cv::putText(img, std::string("peg ") + scene::colour_name(static_cast<scene::Colour>(p.colour)),
                t + cv::Point(8, -6), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  if (tracking && tracking->in_view) {
    const cv::Point t(static_cast<int>(std::lround(tracking->tcp_u)), static_cast<int>(std::lround(tracking->tcp_v)));
    const cv::Scalar col = tracking->valid ? cv::Scalar(0, 200, 0) : cv::Scalar(0, 0, 255);
    cv::circle(img, t, static_cast<int>(std::lround(threshold_px)), col, 1, cv::LINE_AA);
    cv::drawMarker(img, t, col, cv::MARKER_TILTED_CROSS, 12, 2);
    if (tracking->blob)
      cv::line(img, t, cv::Point(static_cast<int>(std::lround(tracking->blob_u)), static_cast<int>(std::lround(tracking->blob_v))),
               col, 1, cv::LINE_AA);
  }
  char line[160];
  std::snprintf(line, sizeof line, "t=%lld ns  rings %d  pegs %d  missing 0x%x", static_cast<long long>(percept.time_ns),
                percept.ring_count(), percept.peg_count(), percept.missing);
  cv::putText(img, line, cv::Point(8, 18), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
  cv::putText(img, line, cv::Point(8, 18), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  std::vector<uint8_t> rgb(static_cast<std::size_t>(w) * h * 3);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const cv::Vec3b p = img.at<cv::Vec3b>(v, u);
      uint8_t* d = &rgb[3 * (static_cast<std::size_t>(v) * w + u)];
      d[0] = p[2];
      d[1] = p[1];
      d[2] = p[0];
    }
  return rgb;
}

void write_annotated_png(const std::string& path, const Frame& frame, const core::Percept& percept,
                         const Segmentation& seg, const TrackResult* tracking, double threshold_px) {
  write_png(path, frame.width(), frame.height(), annotate(frame, percept, seg, tracking, threshold_px));
}

}  // namespace surgauto::camera
