#include "surgauto/camera/annotate.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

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

// Text on a ground that contrasts with it whatever the image holds there: a dark box under light text.
void label(cv::Mat& img, const std::string& text, cv::Point org, double scale, const cv::Scalar& colour) {
  int base = 0;
  const cv::Size sz = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &base);
  const cv::Rect box(org.x - 2, org.y - sz.height - 2, sz.width + 4, sz.height + base + 3);
  const cv::Rect inside = box & cv::Rect(0, 0, img.cols, img.rows);
  if (inside.area() > 0) {
    cv::Mat roi = img(inside);
    roi = roi * 0.25;  // the ground shows through a little
  }
  cv::putText(img, text, org, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

// The picture, not the sensor: a frame rendered at a pixel stride (every other pixel, for speed)
// leaves the pixels between black; each takes the rendered one to its left, else above.
void fill_stride_gaps(cv::Mat& img) {
  const auto black = [](const cv::Vec3b& p) { return p[0] == 0 && p[1] == 0 && p[2] == 0; };
  for (int v = 0; v < img.rows; ++v)
    for (int u = 1; u < img.cols; ++u)
      if (black(img.at<cv::Vec3b>(v, u))) img.at<cv::Vec3b>(v, u) = img.at<cv::Vec3b>(v, u - 1);
  for (int v = 1; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u)
      if (black(img.at<cv::Vec3b>(v, u))) img.at<cv::Vec3b>(v, u) = img.at<cv::Vec3b>(v - 1, u);
}

// The picture, not the sensor: a linear stretch of the frame's brightness so that its 1st and 99th
// percentiles (of the mean of the channels) span 0 .. 255, the same for every channel (hues kept).
// A rendered table is dark in a dim scene; the stretch makes the board and pegs visible.
void stretch(cv::Mat& img) {
  std::array<int, 256> hist{};
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u) {
      const cv::Vec3b p = img.at<cv::Vec3b>(v, u);
      ++hist[static_cast<std::size_t>((p[0] + p[1] + p[2]) / 3)];
    }
  const long total = static_cast<long>(img.rows) * img.cols;
  int lo = 0, hi = 255;
  long seen = 0;
  for (int i = 0; i < 256; ++i) {
    seen += hist[static_cast<std::size_t>(i)];
    if (seen <= total / 100) lo = i;
    if (seen < total - total / 100) hi = i + 1;
  }
  if (hi - lo < 8) return;  // a flat frame: nothing to stretch
  const double gain = 255.0 / (hi - lo);
  img.convertTo(img, CV_8UC3, gain, -gain * lo);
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
  fill_stride_gaps(img);
  stretch(img);
  // Segmented points: rings white-edged dots, pegs cyan, unknown magenta; the table tinted green.
  for (const std::size_t i : seg.table_pixels) {
    auto& px = img.at<cv::Vec3b>(static_cast<int>(i / w), static_cast<int>(i % w));
    px = cv::Vec3b(static_cast<uint8_t>(px[0] * 3 / 4), static_cast<uint8_t>(std::min(255, px[1] * 3 / 4 + 48)),
                   static_cast<uint8_t>(px[2] * 3 / 4));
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
      label(img, scene::colour_name(static_cast<scene::Colour>(r.colour)), c + cv::Point(-18, -28), 0.45, cv::Scalar(255, 255, 255));
  }
  for (const auto& p : percept.pegs) {
    cv::Point t;
    if (!p.found || !to_pixel(cam, p.top, t)) continue;
    cv::circle(img, t, 6, bgr_of(p.colour), 2, cv::LINE_AA);
    label(img, std::string("peg ") + scene::colour_name(static_cast<scene::Colour>(p.colour)), t + cv::Point(8, -6), 0.4,
          cv::Scalar(255, 255, 255));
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
  label(img, line, cv::Point(8, 18), 0.5, cv::Scalar(255, 255, 255));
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
