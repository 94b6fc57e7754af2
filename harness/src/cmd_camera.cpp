// surgauto render / perceive: the simulated camera and the perception on frame files.
#include <cstdio>
#include <fstream>
#include <memory>

#include "cli_common.hpp"
#include "surgauto/camera/annotate.hpp"
#include "surgauto/camera/frame_io.hpp"
#include "surgauto/camera/percept_json.hpp"
#include "surgauto/camera/perceiver.hpp"
#include "surgauto/camera/render.hpp"
#include "surgauto/io/input_error.hpp"

namespace surgauto::harness {

namespace {

struct RenderArgs {
  std::string scene, out;
  uint64_t seed = 1;
  int64_t time_ns = 0;
  bool ideal = false, ascii = false, no_depth = false;
  std::string gripper, hold;
  double yaw = 0.0, opening = 0.08;
};

struct PerceiveArgs {
  std::string frame, out, picture, scene, track, tcp, gripper;
  int stride = 0;
  double yaw = 0.0, opening = 0.08;
};

int colour_arg(const std::string& option, const std::string& name) {
  const auto c = scene::colour_from_name(name);
  if (!c) throw UsageError(option + ": '" + name + "' is not a colour (red, green, blue, yellow, cyan, magenta, purple)");
  return static_cast<int>(*c);
}

camera::GripperPose gripper_arg(const std::string& text, double yaw, double opening) {
  const auto v = parse_list("--gripper", text, 3);
  camera::GripperPose g;
  g.tcp = Eigen::Vector3d(v[0], v[1], v[2]);
  g.yaw = yaw;
  g.opening = opening;
  return g;
}

int run_render(const RenderArgs& a) {
  camera::SimScene sim;
  sim.board = scene::load_board(a.scene);
  if (!a.gripper.empty()) sim.gripper = gripper_arg(a.gripper, a.yaw, a.opening);
  if (!a.hold.empty()) {
    if (!sim.gripper) throw UsageError("--hold needs --gripper");
    const int c = colour_arg("--hold", a.hold);
    bool found = false;
    for (auto& r : sim.board.rings)
      if (static_cast<int>(r.colour) == c) {
        r.centre = camera::held_ring_centre(*sim.gripper, r.major_radius, -1);
        r.axis = Eigen::Vector3d::UnitZ();
        sim.gripper->opening = 2 * r.minor_radius;
        found = true;
      }
    if (!found) throw UsageError("--hold: the scene has no " + a.hold + " ring");
  }
  camera::RenderOptions opt = a.ideal ? camera::RenderOptions::ideal() : camera::RenderOptions{};
  opt.seed = a.seed;
  opt.time_ns = a.time_ns;
  opt.no_depth = a.no_depth;
  const camera::Frame f = camera::render(sim, opt);
  camera::write_frame(a.out, f, a.ascii ? camera::PcdEncoding::kAscii : camera::PcdEncoding::kBinary);
  std::printf("wrote %s/{cloud.pcd,colour.png,camera.json}: %dx%d, t=%lld ms, seed %llu%s\n", a.out.c_str(),
              f.width(), f.height(), static_cast<long long>(f.time_ns), static_cast<unsigned long long>(a.seed),
              a.ideal ? " (ideal: no noise)" : "");
  return kExitOk;
}

int run_perceive(const PerceiveArgs& a) {
  const camera::Frame f = camera::read_frame(a.frame);
  const scene::Board board = a.scene.empty() ? scene::paper_board() : scene::load_board(a.scene);
  camera::PerceptionParams params;
  if (a.stride < 0) throw UsageError("--stride: must be >= 0");
  params.stride = a.stride;
  camera::Perceiver perceiver(board, params);
  // The frame stands alone: calibrate the pegs on it (keeping their segments for the picture),
  // then perceive with the gripper filtered (calibrated pegs are removed before clustering).
  camera::Segmentation peg_seg, seg;
  (void)perceiver.calibrate(f, &peg_seg);
  std::unique_ptr<camera::GripperPose> gripper;
  if (!a.gripper.empty()) gripper = std::make_unique<camera::GripperPose>(gripper_arg(a.gripper, a.yaw, a.opening));
  core::Percept p = perceiver.perceive(f, gripper.get(), &seg);
  for (auto& s : peg_seg.segments)
    if (s.kind == camera::Segment::kPeg) seg.segments.push_back(std::move(s));
  camera::TrackResult tr;
  const bool tracking = !a.track.empty();
  if (tracking) {
    if (a.tcp.empty()) throw UsageError("--track needs --tcp x,y,z");
    const auto t = parse_list("--tcp", a.tcp, 3);
    const Eigen::Vector3d tcp(t[0], t[1], t[2]);
    const int c = colour_arg("--track", a.track);
    tr = perceiver.track(f, tcp, c);
    perceiver.track_into(p, f, tcp, c);
  }
  for (const auto& r : p.rings)
    if (r.found)
      std::printf("ring %-6s centre (%.4f, %.4f, %.4f)  grasp (%.4f, %.4f, %.4f)  %d points, rms %.2f mm\n",
                  scene::colour_name(static_cast<scene::Colour>(r.colour)), r.centre.x(), r.centre.y(), r.centre.z(),
                  r.grasp.x(), r.grasp.y(), r.grasp.z(), r.points, 1000 * r.fit_rms);
  for (const auto& g : p.pegs)
    if (g.found)
      std::printf("peg  %-6s top (%.4f, %.4f, %.4f)\n", scene::colour_name(static_cast<scene::Colour>(g.colour)),
                  g.top.x(), g.top.y(), g.top.z());
  if (tracking)
    std::printf("tracking %s: %s (blob %d px, %.1f px from the TCP)\n", a.track.c_str(), p.tracking_valid ? "valid" : "lost",
                tr.blob_pixels, tr.distance_px);
  std::printf("missing: %s\n", p.missing ? camera::percept_flag_names(p.missing).c_str() : "nothing");
  if (!a.out.empty()) {
    std::ofstream out(a.out, std::ios::binary);
    if (!out) throw io::InputError(a.out, 0, 0, "cannot open for writing");
    out << camera::percept_json(p);
  }
  if (!a.picture.empty())
    camera::write_annotated_png(a.picture, f, p, seg, tracking ? &tr : nullptr, perceiver.params().track_threshold_px);
  return kExitOk;
}

}  // namespace

void register_camera_commands(CLI::App& app) {
  auto ra = std::make_shared<RenderArgs>();
  auto* r = app.add_subcommand("render", "Render a simulated RGB-D frame of a scene (PCD + PNG + camera.json)");
  r->add_option("--scene", ra->scene, "scene or scenario YAML (board: pegs, rings, camera)")->required();
  r->add_option("--out", ra->out, "frame directory to write")->required();
  r->add_option("--seed", ra->seed, "noise generator seed");
  r->add_option("--time-ns", ra->time_ns, "frame time stamped on the frame, ns");
  r->add_flag("--ideal", ra->ideal, "no depth noise, quantisation, missing pixels or colour noise");
  r->add_flag("--ascii", ra->ascii, "write the PCD as ascii (default binary)");
  r->add_flag("--no-depth", ra->no_depth, "drop every depth pixel (a failed depth stream)");
  r->add_option("--gripper", ra->gripper, "draw the gripper with its TCP at x,y,z (base frame, m)");
  r->add_option("--yaw", ra->yaw, "gripper closing axis angle from +y, rad");
  r->add_option("--opening", ra->opening, "gripper finger opening, m");
  r->add_option("--hold", ra->hold, "put the ring of this colour in the gripper");
  r->callback([ra] { command_exit_code() = run_guarded("render", [ra] { return run_render(*ra); }); });

  auto pa = std::make_shared<PerceiveArgs>();
  auto* p = app.add_subcommand("perceive", "Perceive a frame: rings, grasp points, pegs, tracking");
  p->add_option("--frame", pa->frame, "frame directory (cloud.pcd, colour.png, camera.json)")->required();
  p->add_option("--out", pa->out, "write the percept as JSON here");
  p->add_option("--picture", pa->picture, "write the annotated picture (PNG) here");
  p->add_option("--scene", pa->scene, "board YAML giving ring/peg models and expected colours (default: paper)");
  p->add_option("--track", pa->track, "track the held ring of this colour");
  p->add_option("--tcp", pa->tcp, "tool centre point x,y,z (base frame, m) for --track");
  p->add_option("--gripper", pa->gripper, "gripper TCP x,y,z: remove the gripper's own points");
  p->add_option("--yaw", pa->yaw, "gripper closing axis angle from +y, rad");
  p->add_option("--opening", pa->opening, "gripper finger opening, m");
  p->add_option("--stride", pa->stride, "pixel stride of the cloud subsampling (0: width / 320)");
  p->callback([pa] { command_exit_code() = run_guarded("perceive", [pa] { return run_perceive(*pa); }); });
}

}  // namespace surgauto::harness
