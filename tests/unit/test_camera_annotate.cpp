// The annotated picture a run writes (camera_view.png, camera_final.png) is for a person to look at:
// a frame rendered at a pixel stride has its gaps filled, a dim frame is stretched to the full
// brightness range, and labels stand on a dark box whatever lies under them.
#include <algorithm>
#include <array>

#include <gtest/gtest.h>

#include "surgauto/camera/annotate.hpp"

using namespace surgauto;

namespace {

uint8_t mean_at(const std::vector<uint8_t>& rgb, int w, int u, int v) {
  const uint8_t* p = &rgb[3 * (static_cast<std::size_t>(v) * w + u)];
  return static_cast<uint8_t>((p[0] + p[1] + p[2]) / 3);
}

// A dim frame (a table at 40, a patch at 80) rendered at every other pixel, the rest black.
camera::Frame dim_strided_frame(int w, int h) {
  camera::Frame f;
  f.resize(w, h);
  f.camera.fx = f.camera.fy = 100;
  f.camera.cx = w / 2.0;
  f.camera.cy = h / 2.0;
  for (int v = 0; v < h; v += 2)
    for (int u = 0; u < w; u += 2) {
      const uint8_t value = (u >= 60 && u < 80 && v >= 60 && v < 80) ? 80 : 40;
      for (int c = 0; c < 3; ++c) f.rgb[3 * (static_cast<std::size_t>(v) * w + u) + c] = value;
    }
  return f;
}

}  // namespace

TEST(CameraAnnotate, AStridedDimFrameIsFilledAndStretched) {
  const int w = 160, h = 120;
  const camera::Frame f = dim_strided_frame(w, h);
  core::Percept p;
  const std::vector<uint8_t> out = camera::annotate(f, p, camera::Segmentation{});
  ASSERT_EQ(out.size(), static_cast<std::size_t>(w) * h * 3);
  // Below the top line's label: no pixel left black between the rendered ones, and the patch
  // and the table span the brightness range (40 and 80 become 0 and 255).
  std::array<int, 256> hist{};
  for (int v = 40; v < h; ++v)
    for (int u = 0; u < w; ++u) ++hist[mean_at(out, w, u, v)];
  EXPECT_EQ(hist[0], 0) << "pixels left black between the rendered ones";
  EXPECT_EQ(mean_at(out, w, 71, 71), 255) << "the patch (the brightest 1 %) at the top of the range";
  EXPECT_EQ(mean_at(out, w, 101, 101), mean_at(out, w, 100, 100)) << "a gap takes its rendered neighbour";
  EXPECT_LT(mean_at(out, w, 100, 100), 255);
  EXPECT_GT(mean_at(out, w, 100, 100), 0);
}

TEST(CameraAnnotate, TheTopLineIsLightTextOnADarkBox) {
  const int w = 320, h = 120;
  camera::Frame f;
  f.resize(w, h);
  f.camera.fx = f.camera.fy = 100;
  std::fill(f.rgb.begin(), f.rgb.end(), uint8_t{230});  // a light frame: dark text would vanish on dark only
  core::Percept p;
  const std::vector<uint8_t> out = camera::annotate(f, p, camera::Segmentation{});
  int dark = 0, light = 0;
  for (int v = 4; v < 22; ++v)
    for (int u = 8; u < 200; ++u) {
      const uint8_t m = mean_at(out, w, u, v);
      dark += m < 80;
      light += m > 200;
    }
  EXPECT_GT(dark, 1000) << "the box under the text";
  EXPECT_GT(light, 100) << "the text on it";
  EXPECT_GT(mean_at(out, w, 300, 100), 200) << "away from the label the frame stays light";
}
