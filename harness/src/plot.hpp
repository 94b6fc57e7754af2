#pragma once
// Pictures of trajectories (OpenCV drawing, PNG out): a top view (x right, y up) and a side view
// (x right, z up) of the base frame side by side, with pegs and their potential radii.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "surgauto/core/types.hpp"

namespace surgauto::harness {

struct PlotSeries {
  std::vector<core::Vec3> points;
  cv::Scalar colour{0, 0, 0};  ///< BGR
  int thickness = 1;
  bool dashed = false;
  std::string label;           ///< empty: not in the legend
};

struct PlotPeg {
  core::Vec3 base = core::Vec3::Zero();
  double height = 0.08;
  double radius = 0.006;
  std::vector<double> potential_radii;  ///< drawn as dashed circles / outlines
  cv::Scalar colour{80, 80, 80};
};

struct PlotMarker {
  core::Vec3 at = core::Vec3::Zero();
  cv::Scalar colour{0, 0, 0};
  std::string label;
};

/// Draws both views into one image (width x height pixels).
cv::Mat draw_views(const std::string& title, const std::vector<PlotSeries>& series,
                   const std::vector<PlotPeg>& pegs, const std::vector<PlotMarker>& markers = {},
                   int width = 1400, int height = 640);

/// Writes a PNG; throws io::InputError when it cannot be written.
void write_png(const std::string& path, const cv::Mat& image);

}  // namespace surgauto::harness
