// The camera stage of the closed loop: schedule of full perception vs tracking, the fallen ring
// found on the frame tracking is lost, determinism.
#include <gtest/gtest.h>

#include "surgauto/camera/camera_stage.hpp"
#include "surgauto/camera/grasp_candidates.hpp"
#include "surgauto/camera/simulated_camera.hpp"
#include "surgauto/camera/percept_json.hpp"
#include "surgauto/camera/render.hpp"

using namespace surgauto;
using namespace surgauto::camera;

namespace {

constexpr int kRed = 0;

// Frame k of a carry of the red ring along +x at 1 cm per frame (33 ms apart); from frame
// `fall_at` on, the ring lies on the table where it fell.
Frame carry_frame(int k, int fall_at, Eigen::Vector3d* fallen_centre = nullptr) {
  SimScene sim;
  sim.board = scene::paper_board();
  GripperPose g;
  g.tcp = {0.40 + 0.01 * k, 0.2, 0.14};
  g.opening = 0.012;
  sim.gripper = g;
  auto& ring = sim.board.rings[0];
  if (k < fall_at) {
    ring.centre = held_ring_centre(g, ring.major_radius, -1);
  } else {
    GripperPose at_fall = g;
    at_fall.tcp.x() = 0.40 + 0.01 * fall_at;
    ring.centre = held_ring_centre(at_fall, ring.major_radius, -1);
    ring.centre.z() = ring.minor_radius;
    sim.gripper->opening = 0.0;
    if (fallen_centre) *fallen_centre = ring.centre;
  }
  RenderOptions opt;
  opt.seed = 100 + k;
  opt.time_ns = 33 * k;
  return render(sim, opt);
}

GripperPose gripper_at(int k) {
  GripperPose g;
  g.tcp = {0.40 + 0.01 * k, 0.2, 0.14};
  g.opening = 0.012;
  return g;
}

}  // namespace

TEST(CameraStage, ScheduleTrackingAndTheFallenRing) {
  SimScene board_only;
  board_only.board = scene::paper_board();
  CameraStage stage(board_only.board, PerceptionParams{}, 5);
  const core::Percept& cal = stage.calibrate(render(board_only, RenderOptions{}));
  EXPECT_EQ(cal.peg_count(), 3);
  const int fall_at = 7;
  for (int k = 0; k < 10; ++k) {
    Eigen::Vector3d fallen;
    const Frame f = carry_frame(k, fall_at, &fallen);
    const GripperPose g = gripper_at(k);
    const core::Percept& p = stage.step(f, &g, kRed);
    EXPECT_EQ(p.time_ns, 33 * k);
    EXPECT_EQ(p.peg_count(), 3);
    if (k < fall_at) {
      EXPECT_TRUE(p.tracking_valid) << k;
      EXPECT_EQ(stage.last_was_full(), (k + 1) % 5 == 0) << k;  // calibrate() counted as frame 0
      EXPECT_EQ(p.scene_time_ns, k >= 4 ? 33 * 4 : 0) << k;  // the calibration frame (t = 0), then frame 4
    } else if (k == fall_at) {
      EXPECT_FALSE(p.tracking_valid);
      EXPECT_TRUE(p.has(core::kPerceptTrackingLost));
      EXPECT_TRUE(stage.last_was_full()) << "lost: perceived at once";
      EXPECT_EQ(p.scene_time_ns, 33 * k);
      ASSERT_TRUE(p.rings[kRed].found);
      EXPECT_LT((p.rings[kRed].centre - fallen).norm(), 0.005) << "the fallen ring, where it fell";
    } else {
      EXPECT_FALSE(p.tracking_valid);
    }
  }
}

TEST(CameraStage, SameFramesSameBytes) {
  SimScene board_only;
  board_only.board = scene::paper_board();
  const Frame cal = render(board_only, RenderOptions{});
  CameraStage a(board_only.board), b(board_only.board);
  a.calibrate(cal);
  b.calibrate(cal);
  for (int k = 0; k < 6; ++k) {
    const Frame f = carry_frame(k, 4);
    const GripperPose g = gripper_at(k);
    EXPECT_EQ(percept_json(a.step(f, &g, kRed)), percept_json(b.step(f, &g, kRed))) << k;
  }
}

TEST(CameraStage, NoTrackingWithoutAHeldRing) {
  SimScene board_only;
  board_only.board = scene::paper_board();
  CameraStage stage(board_only.board, PerceptionParams{}, 3);
  stage.calibrate(render(board_only, RenderOptions{}));
  const core::Percept& p = stage.step(render(board_only, RenderOptions{}), nullptr, core::kColourNone);
  EXPECT_EQ(p.tracked_colour, core::kColourNone);
  EXPECT_FALSE(p.has(core::kPerceptTrackingLost));
  EXPECT_EQ(p.ring_count(), 3);
  stage.request_full();
  stage.step(render(board_only, RenderOptions{}), nullptr, core::kColourNone);
  EXPECT_TRUE(stage.last_was_full());
}

// SimulatedCamera renders only what is read (the stride grid, the tracking box at the tracking
// stride) into frames it keeps from frame to frame; a CameraStage fed with complete fresh frames
// of the same seeds gives the same percepts byte for byte: no pixel of an older frame is read.
// A carry at 2 cm per frame (the window moves), frames without tracking, a fall (the tracking loss
// re-perceives at once).
TEST(CameraStage, SimulatedCameraReadsOnlyWhatItRenders) {
  const scene::Board board = scene::paper_board();
  const uint64_t seed = 5;
  const int full_every = 4;
  SimulatedCamera cam(board, seed, full_every);
  CameraStage ref(board, PerceptionParams{}, full_every);
  bool ref_calibrated = false;
  int tracked = 0, compared = 0;
  for (int k = 0; k < 16; ++k) {
    SceneSnapshot snap;
    snap.time_ns = 33'000'000LL * k;
    snap.ring_count = static_cast<int>(board.rings.size());
    for (int r = 0; r < snap.ring_count; ++r) snap.rings[static_cast<std::size_t>(r)] = board.rings[static_cast<std::size_t>(r)];
    GripperPose g;
    g.tcp = {0.36 + 0.02 * k, 0.2 - 0.01 * k, 0.14};
    g.opening = 0.012;
    auto& ring = snap.rings[0];
    const int fall_at = 11;
    if (k >= 2 && k < fall_at) ring.centre = held_ring_centre(g, ring.major_radius, -1);
    if (k >= fall_at) {
      GripperPose at = g;
      at.tcp = {0.36 + 0.02 * fall_at, 0.2 - 0.01 * fall_at, 0.14};
      ring.centre = held_ring_centre(at, ring.major_radius, -1);
      ring.centre.z() = ring.minor_radius;
      g.opening = 0.0;
    }
    snap.gripper = g;
    snap.track_colour = (k >= 2 && k != 6) ? kRed : core::kColourNone;  // frame 6: nothing asked
    core::Percept got;
    const bool has = cam.frame(snap, k, got);
    // The reference: every pixel rendered, into a new frame.
    SimScene sim;
    sim.board = board;
    sim.board.rings.assign(snap.rings.begin(), snap.rings.begin() + snap.ring_count);
    sim.gripper = g;
    RenderOptions ro;
    ro.seed = seed * 1000003ull + static_cast<uint64_t>(k);
    ro.time_ns = snap.time_ns;
    const bool tracking = snap.track_colour != core::kColourNone;
    core::Percept want;
    bool want_has = true;
    if (!ref_calibrated) {
      want = ref.calibrate(render(sim, ro), &g);
      ref_calibrated = true;
    } else if (!(ref.full_due() || tracking)) {
      ref.skip();
      want_has = false;
    } else {
      want = ref.step(render(sim, ro), &g, snap.track_colour);
    }
    ASSERT_EQ(has, want_has) << k;
    if (!has) continue;
    add_grasp_candidates(want);
    EXPECT_EQ(percept_json(got), percept_json(want)) << "frame " << k;
    ++compared;
    tracked += got.tracked_colour == kRed ? 1 : 0;
    if (k == fall_at) {
      EXPECT_FALSE(got.tracking_valid);
    }
    if (k >= 2 && k < fall_at && tracking) {
      EXPECT_TRUE(got.tracking_valid) << k;
    }
  }
  EXPECT_GE(compared, 14);
  EXPECT_GE(tracked, 12);
  EXPECT_EQ(cam.track_stride(), 2);
}

// Pegs are calibrated with the gripper in view, unless its image overlaps a peg's (the top may be
// behind the hand). Under a camera 0.62 m over the board, the arm's column above a hand at 0.4 m
// reaches above the camera: that part hides nothing and must not make every peg "behind the hand"
// (it did: every peg was refused, the percept still said none was missing, and the loop stopped
// with peg_not_found on a board it saw whole).
TEST(CameraStage, OverheadCameraCalibratesPegsBesideTheArmAndRefusesThoseUnderIt) {
  SimScene sim;
  sim.board = scene::paper_board();
  sim.board.pegs[0].base = {0.398, -0.015, 0.0};
  sim.board.pegs[1].base = {0.326, -0.130, 0.0};
  sim.board.pegs[2].base = {0.519, 0.081, 0.0};
  sim.board.camera.look({0.437, 0.166, 0.621}, {0.5, 0.0, 0.0});
  for (const auto& [tcp, hidden] : std::vector<std::pair<Eigen::Vector3d, int>>{
           {{0.30, -0.25, 0.40}, -1}, {{0.30, 0.25, 0.40}, -1}, {{0.398, -0.015, 0.30}, 0}}) {
    GripperPose g;
    g.tcp = tcp;
    g.opening = 0.08;
    sim.gripper = g;
    RenderOptions ro;
    ro.seed = 5;
    CameraStage stage(sim.board, PerceptionParams{}, 6);
    const core::Percept& p = stage.calibrate(render(sim, ro), &g);
    // Beside the pegs: every peg. Over one (the hand 0.2 m across may hide a neighbour too): not that one.
    for (int k = 0; k < 3; ++k) {
      const auto c = static_cast<std::size_t>(sim.board.pegs[static_cast<std::size_t>(k)].colour);
      if (hidden < 0 || k == hidden) {
        EXPECT_EQ(p.pegs[c].found, hidden < 0) << "gripper at " << tcp.transpose() << ", peg " << k;
      }
    }
    EXPECT_EQ((p.missing & core::kPerceptPegMissing) != 0, hidden >= 0) << tcp.transpose();
  }
}
