// Rings the image border cuts, from viewpoints of the Monte Carlo sector (test_camera_sector.hpp):
// a ring of random size lying flat in the workspace where the border of the image cuts its rim,
// rendered with the D415 noise model, perceived, and its fit checked against the rendered truth.
// A pushed or dropped ring can come to rest there; perception reports it when its points cover at
// least PerceptionParams::border_min_coverage of its circle, and then its grasp point must be as
// good as a whole ring's (within 5 mm, the sector test's bound), and its centre within 5 mm too.
// Less than that is reported as the border, not as a ring.
// Seed and count: SURGAUTO_CAMERA_BORDER_SEED (default 1), SURGAUTO_CAMERA_BORDER_CASES (default
// 200); SURGAUTO_CAMERA_BORDER_SWEEP=c perceives with border_min_coverage c, from rings
// with 2 % of their rim in the image up, checks nothing and prints the errors
// by coverage (the table of docs/camera.md, "Rings the image border cuts").
#include <cstdio>
#include <map>

#include <gtest/gtest.h>

#include "surgauto/camera/perceiver.hpp"
#include "surgauto/camera/render.hpp"
#include "surgauto/camera/ring_model.hpp"
#include "test_camera_sector.hpp"

using namespace surgauto;
using namespace surgauto::camera;
using namespace surgauto::camera::testing;

namespace {

struct BorderCase {
  int index = 0;
  Viewpoint view;
  SimScene calib;  // the pegs alone (the start of the task)
  SimScene scene;
  RingState state = RingState::kFlat;
  double offset = 0;    // threaded / beside: ring centre to peg axis in the table plane, m
  double in_image = 0;  // fraction of the ring's outer rim (R + r, 64 points) that projects into the image
};

double rim_in_image(const scene::CameraModel& cam, const scene::Ring& r) {
  int in = 0;
  for (int k = 0; k < 64; ++k) {
    const double th = k * M_PI / 32, rr = r.major_radius + r.minor_radius;
    double u = 0, v = 0;
    if (project(cam, r.centre + Eigen::Vector3d(rr * std::cos(th), rr * std::sin(th), 0), u, v) && u >= 0 && v >= 0 &&
        u <= cam.width - 1 && v <= cam.height - 1)
      ++in;
  }
  return in / 64.0;
}

// Case `index`: a viewpoint of the sector, and a ring in the workspace with between 25 % and all
// but one of its 64 rim points in the image: lying flat (half the cases), threaded on a peg or
// lying beside it (a quarter each; the peg of another colour would do as well, the ring's own is
// taken) with the peg wholly in view. None when no such place is found from the viewpoint.
std::optional<BorderCase> border_case(uint64_t seed, int index, double min_in_image) {
  std::mt19937_64 gen(case_seed(seed, index));
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto uni = [&](double a, double b) { return a + (b - a) * u01(gen); };
  BorderCase c;
  c.index = index;
  c.view = random_viewpoint(gen);
  scene::Board b = scene::paper_board();
  b.pegs.clear();
  b.rings.clear();
  b.camera = d415_at(c.view);
  scene::Ring ring;
  ring.colour = static_cast<scene::Colour>(static_cast<int>(u01(gen) * 4) % 4);
  ring.major_radius = 0.03 * uni(0.85, 1.15);
  ring.minor_radius = 0.006 * uni(0.8, 1.2);
  const double R = ring.major_radius, r = ring.minor_radius;
  const double pick = u01(gen);
  c.state = pick < 0.5 ? RingState::kFlat : pick < 0.75 ? RingState::kThreaded : RingState::kBeside;
  for (int attempt = 0; attempt < 4000; ++attempt) {
    scene::Peg peg;
    peg.colour = ring.colour;
    peg.height = uni(0.06, 0.10);
    if (c.state == RingState::kFlat) {
      ring.centre = {uni(b.workspace_min.x(), b.workspace_max.x()), uni(b.workspace_min.y(), b.workspace_max.y()),
                     b.table_height + r};
    } else {
      peg.base = {uni(b.workspace_min.x(), b.workspace_max.x()), uni(b.workspace_min.y(), b.workspace_max.y()),
                  b.table_height};
      if (!detail::peg_in_view(b.camera, peg, 12)) continue;
      const double th = uni(-M_PI, M_PI);
      double offset = 0;
      if (c.state == RingState::kThreaded) {
        offset = uni(0.0, std::min(0.008, R - r - peg.radius - 0.0005));
      } else {
        offset = uni(0.020, 0.030);
        if (offset + peg.radius > R - r - 0.0005) offset = R + r + peg.radius + uni(0.001, 0.010);
      }
      c.offset = offset;
      ring.centre = peg.base + Eigen::Vector3d(offset * std::cos(th), offset * std::sin(th), r);
      if (!detail::in_workspace(b, ring.centre)) continue;
    }
    const double f = rim_in_image(b.camera, ring);
    if (f < min_in_image || f > 63.0 / 64.0) continue;
    c.in_image = f;
    if (c.state != RingState::kFlat) b.pegs.push_back(peg);
    c.calib.board = b;
    b.rings.push_back(ring);
    c.scene.board = b;
    return c;
  }
  return std::nullopt;
}

struct Outcome {
  bool reported = false, flagged = false, verdict_wrong = false, partial = false;
  double coverage = 0, grasp_err = 0, centre_err = 0;
};

Outcome perceive_case(const BorderCase& c, const PerceptionParams& params) {
  RenderOptions opt;
  opt.stride = 2;
  opt.seed = case_seed(7, c.index) | 1;
  const Frame frame = render(c.scene, opt);
  Perceiver perceiver(c.scene.board, params);
  if (!c.scene.board.pegs.empty()) {
    opt.seed += 2;
    perceiver.calibrate(render(c.calib, opt));
  }
  const core::Percept p = perceiver.perceive(frame);
  const scene::Ring& truth = c.scene.board.rings.front();
  const auto& rp = p.rings[static_cast<std::size_t>(truth.colour)];
  Outcome o;
  o.flagged = p.has(core::kPerceptObjectAtImageEdge);
  if (!rp.found) return o;
  o.reported = true;
  o.partial = rp.partial;
  o.centre_err = (rp.centre - truth.centre).norm();
  o.grasp_err = (rp.grasp - grasp_point(truth.centre, truth.axis, truth.major_radius)).norm();
  // The core's ring-on-peg verdict (ControllerConfig::on_peg_radius 12 mm, below the top) from the
  // fit against the truth.
  if (!c.scene.board.pegs.empty()) {
    const auto& peg = c.scene.board.pegs.front();
    const Eigen::Vector3d top = peg.base + Eigen::Vector3d(0, 0, peg.height);
    auto on = [&](const Eigen::Vector3d& x) { return (x - top).head<2>().norm() <= 0.012 && x.z() < top.z(); };
    o.verdict_wrong = on(rp.centre) != on(truth.centre);
  }
  return o;
}

std::string describe(const BorderCase& c) {
  const auto& r = c.scene.board.rings.front();
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "case %d: view azimuth %.1f deg, elevation %.1f deg, distance %.3f m; ring %s centre (%.4f, %.4f, %.4f) "
                "R %.4f r %.4f %s offset %.4f, %.0f %% of its rim in the image",
                c.index, c.view.azimuth_deg, c.view.elevation_deg, c.view.distance, scene::colour_name(r.colour),
                r.centre.x(), r.centre.y(), r.centre.z(), r.major_radius, r.minor_radius, state_name(c.state), c.offset,
                100 * c.in_image);
  return buf;
}

}  // namespace

TEST(BorderCut, ARingTheBorderCutsIsReportedOnlyWhereItsFitHolds) {
  const uint64_t seed = env_u64("SURGAUTO_CAMERA_BORDER_SEED", 1);
  const int count = env_int("SURGAUTO_CAMERA_BORDER_CASES", 200);
  const bool sweep = std::getenv("SURGAUTO_CAMERA_BORDER_SWEEP") != nullptr;
  PerceptionParams params;
  if (sweep) params.border_min_coverage = std::atof(std::getenv("SURGAUTO_CAMERA_BORDER_SWEEP"));
  int cases = 0, reported = 0, wrong = 0;
  std::map<RingState, std::vector<double>> by_state;
  std::vector<double> grasp_err, centre_err;
  std::map<int, std::vector<double>> by_in_image;  // 10 % bins of the rim in the image -> grasp error
  std::map<int, int> bin_cases, bin_reported;
  for (int i = 0; i < count; ++i) {
    const auto c = border_case(seed, i, sweep ? 0.02 : 0.25);
    if (!c) continue;
    ++cases;
    const Outcome o = perceive_case(*c, params);
    const int bin = std::min(9, static_cast<int>(c->in_image * 10));
    ++bin_cases[bin];
    EXPECT_TRUE(o.flagged) << describe(*c) << ": the border was not flagged";
    if (!o.reported) continue;
    ++reported;
    ++bin_reported[bin];
    by_in_image[bin].push_back(o.grasp_err);
    by_state[c->state].push_back(o.grasp_err);
    wrong += o.verdict_wrong ? 1 : 0;
    grasp_err.push_back(o.grasp_err);
    centre_err.push_back(o.centre_err);
    if (!sweep) {
      EXPECT_LE(o.grasp_err, 0.005) << describe(*c);
      EXPECT_LE(o.centre_err, 0.005) << describe(*c);
      EXPECT_FALSE(o.partial) << describe(*c) << ": nothing hides it, only the border cuts it";
      EXPECT_FALSE(o.verdict_wrong) << describe(*c) << ": the ring-on-peg verdict from the fit is wrong";
    }
  }
  std::printf("%d cases with the border across a ring, %d reported\n", cases, reported);
  for (const auto& [bin, n] : bin_cases) {
    const Spread s = spread(by_in_image[bin]);
    std::printf("  rim in image %3d-%3d %%: %4d cases, %4d reported, grasp error median %6.2f p99 %6.2f worst %6.2f mm\n",
                10 * bin, 10 * bin + 10, n, bin_reported[bin], 1000 * s.median, 1000 * s.p99, 1000 * s.worst);
  }
  for (const auto& [st, v] : by_state) {
    const Spread s = spread(v);
    std::printf("  %-8s %4zu reported, grasp error median %6.2f p99 %6.2f worst %6.2f mm\n", state_name(st), s.n,
                1000 * s.median, 1000 * s.p99, 1000 * s.worst);
  }
  std::printf("  ring-on-peg verdicts wrong: %d\n", wrong);
  const Spread g = spread(grasp_err), ce = spread(centre_err);
  std::printf("  reported: grasp error median %.2f p99 %.2f worst %.2f mm; centre error median %.2f p99 %.2f worst %.2f mm\n",
              1000 * g.median, 1000 * g.p99, 1000 * g.worst, 1000 * ce.median, 1000 * ce.p99, 1000 * ce.worst);
  EXPECT_GE(cases, count / 4) << "too few viewpoints cut a ring in the workspace: the test checks little";
  if (!sweep) {
    EXPECT_GT(reported, cases / 4) << "the rings the border cuts but leaves mostly in view are reported";
  }
}
