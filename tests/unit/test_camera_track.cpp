// Tracking of the held ring: valid while held, lost in the first frame after it falls.
#include <random>

#include <gtest/gtest.h>

#include "surgauto/camera/perceiver.hpp"
#include "surgauto/camera/render.hpp"
#include "test_camera_layouts.hpp"

using namespace surgauto;
using namespace surgauto::camera;

namespace {

// Puts ring `colour` of the board in the gripper (fingers around its tube at the TCP).
SimScene holding(const scene::Board& board, const GripperPose& g, int colour) {
  SimScene sim;
  sim.board = board;
  sim.gripper = g;
  sim.gripper->opening = 0.012;
  for (auto& r : sim.board.rings)
    if (static_cast<int>(r.colour) == colour) r.centre = held_ring_centre(g, r.major_radius, -1);
  return sim;
}

}  // namespace

// At the default tracking stride (every 2nd pixel at 640x480) and reading every pixel.
class CameraTrackStride : public ::testing::TestWithParam<int> {};

TEST_P(CameraTrackStride, ValidWhileHeldLostInTheFrameAfterItFalls) {
  PerceptionParams params;
  params.track_stride = GetParam();
  std::mt19937_64 gen(42);
  std::uniform_real_distribution<double> ux(0.36, 0.62), uy(-0.15, 0.15), uz(0.10, 0.20), uyaw(-0.6, 0.6),
      ud(-0.02, 0.02);
  int checked = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const scene::Board board = camera::testing::random_board(900 + trial);
    Perceiver perceiver(board, params);
    perceiver.calibrate(render(SimScene{board, {}, {}}, RenderOptions{}));
    const int colour = trial % 3;
    GripperPose g;
    g.tcp = {ux(gen), uy(gen), uz(gen)};
    g.yaw = uyaw(gen);
    // Carry the ring over 5 frames (1 cm per frame), then it falls onto the table below.
    for (int k = 0; k < 5; ++k) {
      g.tcp.x() += 0.01;
      RenderOptions opt;
      opt.seed = 1000 * trial + k;
      const Frame f = render(holding(board, g, colour), opt);
      const TrackResult r = perceiver.track(f, g.tcp, colour);
      ASSERT_TRUE(r.in_view);
      EXPECT_TRUE(r.valid) << "trial " << trial << " frame " << k << " distance " << r.distance_px << " blob "
                           << r.blob_pixels;
      core::Percept p;
      perceiver.track_into(p, f, g.tcp, colour);
      EXPECT_TRUE(p.tracking_valid);
      EXPECT_FALSE(p.has(core::kPerceptTrackingLost));
      EXPECT_EQ(p.tracked_colour, colour);
    }
    SimScene fallen = holding(board, g, colour);
    for (auto& r : fallen.board.rings)
      if (static_cast<int>(r.colour) == colour) r.centre = {r.centre.x() + ud(gen), r.centre.y() + ud(gen), r.minor_radius};
    fallen.gripper->opening = 0.0;  // the fingers closed on nothing
    g.tcp.x() += 0.01;
    fallen.gripper->tcp = g.tcp;
    RenderOptions opt;
    opt.seed = 1000 * trial + 99;
    const Frame f = render(fallen, opt);
    const TrackResult r = perceiver.track(f, g.tcp, colour);
    EXPECT_FALSE(r.valid) << "trial " << trial << ": still valid after the fall, distance " << r.distance_px;
    core::Percept p;
    perceiver.track_into(p, f, g.tcp, colour);
    EXPECT_TRUE(p.has(core::kPerceptTrackingLost));
    ++checked;
  }
  EXPECT_EQ(checked, 12);
}

INSTANTIATE_TEST_SUITE_P(DefaultAndEveryPixel, CameraTrackStride, ::testing::Values(0, 1));

TEST(CameraTrack, BlobOutsideThresholdIsLost) {
  // Held ring, but the TCP we are told is 12 cm away: the blob is there, too far in pixels.
  const scene::Board board = scene::paper_board();
  GripperPose g;
  g.tcp = {0.5, 0.0, 0.15};
  const Frame f = render(holding(board, g, 0), RenderOptions{});
  PerceptionParams params;
  params.track_depth_gate = 1.0;  // colour only
  Perceiver perceiver(board, params);
  const TrackResult near = perceiver.track(f, g.tcp, 0);
  EXPECT_TRUE(near.valid);
  const TrackResult far = perceiver.track(f, g.tcp + Eigen::Vector3d(0, 0.12, 0), 0);
  EXPECT_TRUE(far.blob);
  EXPECT_GT(far.distance_px, 70.0);
  EXPECT_FALSE(far.valid);
  // The threshold is a parameter (a distance in metres since tracking is judged in 3-D: it was
  // track_threshold_px = 200 when the 70 px rule was the test).
  params.track_threshold_m = 0.2;
  EXPECT_TRUE(Perceiver(board, params).track(f, g.tcp + Eigen::Vector3d(0, 0.12, 0), 0).valid);
}

TEST(CameraTrack, WrongColourAndOutOfViewAreLost) {
  const scene::Board board = scene::paper_board();
  GripperPose g;
  g.tcp = {0.5, 0.0, 0.15};
  const Frame f = render(holding(board, g, 0), RenderOptions{});
  Perceiver perceiver(board);
  EXPECT_FALSE(perceiver.track(f, g.tcp, 3).valid);   // no yellow ring on the board
  EXPECT_FALSE(perceiver.track(f, g.tcp, 7).valid);   // not a colour
  EXPECT_FALSE(perceiver.track(f, {2.0, 0, 0.2}, 0).in_view);
  EXPECT_FALSE(perceiver.track(f, {std::nan(""), 0, 0}, 0).valid);
}

TEST(CameraTrack, WorksWithoutDepth) {
  const scene::Board board = scene::paper_board();
  GripperPose g;
  g.tcp = {0.5, 0.05, 0.15};
  RenderOptions opt;
  opt.no_depth = true;
  const Frame f = render(holding(board, g, 2), opt);
  EXPECT_TRUE(Perceiver(board).track(f, g.tcp, 2).valid);
}

// At a stride, tracking reads only the pixels on its grid inside tracking_box(): a frame holding
// only those gives the same result as the full frame, and each read pixel stands for stride^2
// pixels (the blob's area, its pixel count and centroid agree with reading every pixel).
TEST(CameraTrack, StrideReadsOnlyItsGridAndStandsForTheSkippedPixels) {
  const scene::Board board = scene::paper_board();
  GripperPose g;
  g.tcp = {0.5, 0.05, 0.15};
  g.opening = 0.012;
  const SimScene sim = holding(board, g, 0);
  const Frame full = render(sim, RenderOptions{});
  PerceptionParams every;
  every.track_stride = 1;
  Perceiver p1(board, every), p2(board);
  p1.calibrate(render(SimScene{board, {}, {}}, RenderOptions{}));
  p2.calibrate(render(SimScene{board, {}, {}}, RenderOptions{}));
  ASSERT_EQ(p2.track_stride(board.camera.width), 2);
  RenderOptions w;
  ASSERT_TRUE(p2.tracking_box(board.camera, g.tcp, 0, w.roi_u0, w.roi_v0, w.roi_u1, w.roi_v1));
  w.stride = 2;
  const Frame part = render(sim, w);
  for (const bool with_pose : {false, true}) {
    const TrackResult a = with_pose ? p2.track(full, *sim.gripper, 0) : p2.track(full, g.tcp, 0);
    const TrackResult b = with_pose ? p2.track(part, *sim.gripper, 0) : p2.track(part, g.tcp, 0);
    const TrackResult c = with_pose ? p1.track(full, *sim.gripper, 0) : p1.track(full, g.tcp, 0);
    ASSERT_TRUE(a.blob && a.valid);
    EXPECT_EQ(a.blob_pixels, b.blob_pixels);
    EXPECT_EQ(a.blob_u, b.blob_u);
    EXPECT_EQ(a.blob_v, b.blob_v);
    EXPECT_EQ(a.distance_m, b.distance_m);
    ASSERT_TRUE(c.blob && c.valid);
    EXPECT_NEAR(a.blob_pixels, c.blob_pixels, 0.1 * c.blob_pixels);
    EXPECT_NEAR(a.blob_u, c.blob_u, 1.0);
    EXPECT_NEAR(a.blob_v, c.blob_v, 1.0);
    EXPECT_NEAR(a.distance_m, c.distance_m, 0.002);
    EXPECT_NEAR(a.blob_depth_pixels * 4, c.blob_depth_pixels, 0.1 * c.blob_depth_pixels);
  }
}
