#include "plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "surgauto/io/input_error.hpp"

namespace surgauto::harness {
namespace {

struct Panel {
  cv::Rect area;
  int ax0, ax1;        // data axes: 0 = x, 1 = y, 2 = z
  double lo0, hi0, lo1, hi1;
  cv::Point map(const core::Vec3& p) const {
    const double u = (p[ax0] - lo0) / (hi0 - lo0), v = (p[ax1] - lo1) / (hi1 - lo1);
    return {area.x + static_cast<int>(std::lround(u * area.width)),
            area.y + area.height - static_cast<int>(std::lround(v * area.height))};
  }
  double scale() const { return area.width / (hi0 - lo0); }  // pixels per metre
};

void dashed_line(cv::Mat& img, cv::Point a, cv::Point b, const cv::Scalar& c, int th) {
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  const int dash = 8;
  for (double s = 0; s < len; s += 2 * dash) {
    const double e = std::min(len, s + dash);
    const cv::Point p(a.x + static_cast<int>((b.x - a.x) * s / len), a.y + static_cast<int>((b.y - a.y) * s / len));
    const cv::Point q(a.x + static_cast<int>((b.x - a.x) * e / len), a.y + static_cast<int>((b.y - a.y) * e / len));
    cv::line(img, p, q, c, th, cv::LINE_AA);
  }
}

void dashed_circle(cv::Mat& img, cv::Point c, int r, const cv::Scalar& col) {
  for (int k = 0; k < 48; k += 2) {
    cv::ellipse(img, c, {r, r}, 0, k * 7.5, (k + 1) * 7.5, col, 1, cv::LINE_AA);
  }
}

void axes(cv::Mat& img, const Panel& p, const char* n0, const char* n1, const std::string& title) {
  cv::rectangle(img, p.area, cv::Scalar(160, 160, 160), 1);
  const double step = 0.05;
  for (double v = std::ceil(p.lo0 / step) * step; v <= p.hi0 + 1e-9; v += step) {
    core::Vec3 q = core::Vec3::Zero();
    q[p.ax0] = v;
    q[p.ax1] = p.lo1;
    const cv::Point a = p.map(q);
    cv::line(img, {a.x, p.area.y}, {a.x, p.area.y + p.area.height}, cv::Scalar(235, 235, 235), 1);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", v);
    cv::putText(img, buf, {a.x - 14, p.area.y + p.area.height + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.38, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  }
  for (double v = std::ceil(p.lo1 / step) * step; v <= p.hi1 + 1e-9; v += step) {
    core::Vec3 q = core::Vec3::Zero();
    q[p.ax0] = p.lo0;
    q[p.ax1] = v;
    const cv::Point a = p.map(q);
    cv::line(img, {p.area.x, a.y}, {p.area.x + p.area.width, a.y}, cv::Scalar(235, 235, 235), 1);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", v);
    cv::putText(img, buf, {p.area.x - 40, a.y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.38, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  }
  cv::rectangle(img, p.area, cv::Scalar(120, 120, 120), 1);
  cv::putText(img, std::string(n0) + " (m)", {p.area.x + p.area.width / 2 - 20, p.area.y + p.area.height + 34},
              cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(img, std::string(n1) + " (m)", {p.area.x - 40, p.area.y - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(img, title, {p.area.x + p.area.width / 2 - 40, p.area.y - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
}

}  // namespace

cv::Mat draw_views(const std::string& title, const std::vector<PlotSeries>& series, const std::vector<PlotPeg>& pegs,
                   const std::vector<PlotMarker>& markers, int width, int height) {
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  // Bounds over everything drawn.
  core::Vec3 lo = core::Vec3::Constant(1e9), hi = core::Vec3::Constant(-1e9);
  auto grow = [&](const core::Vec3& p) { lo = lo.cwiseMin(p); hi = hi.cwiseMax(p); };
  for (const auto& s : series) for (const auto& p : s.points) grow(p);
  for (const auto& m : markers) grow(m.at);
  for (const auto& g : pegs) {
    double r = g.radius;
    for (double pr : g.potential_radii) r = std::max(r, pr);
    grow(g.base + core::Vec3(r, r, g.height));
    grow(g.base - core::Vec3(r, r, 0));
  }
  if (lo.x() > hi.x()) { lo.setZero(); hi.setOnes(); }
  const core::Vec3 pad = ((hi - lo) * 0.08).cwiseMax(core::Vec3::Constant(0.02));
  lo -= pad;
  hi += pad;
  lo.z() = std::min(lo.z(), -0.01);

  const int margin_l = 60, margin_t = 60, gap = 80, margin_b = 60;
  const int panel_w = (width - margin_l - gap - 40) / 2;
  const int panel_h = height - margin_t - margin_b - 40;
  // Equal metres per pixel in both panels and both axes.
  const double span_x = hi.x() - lo.x();
  const double mpp = std::max({span_x / panel_w, (hi.y() - lo.y()) / panel_h, (hi.z() - lo.z()) / panel_h});
  auto centred = [&](double l, double h, int px, double& a, double& b) {
    const double mid = 0.5 * (l + h), half = 0.5 * px * mpp;
    a = mid - half;
    b = mid + half;
  };
  Panel top{cv::Rect(margin_l, margin_t, panel_w, panel_h), 0, 1, 0, 0, 0, 0};
  Panel side{cv::Rect(margin_l + panel_w + gap, margin_t, panel_w, panel_h), 0, 2, 0, 0, 0, 0};
  centred(lo.x(), hi.x(), panel_w, top.lo0, top.hi0);
  centred(lo.y(), hi.y(), panel_h, top.lo1, top.hi1);
  side.lo0 = top.lo0;
  side.hi0 = top.hi0;
  side.lo1 = lo.z() - 0.005;
  side.hi1 = side.lo1 + panel_h * mpp;
  axes(img, top, "x", "y", "top view");
  axes(img, side, "x", "z", "side view");
  cv::putText(img, title, {margin_l, 28}, cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);

  // Table line in the side view.
  cv::line(img, side.map(core::Vec3(side.lo0, 0, 0)), side.map(core::Vec3(side.hi0, 0, 0)), cv::Scalar(150, 120, 90), 2);
  for (const auto& g : pegs) {
    const int r = std::max(2, static_cast<int>(std::lround(g.radius * top.scale())));
    cv::circle(img, top.map(g.base), r, g.colour, cv::FILLED, cv::LINE_AA);
    const cv::Point b0 = side.map(g.base - core::Vec3(g.radius, 0, 0));
    const cv::Point b1 = side.map(g.base + core::Vec3(g.radius, 0, g.height));
    cv::rectangle(img, cv::Rect(cv::Point(b0.x, b1.y), cv::Point(b1.x, b0.y)), g.colour, cv::FILLED);
    for (double pr : g.potential_radii) {
      dashed_circle(img, top.map(g.base), static_cast<int>(std::lround(pr * top.scale())), g.colour);
      const cv::Point c0 = side.map(g.base + core::Vec3(-pr, 0, 0)), c1 = side.map(g.base + core::Vec3(pr, 0, g.height));
      dashed_line(img, {c0.x, c0.y}, {c0.x, c1.y}, g.colour, 1);
      dashed_line(img, {c1.x, c0.y}, {c1.x, c1.y}, g.colour, 1);
      dashed_line(img, {c0.x, c1.y}, {c1.x, c1.y}, g.colour, 1);
    }
  }
  for (const auto& s : series) {
    for (const Panel* p : {&top, &side}) {
      for (std::size_t i = 1; i < s.points.size(); ++i) {
        const cv::Point a = p->map(s.points[i - 1]), b = p->map(s.points[i]);
        if (s.dashed) {
          if ((i / 4) % 2 == 0) cv::line(img, a, b, s.colour, s.thickness, cv::LINE_AA);
        } else {
          cv::line(img, a, b, s.colour, s.thickness, cv::LINE_AA);
        }
      }
    }
  }
  for (const auto& m : markers) {
    for (const Panel* p : {&top, &side}) {
      cv::drawMarker(img, p->map(m.at), m.colour, cv::MARKER_CROSS, 12, 2, cv::LINE_AA);
    }
  }
  // Legend.
  int ly = margin_t + panel_h + 52;
  int lx = margin_l;
  for (const auto& s : series) {
    if (s.label.empty()) continue;
    if (s.dashed) dashed_line(img, {lx, ly}, {lx + 30, ly}, s.colour, s.thickness);
    else cv::line(img, {lx, ly}, {lx + 30, ly}, s.colour, s.thickness, cv::LINE_AA);
    cv::putText(img, s.label, {lx + 36, ly + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    lx += 60 + static_cast<int>(s.label.size()) * 8;
  }
  for (const auto& m : markers) {
    if (m.label.empty()) continue;
    cv::drawMarker(img, {lx + 10, ly}, m.colour, cv::MARKER_CROSS, 12, 2, cv::LINE_AA);
    cv::putText(img, m.label, {lx + 24, ly + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    lx += 50 + static_cast<int>(m.label.size()) * 8;
  }
  return img;
}

void write_png(const std::string& path, const cv::Mat& image) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, image);
  } catch (const cv::Exception& e) {
    throw io::InputError(path, 0, 0, std::string("cannot write PNG: ") + e.what());
  }
  if (!ok) throw io::InputError(path, 0, 0, "cannot write PNG");
}

}  // namespace surgauto::harness
