#pragma once
// Frame files. A frame directory holds
//   cloud.pcd    the organised cloud (PCD v0.7: FIELDS x y z rgb, WIDTH x HEIGHT, DATA ascii or
//                binary; NaN for pixels without depth), camera frame, metres;
//   colour.png   the colour image aligned with the cloud (same width and height), 8-bit RGB;
//   camera.json  intrinsics, the camera's pose in the robot base frame, the frame time.
// Recorded frames from a real camera can be fed the same way. Every reader throws
// io::InputError naming the file (and line or byte offset) and what is wrong.
#include <string>
#include <vector>

#include "surgauto/camera/frame.hpp"

namespace surgauto::camera {

enum class PcdEncoding { kAscii, kBinary };

/// An organised cloud as read from or written to PCD.
struct PcdCloud {
  int width = 0;
  int height = 0;
  std::vector<float> xyz;    ///< 3 per point
  std::vector<uint8_t> rgb;  ///< 3 per point; empty when the file has no rgb/rgba field
};

void write_pcd(const std::string& path, const PcdCloud& cloud, PcdEncoding encoding);
/// Reads ascii or binary PCD with float x, y, z (4 or 8 bytes) and an optional packed rgb/rgba
/// field (4 bytes, F or U); other fields are skipped. binary_compressed is refused.
PcdCloud read_pcd(const std::string& path);
PcdCloud parse_pcd(const std::string& bytes, const std::string& name);

/// camera.json: {"width","height","fx","fy","cx","cy","base_from_camera": 4x4 rows,"time_ns"}.
std::string camera_json(const scene::CameraModel& camera, int64_t time_ns);
void parse_camera_json(const std::string& text, const std::string& name, scene::CameraModel& camera,
                       int64_t& time_ns);

void write_frame(const std::string& dir, const Frame& frame, PcdEncoding encoding = PcdEncoding::kBinary);
Frame read_frame(const std::string& dir);

/// Writes / reads an 8-bit RGB PNG (OpenCV imgcodecs).
void write_png(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb);
std::vector<uint8_t> read_png(const std::string& path, int& width, int& height);
/// Decodes PNG bytes (`name` for messages); width and height 1..8192, checked before decoding.
std::vector<uint8_t> decode_png(const std::string& bytes, const std::string& name, int& width, int& height);

}  // namespace surgauto::camera
