// Perception against the rendered ground truth: random layouts, hard cases, determinism.
#include <cstdlib>

#include <gtest/gtest.h>

#include "surgauto/camera/frame_io.hpp"
#include "surgauto/camera/perceiver.hpp"
#include "surgauto/camera/percept_json.hpp"
#include "surgauto/camera/render.hpp"
#include "test_camera_layouts.hpp"

using namespace surgauto;
using namespace surgauto::camera;
using surgauto::camera::testing::board_text;
using surgauto::camera::testing::flat_ring_grasp;
using surgauto::camera::testing::random_board;

namespace {

int layout_count() {
  const char* env = std::getenv("SURGAUTO_CAMERA_LAYOUTS");
  return env ? std::max(1, std::atoi(env)) : 100;
}

struct Errors {
  double grasp = 0, centre = 0, peg = 0, axis_deg = 0;
};

// Renders the board, calibrates the pegs and perceives; checks every ring and peg.
Errors check_layout(const scene::Board& board, const RenderOptions& opt, double grasp_tol, double peg_tol,
                    const std::string& what) {
  SimScene sim;
  sim.board = board;
  const Frame f = render(sim, opt);
  Perceiver perceiver(board);
  const core::Percept cal = perceiver.calibrate(f);
  const core::Percept p = perceiver.perceive(f);
  Errors e;
  EXPECT_EQ(p.missing, 0u) << what << " flags " << percept_flag_names(p.missing);
  for (const auto& ring : board.rings) {
    const int c = static_cast<int>(ring.colour);
    const auto& got = p.rings[c];
    EXPECT_TRUE(got.found) << what << ": " << scene::colour_name(ring.colour) << " ring not found";
    if (!got.found) continue;
    EXPECT_EQ(got.colour, c) << what;
    const Eigen::Vector3d truth = flat_ring_grasp(ring.centre, ring.major_radius);
    const double err = (got.grasp - truth).norm();
    EXPECT_LT(err, grasp_tol) << what << ": " << scene::colour_name(ring.colour) << " grasp " << got.grasp.transpose()
                              << " truth " << truth.transpose();
    e.grasp = std::max(e.grasp, err);
    e.centre = std::max(e.centre, (got.centre - ring.centre).norm());
    e.axis_deg = std::max(e.axis_deg, std::acos(std::min(1.0, got.axis.dot(ring.axis))) * 180 / M_PI);
  }
  for (const auto& peg : board.pegs) {
    const int c = static_cast<int>(peg.colour);
    const auto& got = cal.pegs[c];
    EXPECT_TRUE(got.found && p.pegs[c].found) << what << ": " << scene::colour_name(peg.colour) << " peg not found";
    if (!got.found) continue;
    const Eigen::Vector3d truth = peg.base + Eigen::Vector3d(0, 0, peg.height);
    const double err = (got.top - truth).norm();
    EXPECT_LT(err, peg_tol) << what << ": " << scene::colour_name(peg.colour) << " peg top " << got.top.transpose();
    e.peg = std::max(e.peg, err);
  }
  return e;
}

void random_layouts(bool noise, double grasp_tol) {
  const int n = layout_count();
  Errors worst;
  for (int i = 0; i < n; ++i) {
    const scene::Board b = random_board(1000 + i, i % 4 == 3);
    RenderOptions opt = noise ? RenderOptions{} : RenderOptions::ideal();
    opt.seed = 77 + i;
    const Errors e = check_layout(b, opt, grasp_tol, 0.003, "layout seed " + std::to_string(1000 + i) + board_text(b));
    worst.grasp = std::max(worst.grasp, e.grasp);
    worst.centre = std::max(worst.centre, e.centre);
    worst.peg = std::max(worst.peg, e.peg);
    worst.axis_deg = std::max(worst.axis_deg, e.axis_deg);
    if (::testing::Test::HasFailure()) break;  // one failing layout printed is enough
  }
  std::printf("%d layouts (%s): worst grasp %.4f mm, centre %.4f mm, peg top %.4f mm, axis %.4f deg\n", n,
              noise ? "noise" : "ideal", 1000 * worst.grasp, 1000 * worst.centre, 1000 * worst.peg, worst.axis_deg);
}

}  // namespace

TEST(CameraPerceive, PaperBoard) {
  check_layout(scene::paper_board(), RenderOptions{}, 0.005, 0.003, "paper board");
}

TEST(CameraPerceive, RandomLayoutsIdealWithin2mm) { random_layouts(false, 0.002); }

TEST(CameraPerceive, RandomLayoutsNoisyWithin5mm) { random_layouts(true, 0.005); }

TEST(CameraPerceive, SameFrameSameBytes) {
  SimScene sim;
  sim.board = random_board(5);
  const Frame f = render(sim, RenderOptions{});
  Perceiver a(sim.board), b(sim.board);
  a.calibrate(f);
  b.calibrate(f);
  const std::string first = percept_json(a.perceive(f));
  EXPECT_EQ(first, percept_json(a.perceive(f)));  // same perceiver twice
  EXPECT_EQ(first, percept_json(b.perceive(f)));  // a second perceiver
  // A frame with other noise gives other numbers (the comparison can fail).
  RenderOptions other;
  other.seed = 2;
  EXPECT_NE(first, percept_json(a.perceive(render(sim, other))));
}

TEST(CameraPerceive, FrameTimeCarried) {
  SimScene sim;
  sim.board = scene::paper_board();
  RenderOptions opt;
  opt.time_ns = 123456;
  EXPECT_EQ(Perceiver(sim.board).perceive(render(sim, opt)).time_ns, 123456);
}

TEST(CameraPerceive, PegsNotCalibratedIsSaid) {
  SimScene sim;
  sim.board = scene::paper_board();
  const Frame f = render(sim, RenderOptions{});
  Perceiver p(sim.board);
  const core::Percept before = p.perceive(f);
  EXPECT_TRUE(before.has(core::kPerceptPegsNotCalibrated));
  EXPECT_EQ(before.peg_count(), 3);  // detected in the frame all the same
  p.calibrate(f);
  EXPECT_FALSE(p.perceive(f).has(core::kPerceptPegsNotCalibrated));
}

TEST(CameraPerceive, VoxelGridPipelineAgrees) {
  // The straightforward pipeline (VoxelGrid 5 mm over all pixels) finds the same rings.
  SimScene sim;
  sim.board = scene::paper_board();
  const Frame f = render(sim, RenderOptions{});
  PerceptionParams params;
  params.voxel_leaf = 0.005;
  Perceiver voxel(sim.board, params), stride(sim.board);
  const core::Percept a = voxel.calibrate(f), b = stride.calibrate(f);
  EXPECT_EQ(a.missing, 0u) << percept_flag_names(a.missing);
  for (int c = 0; c < 3; ++c) {
    ASSERT_TRUE(a.rings[c].found && b.rings[c].found);
    EXPECT_LT((a.rings[c].grasp - b.rings[c].grasp).norm(), 0.003) << c;
    EXPECT_LT((a.pegs[c].top - b.pegs[c].top).norm(), 0.003) << c;
  }
}

TEST(CameraPerceive, FromFilesSameAsInMemory) {
  // A frame written to files and read back (the way recorded frames come in) perceives the same.
  SimScene sim;
  sim.board = random_board(11);
  RenderOptions opt;
  opt.time_ns = 700;
  const Frame f = render(sim, opt);
  const std::string dir = std::string(SURGAUTO_BINARY_DIR) + "/test_camera_perceive/frame";
  write_frame(dir, f, PcdEncoding::kAscii);
  const Frame g = read_frame(dir);
  Perceiver a(sim.board), b(sim.board);
  a.calibrate(f);
  b.calibrate(g);
  EXPECT_EQ(percept_json(a.perceive(f)), percept_json(b.perceive(g)));
  EXPECT_EQ(b.perceive(g).time_ns, 700);
}
