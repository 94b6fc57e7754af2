// Perception from any viewpoint of the Monte Carlo sector (azimuth +-120 deg from +x, elevation
// 25-90 deg, 0.5-1.0 m from the board centre): random layouts (rings of random sizes flat,
// threaded on their peg, beside it, held in the gripper; an open gripper hovering) seen from random
// viewpoints, ideal and with the D415 noise model, against the rendered ground truth:
//   grasp point within 5 mm, calibrated peg tops within 3 mm, the core's ring-on-peg verdict
//   (|centre - peg top| in the table plane <= 12 mm and centre below the top) right for every
//   threaded and beside ring, tracking valid while the ring is held and lost on the frame it falls.
// Seed and count: SURGAUTO_CAMERA_SECTOR_SEED (default 1), SURGAUTO_CAMERA_SECTOR_CASES (default
// 300 per test), SURGAUTO_CAMERA_SECTOR_FIRST (first case index, to replay one); a failure prints
// the case (viewpoint and layout) with the line that replays it. The figures in docs/camera.md
// come from SURGAUTO_CAMERA_SECTOR_CASES=5000.
#include <array>
#include <cstdio>
#include <map>

#include <gtest/gtest.h>

#include "surgauto/camera/perceiver.hpp"
#include "surgauto/camera/percept_json.hpp"
#include "surgauto/camera/render.hpp"
#include "test_camera_sector.hpp"

using namespace surgauto;
using namespace surgauto::camera;
using namespace surgauto::camera::testing;

namespace {

constexpr double kOnPegRadius = 0.012;  // core::ControllerConfig::on_peg_radius (default)
constexpr double kVisible = 0.5;        // rings and peg tops at least this visible are checked

struct SectorRun {
  uint64_t seed = env_u64("SURGAUTO_CAMERA_SECTOR_SEED", 1);
  int first = env_int("SURGAUTO_CAMERA_SECTOR_FIRST", 0);
  int count = env_int("SURGAUTO_CAMERA_SECTOR_CASES", 300);
};

struct Stats {
  std::map<std::string, std::vector<double>> err;  // name -> errors, m (or deg)
  int verdicts = 0, verdicts_wrong = 0, rings_checked = 0, rings_missed = 0, pegs_checked = 0;
  int cases = 0, partial_seen = 0, unknown_flags = 0;
  void print(const char* what) const {
    std::printf("%s: %d cases, %d rings checked (%d missed), %d peg tops, %d verdicts (%d wrong), %d with unknown_object\n",
                what, cases, rings_checked, rings_missed, pegs_checked, verdicts, verdicts_wrong, unknown_flags);
    for (const auto& [name, v] : err) {
      const Spread s = spread(v);
      const bool deg = name.find("deg") != std::string::npos;
      const double k = deg ? 1.0 : 1000.0;
      std::printf("  %-22s n %5zu  median %7.3f  p99 %7.3f  worst %7.3f %s\n", name.c_str(), s.n, k * s.median, k * s.p99,
                  k * s.worst, deg ? "deg" : "mm");
    }
  }
};

bool on_peg(const Eigen::Vector3d& centre, const Eigen::Vector3d& peg_top) {
  return (centre - peg_top).head<2>().norm() <= kOnPegRadius && centre.z() < peg_top.z();
}

// One case: calibrate on the start frame, perceive the case's frame, check everything checkable.
void check_case(const SectorCase& c, bool noise, Stats& st) {
  const std::string what = case_text(c) + (noise ? "  (noise)\n" : "  (ideal)\n");
  const int stride = 2;  // what perception reads at 640x480 (and what the loop renders)
  RenderOptions opt = noise ? RenderOptions{} : RenderOptions::ideal();
  opt.stride = stride;
  opt.seed = case_seed(c.seed, c.index) | 1;
  const Frame calib = render(c.calib, opt);
  opt.seed += 2;
  const Frame frame = render(c.scene, opt);
  Perceiver perceiver(c.scene.board);
  const core::Percept cal = perceiver.calibrate(calib);
  const core::Percept p = perceiver.perceive(frame, c.gripper ? &*c.gripper : nullptr);
  ++st.cases;
  if (p.has(core::kPerceptUnknownObject)) {
    ++st.unknown_flags;
    if (std::getenv("SURGAUTO_CAMERA_SECTOR_VERBOSE")) std::printf("unknown_object in case %d\n", c.index);
  }
  const auto& board = c.scene.board;
  // Peg tops from the calibration.
  for (std::size_t k = 0; k < board.pegs.size(); ++k) {
    const auto& peg = board.pegs[k];
    const int col = static_cast<int>(peg.colour);
    if (peg_top_visible_fraction(c.calib, k) < kVisible) continue;
    ++st.pegs_checked;
    const auto& got = cal.pegs[col];
    EXPECT_TRUE(got.found) << scene::colour_name(peg.colour) << " peg not found\n" << what;
    if (!got.found) continue;
    const Eigen::Vector3d truth = peg.base + Eigen::Vector3d(0, 0, peg.height);
    const double e = (got.top - truth).norm();
    st.err["peg top"].push_back(e);
    EXPECT_LE(e, 0.003) << scene::colour_name(peg.colour) << " peg top " << got.top.transpose() << " truth "
                        << truth.transpose() << "\n" << what;
  }
  // Rings.
  for (std::size_t k = 0; k < board.rings.size(); ++k) {
    const auto& ring = board.rings[k];
    const int col = static_cast<int>(ring.colour);
    const RingState s = c.state[k];
    const double vis = ring_visible_fraction(c.scene, k, stride);
    const auto& got = p.rings[col];
    if (vis < kVisible) {
      if (got.found) ++st.partial_seen;
      continue;
    }
    ++st.rings_checked;
    if (!got.found) ++st.rings_missed;
    EXPECT_TRUE(got.found) << scene::colour_name(ring.colour) << " ring (" << state_name(s) << ", " << vis
                           << " visible) not found, flags " << percept_flag_names(p.missing) << "\n" << what;
    if (!got.found) continue;
    const double ec = (got.centre - ring.centre).norm();
    const std::string cat = state_name(s);
    st.err["centre " + cat].push_back(ec);
    st.err["axis deg"].push_back(std::acos(std::clamp(got.axis.dot(ring.axis.normalized()), -1.0, 1.0)) * 180 / M_PI);
    if (s == RingState::kHeld) continue;  // in the air: tracking's business; centre reported above
    const Eigen::Vector3d truth = flat_ring_grasp(ring.centre, ring.major_radius);
    const double eg = (got.grasp - truth).norm();
    st.err["grasp " + cat].push_back(eg);
    EXPECT_LE(eg, 0.005) << scene::colour_name(ring.colour) << " ring (" << cat << ", " << vis << " visible) grasp "
                         << got.grasp.transpose() << " truth " << truth.transpose() << ", centre "
                         << got.centre.transpose() << "\n" << what;
    if (s == RingState::kThreaded || s == RingState::kBeside) {
      const auto& peg = cal.pegs[col];
      if (!peg.found) continue;  // reported above
      ++st.verdicts;
      const bool verdict = on_peg(got.centre, peg.top);
      if (verdict != (s == RingState::kThreaded)) ++st.verdicts_wrong;
      EXPECT_EQ(verdict, s == RingState::kThreaded)
          << scene::colour_name(ring.colour) << " ring " << cat << " (offset " << c.offset[k] << ") judged "
          << (verdict ? "on" : "off") << " its peg: centre " << got.centre.transpose() << ", peg top "
          << peg.top.transpose() << "\n" << what;
    }
  }
}

void run_cases(bool noise) {
  const SectorRun run;
  Stats st;
  for (int i = run.first; i < run.first + run.count; ++i) {
    check_case(sector_case(run.seed, i), noise, st);
    if (::testing::Test::HasFailure() && run.count > 1 && std::getenv("SURGAUTO_CAMERA_SECTOR_ALL") == nullptr) {
      std::printf("stopped at the first failing case (SURGAUTO_CAMERA_SECTOR_ALL=1 runs them all)\n");
      break;
    }
  }
  st.print(noise ? "noise" : "ideal");
}

}  // namespace

TEST(CameraSector, RingsAndPegsRightFromAnyViewpointIdeal) { run_cases(false); }

TEST(CameraSector, RingsAndPegsRightFromAnyViewpointWithNoise) { run_cases(true); }

// Tracking of the held ring over the sector: the gripper carries it 1 cm per frame for 4 frames
// (rendered as the loop renders a tracking frame: the perceiver's tracking_box() at its
// track_stride, 2 at 640x480 by default; `track_stride` 1 reads every pixel), tracking valid on
// every one; then the ring lies on the table
// under where it was held (within 2 cm) and the fingers are closed on nothing: lost on that very
// frame, whenever the camera can tell, i.e. the ring was in view just before or is in view after
// (from above, the hand can hide a ring held under it and the same ring fallen straight down;
// those falls are counted and printed, not failed).
void run_tracking(bool noise, int track_stride = 0) {
  const SectorRun run;
  int cases = 0, held_frames = 0, held_valid = 0, held_hidden = 0, falls = 0, observable = 0, lost_pose = 0,
      ambiguous_lost_pose = 0, fallen_in_view = 0, lost_in_view = 0, held_in_view_only = 0, lost_held_in_view = 0,
      skipped = 0;
  std::vector<double> dist_held;
  int read_stride = 0;
  for (int i = run.first; i < run.first + run.count; ++i) {
    const SectorCase c = sector_case(run.seed, i, {}, true);
    std::size_t held = c.scene.board.rings.size();
    for (std::size_t k = 0; k < c.state.size(); ++k)
      if (c.state[k] == RingState::kHeld) held = k;
    if (held == c.scene.board.rings.size()) {
      ++skipped;  // no room to hold a ring in view from this viewpoint
      continue;
    }
    ++cases;
    const std::string what = case_text(c) + (noise ? "  (noise)\n" : "  (ideal)\n");
    const int colour = static_cast<int>(c.scene.board.rings[held].colour);
    const double R = c.scene.board.rings[held].major_radius;
    PerceptionParams params;
    params.track_stride = track_stride;
    Perceiver perceiver(c.scene.board, params);
    const double min_area = perceiver.params().track_min_blob_area;
    read_stride = perceiver.track_stride(c.scene.board.camera.width);
    RenderOptions copt = noise ? RenderOptions{} : RenderOptions::ideal();
    copt.stride = 2;
    copt.seed = case_seed(c.seed, c.index) | 1;
    perceiver.calibrate(render(c.calib, copt));
    std::mt19937_64 gen(case_seed(c.seed, c.index) ^ 0x7ACC);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    const double heading = 2 * M_PI * u01(gen);
    SimScene sim = c.scene;
    GripperPose g = *c.gripper;
    auto window = [&](const SimScene& s, uint64_t seed) {  // as SimulatedCamera renders it
      RenderOptions o = noise ? RenderOptions{} : RenderOptions::ideal();
      o.seed = seed;
      o.stride = perceiver.track_stride(s.board.camera.width);
      if (!perceiver.tracking_box(s.board.camera, g.tcp, colour, o.roi_u0, o.roi_v0, o.roi_u1, o.roi_v1)) {
        o.roi_u0 = o.roi_v0 = 0;
        o.roi_u1 = o.roi_v1 = 1;
      }
      return o;
    };
    // What a camera could tell is judged on every pixel of the window, whatever tracking reads.
    auto every_pixel = [](RenderOptions o) {
      o.stride = 1;
      return o;
    };
    double last_visible = 0;
    for (int k = 0; k < 4; ++k) {
      GripperPose next = g;
      next.tcp += 0.01 * Eigen::Vector3d(std::cos(heading), std::sin(heading), 0);
      double u, v;
      if (project(sim.board.camera, next.tcp, u, v) && u > 20 && v > 20 && u < 620 && v < 460) g = next;
      sim.gripper = g;
      sim.board.rings[held].centre = held_ring_centre(g, R, -1);
      const RenderOptions o = window(sim, copt.seed + 10 + k);
      const Frame wf = render(sim, o);
      const TrackResult r = perceiver.track(wf, g.tcp, colour);
      const TrackResult rg = perceiver.track(wf, g, colour);
      EXPECT_TRUE(rg.valid) << "held, frame " << k << ": tracking with the gripper pose not valid\n" << what;
      last_visible = ring_visible_area(sim, held, every_pixel(o));
      ++held_frames;
      held_valid += r.valid ? 1 : 0;
      held_hidden += r.hidden ? 1 : 0;
      if (r.blob) dist_held.push_back(r.distance_m);
      EXPECT_TRUE(r.valid) << "held, frame " << k << ": tracking not valid (blob " << r.blob << ", " << r.blob_pixels
                           << " px, " << r.blob_depth_pixels << " with depth, " << r.distance_m << " m, "
                           << r.distance_px << " px from the TCP at (" << g.tcp.transpose() << "); empty probes "
                           << r.empty_probes << ", seen elsewhere " << r.seen_elsewhere << "; visible ring area "
                           << last_visible / min_area << " x the minimum)\n" << what;
    }
    // The fall: the ring lies on the table under where it was held (within 2 cm), clear of the rest.
    SimScene fallen = sim;
    fallen.gripper->opening = 0.0;
    bool placed = false;
    for (int attempt = 0; attempt < 50 && !placed; ++attempt) {
      auto& ring = fallen.board.rings[held];
      ring.centre = held_ring_centre(g, R, -1);
      ring.centre += Eigen::Vector3d(0.04 * u01(gen) - 0.02, 0.04 * u01(gen) - 0.02, 0);
      ring.centre.z() = c.scene.board.table_height + ring.minor_radius;
      placed = true;
      for (std::size_t k = 0; k < fallen.board.rings.size(); ++k)
        if (k != held)
          placed = placed && (fallen.board.rings[k].centre - ring.centre).head<2>().norm() >
                                 fallen.board.rings[k].major_radius + fallen.board.rings[k].minor_radius + R + ring.minor_radius;
      for (const auto& p : fallen.board.pegs)
        placed = placed && (p.base - ring.centre).head<2>().norm() > R + ring.minor_radius + p.radius;
    }
    if (!placed) continue;
    const RenderOptions o = window(fallen, copt.seed + 99);
    const Frame wf = render(fallen, o);
    const TrackResult r = perceiver.track(wf, g.tcp, colour);
    const TrackResult rg = perceiver.track(wf, *fallen.gripper, colour);
    // What a camera could tell: the fallen ring in view, or the ring in view where it was held
    // wherever along the fingers it hung (the pose does not say on which side of them).
    SimScene other = sim;
    other.board.rings[held].centre = held_ring_centre(g, R, +1);
    const double after = ring_visible_area(fallen, held, every_pixel(o));
    const double other_side = ring_visible_area(other, held, every_pixel(o));
    const bool seen_after = after >= 2 * min_area;
    // (Where it was held, enough of it for a few of the 32 probes round it to fall on it.)
    const bool seen_held = last_visible >= 3 * min_area && other_side >= 3 * min_area;
    ++falls;
    const std::string detail = " (blob " + std::to_string(r.blob) + ", " + std::to_string(r.distance_m) +
                               " m from the TCP, empty probes " + std::to_string(r.empty_probes) + " / " +
                               std::to_string(rg.empty_probes) + "; visible ring area held " +
                               std::to_string(last_visible / min_area) + " (other side " +
                               std::to_string(other_side / min_area) + "), fallen " + std::to_string(after / min_area) +
                               " x the minimum)\n";
    if (seen_after || seen_held) {
      ++observable;
      lost_pose += rg.valid ? 0 : 1;
      EXPECT_FALSE(rg.valid) << "fallen: tracking with the gripper pose still valid" << detail << what;
    } else {
      ambiguous_lost_pose += rg.valid ? 0 : 1;
    }
    if (seen_after) {
      ++fallen_in_view;
      lost_in_view += r.valid ? 0 : 1;
      EXPECT_FALSE(r.valid) << "fallen in view: tracking still valid" << detail << what;
    } else if (seen_held) {
      ++held_in_view_only;
      lost_held_in_view += r.valid ? 0 : 1;
    }
    if (::testing::Test::HasFailure() && run.count > 1 && std::getenv("SURGAUTO_CAMERA_SECTOR_ALL") == nullptr) break;
  }
  const Spread h = spread(dist_held);
  std::printf("tracking (%s, read every %d px): %d cases (%d without room to hold a ring in view)\n"
              "  held: %d/%d frames valid, %d of them with the ring hidden by the gripper; blob to TCP median %.1f mm, "
              "worst %.1f mm (threshold %.1f mm)\n"
              "  %d falls, %d observable (the fallen ring in view, or the ring in view however it was held):\n"
              "    with the gripper pose: lost at once %d/%d (and %d of the %d others)\n"
              "    TCP only: fallen ring in view: lost at once %d/%d; only the held ring was in view: %d/%d\n",
              noise ? "noise" : "ideal", read_stride, cases, skipped, held_valid, held_frames, held_hidden, 1000 * h.median,
              1000 * h.worst, 1000 * PerceptionParams{}.track_threshold_m, falls, observable, lost_pose, observable,
              ambiguous_lost_pose, falls - observable, lost_in_view, fallen_in_view, lost_held_in_view,
              held_in_view_only);
}

TEST(CameraSector, TrackingValidWhileHeldAndLostWhenItFallsIdeal) { run_tracking(false); }

TEST(CameraSector, TrackingValidWhileHeldAndLostWhenItFallsWithNoise) { run_tracking(true); }

// The same reading every pixel (the tracking stride of 1 that the loop used before).
TEST(CameraSector, TrackingValidWhileHeldAndLostWhenItFallsWithNoiseEveryPixel) { run_tracking(true, 1); }

// Colour of every ring pixel from every viewpoint, with the colour noise, by how obliquely the
// pixel sees the tube (the renderer shades 0.35 + 0.65 cos(incidence): a grazing pixel has a third
// of the light of one facing the camera): at least 99.5 % of the pixels of each incidence band
// classified as the ring's colour, none as another task colour.
TEST(CameraSector, ColourOfRingPixelsHoldsAtGrazingIncidence) {
  const SectorRun run;
  std::array<int, 4> total{}, right{}, wrong{};  // bands of cos(incidence): < 0.25, < 0.5, < 0.75, <= 1
  const ColourThresholds thresholds;
  for (int i = run.first; i < run.first + std::max(1, run.count / 4); ++i) {
    const SectorCase c = sector_case(run.seed, i);
    RenderOptions ideal = RenderOptions::ideal();
    ideal.stride = 2;
    RenderOptions noisy = RenderOptions{};
    noisy.stride = 2;
    noisy.seed = case_seed(c.seed, c.index) | 1;
    noisy.missing_fraction = 0.0;
    const Frame g = render(c.scene, ideal), f = render(c.scene, noisy);
    const auto& cam = c.scene.board.camera;
    const Eigen::Matrix3d rot = cam.base_from_camera.linear();
    const Eigen::Vector3d eye = cam.base_from_camera.translation();
    for (std::size_t px = 0; px < g.pixels(); ++px) {
      if (!g.has_depth(px)) continue;
      const Eigen::Vector3d p = rot * Eigen::Vector3d(g.xyz[3 * px], g.xyz[3 * px + 1], g.xyz[3 * px + 2]) + eye;
      for (const auto& ring : c.scene.board.rings) {
        const Eigen::Vector3d q = p - ring.centre;
        const Eigen::Vector3d a = ring.axis.normalized();
        const double h = q.dot(a);
        const Eigen::Vector3d radial = q - h * a;
        const double rho = radial.norm();
        if (std::abs(std::hypot(rho - ring.major_radius, h) - ring.minor_radius) > 2e-5) continue;
        const Eigen::Vector3d normal = (q - ring.major_radius * radial / rho).normalized();
        const double cosine = std::abs(normal.dot((p - eye).normalized()));
        const int band = std::min(3, static_cast<int>(cosine * 4));
        const int got = classify_colour(f.rgb[3 * px], f.rgb[3 * px + 1], f.rgb[3 * px + 2], thresholds);
        ++total[band];
        right[band] += got == static_cast<int>(ring.colour) ? 1 : 0;
        wrong[band] += got >= 0 && got != static_cast<int>(ring.colour) ? 1 : 0;
        break;
      }
    }
  }
  for (int b = 0; b < 4; ++b) {
    std::printf("cos(incidence) %.2f-%.2f: %d ring pixels, %.3f %% the ring's colour, %d another task colour\n", 0.25 * b,
                0.25 * (b + 1), total[b], total[b] ? 100.0 * right[b] / total[b] : 0.0, wrong[b]);
    ASSERT_GT(total[b], 100) << "band " << b;
    EXPECT_GE(right[b], 0.995 * total[b]) << "band " << b;
    EXPECT_EQ(wrong[b], 0) << "band " << b;
  }
}

// Not a check: prints one case's segments, rings and pegs (SURGAUTO_CAMERA_SECTOR_FIRST picks it;
// NOISE=1 with the noise model, CALIB=1 the calibration frame), for looking into a failure:
//   test_camera_sector --gtest_also_run_disabled_tests --gtest_filter=*PrintOneCase
TEST(CameraSector, DISABLED_PrintOneCase) {
  const SectorRun run;
  const SectorCase c = sector_case(run.seed, run.first);
  std::printf("%s", case_text(c).c_str());
  const bool noise = std::getenv("NOISE") != nullptr;
  RenderOptions opt = noise ? RenderOptions{} : RenderOptions::ideal();
  opt.stride = 2;
  opt.seed = case_seed(c.seed, c.index) | 1;
  const Frame calib = render(c.calib, opt);
  opt.seed += 2;
  const Frame frame = render(c.scene, opt);
  Perceiver perceiver(c.scene.board);
  Segmentation seg;
  const bool use_calib = std::getenv("CALIB") != nullptr;
  const core::Percept cal = perceiver.calibrate(calib, use_calib ? &seg : nullptr);
  const core::Percept p = perceiver.perceive(frame, c.gripper ? &*c.gripper : nullptr, use_calib ? nullptr : &seg);
  const Frame& f = use_calib ? calib : frame;
  const Eigen::Matrix3d rot = f.camera.base_from_camera.linear();
  const Eigen::Vector3d eye = f.camera.base_from_camera.translation();
  for (const auto& s : seg.segments) {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo, mean = Eigen::Vector3d::Zero();
    for (auto i : s.pixels) {
      const Eigen::Vector3d q = rot * Eigen::Vector3d(f.xyz[3 * i], f.xyz[3 * i + 1], f.xyz[3 * i + 2]) + eye;
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
      mean += q / s.pixels.size();
    }
    std::printf("segment kind %d colour %d n %zu mean (%.4f %.4f %.4f) lo (%.4f %.4f %.4f) hi (%.4f %.4f %.4f)\n", s.kind,
                s.colour, s.pixels.size(), mean.x(), mean.y(), mean.z(), lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z());
  }
  for (int k = 0; k < 4; ++k) {
    if (cal.pegs[k].found) std::printf("cal peg %d top %s\n", k, ::testing::PrintToString(cal.pegs[k].top.transpose()).c_str());
    if (p.rings[k].found)
      std::printf("ring %d centre %.4f %.4f %.4f axis %.3f %.3f %.3f pts %d rms %.5f\n", k, p.rings[k].centre.x(),
                  p.rings[k].centre.y(), p.rings[k].centre.z(), p.rings[k].axis.x(), p.rings[k].axis.y(), p.rings[k].axis.z(),
                  p.rings[k].points, p.rings[k].fit_rms);
  }
  std::printf("flags cal %s, percept %s\n", percept_flag_names(cal.missing).c_str(), percept_flag_names(p.missing).c_str());
}
