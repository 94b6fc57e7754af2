#pragma once
// Colour identification of one pixel: RGB -> HSV (the same formula as OpenCV's 8-bit HSV, hue in
// degrees here), then a hue window per task colour, with minimum saturation and value so that the
// table (low saturation), the grey gripper and shadows are "no colour". Hue and saturation do not
// change when shading scales a colour, which is why HSV and not RGB distance.
#include <array>
#include <cstdint>

namespace surgauto::camera {

struct ColourThresholds {
  /// Hue centre and half-width per colour id (red, green, blue, yellow, cyan, magenta, purple),
  /// degrees. The windows do not overlap: red 338-22, yellow 36-72, green 99-169, cyan 172-194,
  /// blue 196-256, purple 260-282, magenta 294-330.
  std::array<double, 7> hue_centre{0.0, 134.0, 226.0, 54.0, 183.0, 312.0, 271.0};
  std::array<double, 7> hue_half_width{22.0, 35.0, 30.0, 18.0, 11.0, 18.0, 11.0};
  /// The colour ids looked for (bit c: colour c): red .. yellow always; the others only when a
  /// board has them (Perceiver sets them from its board), so a pixel of another hue on a
  /// peg-and-ring board stays "no colour" as it always was.
  uint32_t enabled = 0xFu;
  double min_saturation = 0.45;  ///< 0..1
  double min_value = 30.0;       ///< 0..255
};

/// Hue (degrees, 0..360), saturation (0..1) and value (0..255) of an RGB pixel.
void rgb_to_hsv(uint8_t r, uint8_t g, uint8_t b, double& hue, double& sat, double& val) noexcept;

/// Colour id 0..6 (red, green, blue, yellow, cyan, magenta, purple; only those `t.enabled` has) of
/// an RGB pixel, or -1 for no task colour.
int classify_colour(uint8_t r, uint8_t g, uint8_t b, const ColourThresholds& t) noexcept;

}  // namespace surgauto::camera
