#pragma once
// The messages of the world channels of a run's MCAP file (docs/viewing.md): what a live run
// recorded in its WorldTrace, and the superquadric potentials the core avoided.
#include <nlohmann/json.hpp>

#include "surgauto/core/superquadric.hpp"
#include "world_trace.hpp"

namespace surgauto::harness {

/// /tf at a sample: base -> each robot shape's frame (its name), and base -> camera.
nlohmann::json world_transforms(const WorldTrace& w, const WorldTrace::Sample& s);
/// /scene/robot (once): each shape as primitives in its own frame (frame-locked: it moves with /tf).
nlohmann::json robot_scene(const WorldTrace& w, int64_t time_ns);
/// /scene at a sample: the table, the pegs and every ring as physics has them.
nlohmann::json world_scene(const WorldTrace& w, const WorldTrace::Sample& s);
/// /camera/color, /camera/depth and /camera/calibration of an image.
nlohmann::json color_image(const WorldTrace::Image& im);
nlohmann::json depth_image(const WorldTrace::Image& im);
nlohmann::json camera_calibration(const WorldTrace& w, int64_t time_ns);
/// The surface C = 0 of a superquadric as a triangle list (base frame), `around` x `along` quads.
nlohmann::json superquadric_triangles(const core::Superquadric& q, nlohmann::json color, int around = 24, int along = 12);

}  // namespace surgauto::harness
