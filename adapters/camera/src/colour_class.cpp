#include "surgauto/camera/colour_class.hpp"

#include <algorithm>
#include <cmath>

namespace surgauto::camera {

void rgb_to_hsv(uint8_t r, uint8_t g, uint8_t b, double& hue, double& sat, double& val) noexcept {
  const int mx = std::max({r, g, b});
  const int mn = std::min({r, g, b});
  val = mx;
  const int delta = mx - mn;
  sat = mx > 0 ? static_cast<double>(delta) / mx : 0.0;
  if (delta == 0) {
    hue = 0.0;
    return;
  }
  double h;
  if (mx == r)
    h = 60.0 * (g - b) / delta;
  else if (mx == g)
    h = 120.0 + 60.0 * (b - r) / delta;
  else
    h = 240.0 + 60.0 * (r - g) / delta;
  hue = h < 0 ? h + 360.0 : h;
}

int classify_colour(uint8_t r, uint8_t g, uint8_t b, const ColourThresholds& t) noexcept {
  // Most pixels (the table, the gripper) fail on value or saturation: decide those before the hue,
  // with the same arithmetic as rgb_to_hsv.
  const int mx = std::max({r, g, b});
  const double s0 = mx > 0 ? static_cast<double>(mx - std::min({r, g, b})) / mx : 0.0;
  if (mx < t.min_value || s0 < t.min_saturation) return -1;
  double h, s, v;
  rgb_to_hsv(r, g, b, h, s, v);
  if (s < t.min_saturation || v < t.min_value) return -1;
  for (int c = 0; c < static_cast<int>(t.hue_centre.size()); ++c) {
    if (((t.enabled >> c) & 1u) == 0) continue;
    double dh = std::abs(h - t.hue_centre[c]);
    if (dh > 180.0) dh = 360.0 - dh;
    if (dh <= t.hue_half_width[c]) return c;
  }
  return -1;
}

}  // namespace surgauto::camera
