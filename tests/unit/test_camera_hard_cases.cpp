// Hard cases: the percept says what is missing, never a crash.
#include <gtest/gtest.h>

#include "surgauto/camera/perceiver.hpp"
#include "surgauto/camera/percept_json.hpp"
#include "surgauto/camera/render.hpp"
#include "test_camera_layouts.hpp"

using namespace surgauto;
using namespace surgauto::camera;

namespace {

constexpr int kRed = 0, kGreen = 1, kBlue = 2;

core::Percept perceive_scene(const SimScene& sim, const scene::Board& expected, const GripperPose* gripper = nullptr,
                             RenderOptions opt = RenderOptions{}) {
  Perceiver p(expected);
  const Frame f = render(sim, opt);
  return p.perceive(f, gripper);
}

bool all_finite(const core::Percept& p) {
  for (const auto& r : p.rings)
    if (!r.centre.allFinite() || !r.axis.allFinite() || !r.grasp.allFinite() || !std::isfinite(r.fit_rms)) return false;
  for (const auto& g : p.pegs)
    if (!g.top.allFinite()) return false;
  return std::isfinite(p.tracking_distance_px);
}

}  // namespace

TEST(CameraHardCases, RingHiddenByTheGripper) {
  // The hand stands between the camera and the blue ring (on the line of sight to it).
  SimScene sim;
  sim.board = scene::paper_board();
  GripperPose g;
  g.tcp = {0.51, 0.0, 0.03};
  sim.gripper = g;
  const core::Percept p = perceive_scene(sim, sim.board, &g);
  EXPECT_FALSE(p.rings[kBlue].found);
  EXPECT_TRUE(p.has(core::kPerceptRingMissing));
  EXPECT_TRUE(p.rings[kRed].found);
  EXPECT_TRUE(p.rings[kGreen].found);
  EXPECT_TRUE(p.has(core::kPerceptRingPartial));  // red and green are half hidden
  EXPECT_FALSE(p.has(core::kPerceptUnknownObject)) << "the gripper's own points are filtered";
  EXPECT_TRUE(all_finite(p));
  // The partly hidden rings are still located well from their model.
  for (int c : {kRed, kGreen}) {
    const auto truth = camera::testing::flat_ring_grasp(sim.board.rings[c == kRed ? 0 : 2].centre, 0.03);
    EXPECT_LT((p.rings[c].grasp - truth).norm(), 0.005) << c;
  }
}

TEST(CameraHardCases, GripperNotFilteredIsAnUnknownObject) {
  SimScene sim;
  sim.board = scene::paper_board();
  GripperPose g;
  g.tcp = {0.55, 0.2, 0.05};
  sim.gripper = g;
  const core::Percept p = perceive_scene(sim, sim.board, nullptr);
  EXPECT_TRUE(p.has(core::kPerceptUnknownObject));
  EXPECT_EQ(p.ring_count(), 3);
}

TEST(CameraHardCases, RingMissing) {
  SimScene sim;
  sim.board = scene::paper_board();
  const scene::Board expected = sim.board;
  sim.board.rings.erase(sim.board.rings.begin() + 1);  // the blue ring is gone
  const core::Percept p = perceive_scene(sim, expected);
  EXPECT_FALSE(p.rings[kBlue].found);
  EXPECT_TRUE(p.rings[kRed].found && p.rings[kGreen].found);
  EXPECT_EQ(p.missing, static_cast<uint32_t>(core::kPerceptRingMissing | core::kPerceptPegsNotCalibrated))
      << percept_flag_names(p.missing);
}

TEST(CameraHardCases, ExtraObject) {
  SimScene sim;
  sim.board = scene::paper_board();
  Box box;
  box.centre = {0.55, 0.08, 0.02};
  box.half = {0.02, 0.02, 0.02};
  box.rgb = {120, 110, 100};
  sim.extras.push_back(box);
  const core::Percept p = perceive_scene(sim, sim.board);
  EXPECT_TRUE(p.has(core::kPerceptUnknownObject));
  EXPECT_EQ(p.ring_count(), 3);
  EXPECT_FALSE(p.has(core::kPerceptRingMissing));
}

TEST(CameraHardCases, ExtraObjectOfARingColourIsNotARing) {
  // A red box far from the red ring: not a torus, so the red ring stays the ring.
  SimScene sim;
  sim.board = scene::paper_board();
  Box box;
  box.centre = {0.62, 0.12, 0.025};  // bigger than the ring: more red points than it
  box.half = {0.025, 0.025, 0.025};
  box.rgb = scene::colour_rgb(scene::Colour::kRed);
  sim.extras.push_back(box);
  const core::Percept p = perceive_scene(sim, sim.board);
  EXPECT_TRUE(p.has(core::kPerceptUnknownObject));
  ASSERT_TRUE(p.rings[kRed].found);
  EXPECT_LT((p.rings[kRed].centre - sim.board.rings[0].centre).norm(), 0.005);
}

TEST(CameraHardCases, TwoRingsTouching) {
  SimScene sim;
  sim.board = scene::paper_board();
  // Blue ring moved against the red one: the tubes touch.
  sim.board.rings[1].centre = sim.board.rings[0].centre - Eigen::Vector3d(0, 2 * (0.03 + 0.006) - 0.0005, 0);
  const core::Percept p = perceive_scene(sim, sim.board);
  EXPECT_TRUE(p.has(core::kPerceptRingsTouching)) << percept_flag_names(p.missing);
  ASSERT_TRUE(p.rings[kRed].found && p.rings[kBlue].found);
  // Split by colour, each is still located.
  EXPECT_LT((p.rings[kRed].centre - sim.board.rings[0].centre).norm(), 0.005);
  EXPECT_LT((p.rings[kBlue].centre - sim.board.rings[1].centre).norm(), 0.005);
}

TEST(CameraHardCases, EmptyBoard) {
  SimScene sim;
  sim.board = scene::paper_board();
  const scene::Board expected = sim.board;
  sim.board.rings.clear();
  sim.board.pegs.clear();
  const core::Percept p = perceive_scene(sim, expected);
  EXPECT_EQ(p.ring_count(), 0);
  EXPECT_EQ(p.peg_count(), 0);
  EXPECT_TRUE(p.has(core::kPerceptRingMissing));
  EXPECT_TRUE(p.has(core::kPerceptPegMissing));
  EXPECT_FALSE(p.has(core::kPerceptNoTable));
  EXPECT_FALSE(p.has(core::kPerceptUnknownObject));
}

TEST(CameraHardCases, AllDepthMissing) {
  SimScene sim;
  sim.board = scene::paper_board();
  RenderOptions opt;
  opt.no_depth = true;
  const core::Percept p = perceive_scene(sim, sim.board, nullptr, opt);
  EXPECT_TRUE(p.has(core::kPerceptNoDepth));
  EXPECT_TRUE(p.has(core::kPerceptRingMissing));
  EXPECT_EQ(p.ring_count(), 0);
  EXPECT_TRUE(all_finite(p));
}

TEST(CameraHardCases, BlackColourImage) {
  SimScene sim;
  sim.board = scene::paper_board();
  Frame f = render(sim, RenderOptions{});
  std::fill(f.rgb.begin(), f.rgb.end(), 0);
  const core::Percept p = Perceiver(sim.board).perceive(f);
  EXPECT_TRUE(p.has(core::kPerceptNoColour));
  EXPECT_TRUE(p.has(core::kPerceptRingMissing));
  EXPECT_TRUE(p.has(core::kPerceptUnknownObject));  // the shapes are there, their colours are not
}

TEST(CameraHardCases, CameraLookingAway) {
  SimScene sim;
  sim.board = scene::paper_board();
  sim.board.camera.base_from_camera = scene::look_at({0.5, 0, 0.5}, {0.5, 0.0, 2.0}, Eigen::Vector3d::UnitX());
  const core::Percept p = perceive_scene(sim, sim.board);
  EXPECT_TRUE(p.has(core::kPerceptNoDepth));
}

TEST(CameraHardCases, MismatchedFrameArraysThrow) {
  Frame f;
  f.resize(64, 48);
  f.xyz.pop_back();
  EXPECT_THROW(Perceiver(scene::paper_board()).perceive(f), std::invalid_argument);
}

TEST(CameraHardCases, RandomGripperPositionsNeverCrash) {
  // Gripper anywhere over the board (self-filtered or not): finite percept, flags consistent.
  for (int i = 0; i < 20; ++i) {
    std::mt19937_64 gen(300 + i);
    std::uniform_real_distribution<double> ux(0.3, 0.7), uy(-0.25, 0.25), uz(0.02, 0.25), uyaw(-1.5, 1.5);
    SimScene sim;
    sim.board = camera::testing::random_board(400 + i);
    GripperPose g;
    g.tcp = {ux(gen), uy(gen), uz(gen)};
    g.yaw = uyaw(gen);
    sim.gripper = g;
    const core::Percept p = perceive_scene(sim, sim.board, i % 2 ? &g : nullptr);
    EXPECT_TRUE(all_finite(p)) << i;
    for (int c = 0; c < 3; ++c)
      if (!p.rings[c].found) {
        EXPECT_TRUE(p.has(core::kPerceptRingMissing)) << i;
      }
  }
}

TEST(CameraHardCases, RingPlacedOnItsPeg) {
  // After a transfer the ring lies around its peg: still a ring, the peg still calibrated.
  SimScene sim;
  sim.board = scene::paper_board();
  Perceiver p(sim.board);
  p.calibrate(render(sim, RenderOptions{}));
  const auto& peg = sim.board.pegs[0];  // red
  sim.board.rings[0].centre = peg.base + Eigen::Vector3d(0.004, -0.003, sim.board.rings[0].minor_radius);
  const core::Percept q = p.perceive(render(sim, RenderOptions{}));
  EXPECT_EQ(q.missing, 0u) << percept_flag_names(q.missing);
  ASSERT_TRUE(q.rings[kRed].found);
  EXPECT_LT((q.rings[kRed].centre - sim.board.rings[0].centre).norm(), 0.005);
  EXPECT_TRUE(q.pegs[kRed].found);
}

TEST(CameraHardCases, HighResolutionFrame) {
  SimScene sim;
  sim.board = scene::paper_board();
  auto& c = sim.board.camera;
  c.width = 1280;
  c.height = 720;
  c.fx = c.fy = 922;
  c.cx = 640;
  c.cy = 360;
  const Frame f = render(sim, RenderOptions{});
  Perceiver p(sim.board);
  const core::Percept q = p.calibrate(f);
  EXPECT_EQ(q.missing, 0u) << percept_flag_names(q.missing);
  for (const auto& r : sim.board.rings) {
    const auto& got = q.rings[static_cast<int>(r.colour)];
    ASSERT_TRUE(got.found);
    EXPECT_LT((got.grasp - camera::testing::flat_ring_grasp(r.centre, r.major_radius)).norm(), 0.005);
  }
}
