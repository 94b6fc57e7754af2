#pragma once
// The annotated picture of a frame (the paper's Fig. 5, upper row): the colour image with the
// segmented clusters tinted, each ring's fitted circle, colour name and grasp point, each peg's
// top, and the tracking window around the projected TCP when tracking was asked for.
#include <string>
#include <vector>

#include "surgauto/camera/frame.hpp"
#include "surgauto/camera/perceiver.hpp"
#include "surgauto/core/percept.hpp"

namespace surgauto::camera {

/// RGB bytes (width*height*3) of the annotated picture.
std::vector<uint8_t> annotate(const Frame& frame, const core::Percept& percept, const Segmentation& segmentation,
                              const TrackResult* tracking = nullptr, double track_threshold_px = 70.0);

/// annotate() written as PNG.
void write_annotated_png(const std::string& path, const Frame& frame, const core::Percept& percept,
                         const Segmentation& segmentation, const TrackResult* tracking = nullptr,
                         double track_threshold_px = 70.0);

}  // namespace surgauto::camera
