// The only translation unit that includes PCL headers (they are heavy: keep them here).
#include <array>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <pcl/ModelCoefficients.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/octree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/segmentation/sac_segmentation.h>

#include "ray_tests.hpp"
#include "surgauto/camera/perceiver.hpp"
#include "surgauto/camera/ring_model.hpp"

namespace surgauto::camera {

namespace {

using Vec3 = Eigen::Vector3d;

void check_frame(const Frame& f) {
  const auto& c = f.camera;
  if (c.width <= 0 || c.height <= 0 || f.xyz.size() != 3 * f.pixels() || f.rgb.size() != 3 * f.pixels())
    throw std::invalid_argument("perceive: frame arrays do not match the camera's width and height");
  if (!(c.fx > 0) || !(c.fy > 0) || !std::isfinite(c.cx) || !std::isfinite(c.cy) ||
      !c.base_from_camera.matrix().allFinite())
    throw std::invalid_argument("perceive: camera model is not finite");
}

// One sampled point of the cloud.
struct Sample {
  Vec3 p;             // base frame
  double depth = 0;   // camera z
  std::size_t pix = 0;
  int colour = -1;
};

// What run() reuses from one frame to the next on a thread (a frame's samples are some 10^4-10^5
// points: made anew, their arrays were a few MB of allocation and page faults per frame).
struct Scratch {
  std::vector<Sample> pts;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud{new pcl::PointCloud<pcl::PointXYZ>};
  std::vector<int> obj, idx;
};
Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

// A cluster of points of one colour.
struct Group {
  int colour = -1;
  std::vector<int> members;  // indices into the samples
  Vec3 centroid = Vec3::Zero();
  double height = 0;   // highest point above the plane
  double radius = 0;   // largest horizontal distance from the centroid
  double area = 0;
  bool peg_like = false;
};

// Whether a ring's outer rim (centre, axis, reach R + r) or a peg's outline leaves the image, or
// comes within margin_px of its border: the part cut off can bias the fit (a ring seen half at the
// edge of the image was found 2 cm off its peg, with an older fit), so such a peg is not reported,
// nor a ring whose points cover too little of its circle (PerceptionParams::border_min_coverage).
// Whether the gripper's image overlaps a peg's (from the table to 5 cm over the top it was fitted
// with): the part of the peg behind the hand is missing from the fit, whose top then comes out low.
bool peg_behind_gripper(const scene::CameraModel& cam, const Vec3& top, double table_z, double radius, const GripperPose& g) {
  double pu0 = 1e9, pv0 = 1e9, pu1 = -1e9, pv1 = -1e9;
  for (const double z : {table_z, top.z() + 0.05})
    for (const double dx : {-radius, radius})
      for (const double dy : {-radius, radius}) {
        double u = 0, v = 0;
        if (!project(cam, Vec3(top.x() + dx, top.y() + dy, z), u, v)) return true;
        pu0 = std::min(pu0, u), pv0 = std::min(pv0, v), pu1 = std::max(pu1, u), pv1 = std::max(pv1, v);
      }
  // The part of each box in front of the camera (its edges clipped at a near plane: the arm's
  // column over a hand under an overhead camera reaches above the camera), projected.
  const auto cam_from_base = cam.base_from_camera.inverse();
  constexpr double kNear = 1e-3;
  for (const Box& b : gripper_boxes(g)) {
    double gu0 = 1e9, gv0 = 1e9, gu1 = -1e9, gv1 = -1e9;
    bool any = false;
    auto add = [&](const Vec3& q) {
      const double u = cam.fx * q.x() / q.z() + cam.cx, v = cam.fy * q.y() / q.z() + cam.cy;
      gu0 = std::min(gu0, u), gv0 = std::min(gv0, v), gu1 = std::max(gu1, u), gv1 = std::max(gv1, v);
      any = true;
    };
    std::array<Vec3, 8> c;
    for (int k = 0; k < 8; ++k)
      c[static_cast<std::size_t>(k)] =
          cam_from_base * (b.centre + b.axes * Vec3(k & 1 ? b.half.x() : -b.half.x(), k & 2 ? b.half.y() : -b.half.y(),
                                                    k & 4 ? b.half.z() : -b.half.z()));
    for (const Vec3& q : c)
      if (q.z() > kNear) add(q);
    for (int k = 0; k < 8; ++k)
      for (const int bit : {1, 2, 4}) {
        if (k & bit) continue;  // each edge once, from its corner with the bit clear
        const Vec3& a = c[static_cast<std::size_t>(k)];
        const Vec3& e = c[static_cast<std::size_t>(k | bit)];
        if ((a.z() > kNear) != (e.z() > kNear)) add(a + (kNear - a.z()) / (e.z() - a.z()) * (e - a));
      }
    if (!any) continue;  // wholly behind the camera: it hides nothing
    constexpr double kMarginPx = 4.0;
    if (gu0 - kMarginPx <= pu1 && pu0 <= gu1 + kMarginPx && gv0 - kMarginPx <= pv1 && pv0 <= gv1 + kMarginPx) return true;
  }
  return false;
}

// Whether a point projects outside the image or within margin_px of its border.
bool outside_image(const scene::CameraModel& cam, const Vec3& p, double margin_px) {
  double u = 0, v = 0;
  return !project(cam, p, u, v) || u < margin_px || v < margin_px || u > cam.width - 1 - margin_px ||
         v > cam.height - 1 - margin_px;
}

bool rim_cut_by_border(const scene::CameraModel& cam, const Vec3& c, const Vec3& axis, double reach, double margin_px) {
  const Vec3 e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
  for (int k = 0; k < 16; ++k) {
    const double th = k * 3.141592653589793 / 8;
    if (outside_image(cam, c + reach * (std::cos(th) * e1 + std::sin(th) * e2), margin_px)) return true;
  }
  return false;
}

}  // namespace

Perceiver::Perceiver(const scene::Board& board, PerceptionParams params) : params_(params) {
  ring_major_.fill(0.03);
  ring_minor_.fill(0.006);
  peg_radius_.fill(0.006);
  peg_colour_.fill(-1);
  colour_slot_.fill(-1);
  peg_match_.fill(params_.peg_match_distance);
  double reach = 0.036;  // how far a ring whose centre is in the workspace reaches beyond it
  for (const auto& r : board.rings) {
    const int c = static_cast<int>(r.colour);
    ring_expected_[c] = true;
    ring_major_[c] = r.major_radius;
    ring_minor_[c] = r.minor_radius;
    reach = std::max(reach, r.major_radius + r.minor_radius);
    params_.colours.enabled |= 1u << c;
  }
  // A board of short pegs: a peg is what stands at least 60 % of its height (never more than the
  // parameter asks).
  for (const auto& p : board.pegs) params_.peg_min_height = std::min(params_.peg_min_height, 0.6 * p.height);
  static_assert(scene::kMaxPegSlots == core::kMaxPegs, "the board's peg slots are the percept's");
  const std::vector<int> slots = scene::peg_slots(board);
  for (std::size_t i = 0; i < board.pegs.size(); ++i) {
    const auto& p = board.pegs[i];
    const int c = static_cast<int>(p.colour), s = slots[i];
    params_.colours.enabled |= 1u << c;
    if (s < 0) continue;
    peg_expected_[static_cast<std::size_t>(s)] = true;
    peg_radius_[static_cast<std::size_t>(s)] = p.radius;
    peg_colour_[static_cast<std::size_t>(s)] = c;
    peg_nominal_[static_cast<std::size_t>(s)] = p.base.head<2>();
    colour_slot_[static_cast<std::size_t>(c)] = scene::pegs_of_colour(board, p.colour) > 1 ? -2 : s;
    for (const auto& q : board.pegs)
      if (&q != &p && q.colour == p.colour)
        peg_match_[static_cast<std::size_t>(c)] =
            std::min(peg_match_[static_cast<std::size_t>(c)], 0.5 * (q.base - p.base).head<2>().norm());
  }
  // The workspace bounds the rings' centres; their points reach a ring's outer radius beyond.
  ws_min_ = board.workspace_min - Vec3(reach + 0.005, reach + 0.005, 0);
  ws_max_ = board.workspace_max + Vec3(reach + 0.005, reach + 0.005, 0);
  table_height_ = board.table_height;
  if (params_.stride < 0) params_.stride = 0;
  if (params_.track_stride < 0) params_.track_stride = 0;
}

int Perceiver::stride(int width) const noexcept {
  if (params_.voxel_leaf > 0) return 1;
  return params_.stride > 0 ? params_.stride : std::max(1, (width + 160) / 320);
}

int Perceiver::track_stride(int width) const noexcept {
  return params_.track_stride > 0 ? params_.track_stride : stride(width);
}

core::Percept Perceiver::calibrate(const Frame& frame, Segmentation* segmentation, const GripperPose* gripper) {
  core::Percept p = run(frame, gripper, false, segmentation);
  // A peg once calibrated stays; one not seen yet (hidden by the arm, say) is taken from this frame,
  // unless the gripper's image overlaps its own (its top may be behind the hand).
  for (int c = 0; c < core::kMaxPegs; ++c) {
    const core::PegPercept& seen = p.pegs[static_cast<std::size_t>(c)];
    if (pegs_[static_cast<std::size_t>(c)].found || !seen.found) continue;
    if (gripper && peg_behind_gripper(frame.camera, seen.top, table_height_, peg_radius_[c], *gripper)) continue;
    pegs_[static_cast<std::size_t>(c)] = seen;
  }
  p.pegs = pegs_;
  // The flag says what the percept reports: a peg seen but not taken (behind the hand) is missing.
  p.missing &= ~static_cast<uint32_t>(core::kPerceptPegMissing);
  for (int c = 0; c < core::kMaxPegs; ++c)
    if (peg_expected_[static_cast<std::size_t>(c)] && !pegs_[static_cast<std::size_t>(c)].found)
      p.missing |= core::kPerceptPegMissing;
  calibrated_ = true;
  p.missing &= ~static_cast<uint32_t>(core::kPerceptPegsNotCalibrated);
  return p;
}

core::Percept Perceiver::perceive(const Frame& frame, const GripperPose* gripper, Segmentation* segmentation) const {
  return run(frame, gripper, calibrated_, segmentation);
}

core::Percept Perceiver::run(const Frame& frame, const GripperPose* gripper, bool use_calibration,
                             Segmentation* seg) const {
  check_frame(frame);
  core::Percept out;
  out.time_ns = frame.time_ns;
  out.scene_time_ns = frame.time_ns;
  if (seg) *seg = Segmentation{};
  const auto& cam = frame.camera;
  const Eigen::Matrix3d rot = cam.base_from_camera.linear();
  const Vec3 eye = cam.base_from_camera.translation();
  const int w = cam.width, h = cam.height;
  const bool voxel = params_.voxel_leaf > 0;
  const int stride = this->stride(w);
  const double focal = 0.5 * (cam.fx + cam.fy);
  const detail::DepthNoise noise{params_.stereo_subpixel / (focal * params_.stereo_baseline), params_.depth_step};
  const double k_sigma = params_.noise_sigmas;

  auto expected_missing = [&](core::Percept& p) {
    for (int c = 0; c < core::kColourCount; ++c)
      if (ring_expected_[c] && !p.rings[c].found) p.missing |= core::kPerceptRingMissing;
    for (int c = 0; c < core::kMaxPegs; ++c)
      if (peg_expected_[c] && !p.pegs[c].found) p.missing |= core::kPerceptPegMissing;
  };
  if (use_calibration) {
    out.pegs = pegs_;
  } else {
    out.missing |= core::kPerceptPegsNotCalibrated;
  }

  // 1. Subsample the organised cloud by pixel stride, into the base frame, cropped to the workspace
  //    (widened by a ring's reach), without the gripper's own points: a point is the gripper's when,
  //    moved along its ray by up to k sigma of its range, it meets a gripper box inflated by the
  //    margin (the range noise at 1 m is 2.4 mm, more than a fixed margin can cover).
  Scratch& scr = scratch();
  std::vector<Sample>& pts = scr.pts;
  pts.clear();
  pts.reserve(static_cast<std::size_t>(w / stride + 1) * (h / stride + 1));
  std::array<Box, kGripperBoxes> gboxes;
  Vec3 gcentre = Vec3::Zero();
  double gradius = -1;
  if (gripper) {
    gboxes = gripper_boxes(*gripper);
    for (const auto& b : gboxes) gcentre += b.centre / kGripperBoxes;
    gradius = 0;
    for (const auto& b : gboxes) gradius = std::max(gradius, (b.centre - gcentre).norm() + b.half.norm());
    gradius += params_.self_filter_margin;
  }
  std::array<double, kGripperBoxes> bradius{};  // each box's bounding sphere, with the margin
  for (int k = 0; k < kGripperBoxes && gripper; ++k) bradius[k] = gboxes[k].half.norm() + params_.self_filter_margin;
  // The sigma of a sample's range, and the area it stands for (stride^2 pixels at its depth, or a
  // voxel), seen from the camera.
  auto sigma_of = [&](const Sample& s) { return noise.sigma_range(s.depth, (s.p - eye).norm()); };
  auto area_of = [&](const Sample& s) {
    const double side = std::max(s.depth * stride / focal, voxel ? params_.voxel_leaf : 0.0);
    return side * side;
  };
  // k sigma of a range at this depth, at most (no square roots: the range is at most 1.2 times the
  // depth within a D415's field of view, sigma_z at most z^2 s / (f B) + step / sqrt(12)).
  const double fov = std::sqrt(1.0 + std::pow(0.5 * w / focal, 2) + std::pow(0.5 * h / focal, 2));
  auto reach_bound = [&](double depth) { return k_sigma * fov * (noise.per_z2 * depth * depth + 0.2887 * noise.step); };
  auto on_gripper = [&](const Vec3& p, double depth) {
    const double bound = reach_bound(depth);
    if ((p - gcentre).squaredNorm() > (gradius + bound) * (gradius + bound)) return false;
    const double m = params_.self_filter_margin;
    for (int k = 0; k < kGripperBoxes; ++k) {
      const Box& b = gboxes[k];
      const double rr = bradius[k] + bound;
      if ((p - b.centre).squaredNorm() > rr * rr) continue;
      const Eigen::Array3d l = (b.axes.transpose() * (p - b.centre)).array().abs();
      if ((l <= b.half.array() + m).all()) return true;        // inside the inflated box
      if ((l > b.half.array() + m + bound).any()) continue;   // farther than its noise can take it
      const double range = (p - eye).norm();
      if (detail::segment_meets_box(p, (p - eye) / range, k_sigma * noise.sigma_range(depth, range), b, m)) return true;
    }
    return false;
  };
  // The gripper's axis-aligned bounds, with the margin and the noise of a point 2 m away (a cheap
  // first test: most of the board is outside).
  Vec3 gmin = Vec3::Constant(1e9), gmax = Vec3::Constant(-1e9);
  for (int k = 0; k < kGripperBoxes && gripper; ++k) {
    const Vec3 ext = gboxes[k].axes.cwiseAbs() * gboxes[k].half + Vec3::Constant(params_.self_filter_margin + reach_bound(2.0));
    gmin = gmin.cwiseMin(gboxes[k].centre - ext);
    gmax = gmax.cwiseMax(gboxes[k].centre + ext);
  }
  auto make_sample = [&](const Vec3& p, double depth, std::size_t pix, const uint8_t* c) {
    Sample s;
    s.p = p;
    s.depth = depth;
    s.pix = pix;
    s.colour = classify_colour(c[0], c[1], c[2], params_.colours);
    return s;
  };
  std::size_t valid_depth = 0, sampled = 0, coloured = 0;
  for (int v = 0; v < h; v += stride) {
    for (int u = 0; u < w; u += stride) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      ++sampled;
      const uint8_t* c = &frame.rgb[3 * i];
      if (std::max({c[0], c[1], c[2]}) >= params_.colours.min_value) ++coloured;
      const float* q = &frame.xyz[3 * i];
      if (!std::isfinite(q[0]) || !std::isfinite(q[1]) || !std::isfinite(q[2])) continue;
      ++valid_depth;
      const Vec3 p = rot * Vec3(q[0], q[1], q[2]) + eye;
      if ((p.array() < ws_min_.array()).any() || (p.array() > ws_max_.array()).any()) continue;
      if (gripper && (p.array() >= gmin.array()).all() && (p.array() <= gmax.array()).all() && on_gripper(p, q[2]))
        continue;
      pts.push_back(make_sample(p, q[2], i, c));
    }
  }
  if (voxel && !pts.empty()) {
    // The straightforward pipeline, for comparison: a voxel grid over every cropped point; each
    // voxel's centroid and mean colour, mapped back to the pixel it projects to.
    pcl::PointCloud<pcl::PointXYZRGB>::Ptr full(new pcl::PointCloud<pcl::PointXYZRGB>);
    full->resize(pts.size());
    for (std::size_t k = 0; k < pts.size(); ++k) {
      auto& q = (*full)[k];
      q.x = static_cast<float>(pts[k].p.x());
      q.y = static_cast<float>(pts[k].p.y());
      q.z = static_cast<float>(pts[k].p.z());
      q.r = frame.rgb[3 * pts[k].pix];
      q.g = frame.rgb[3 * pts[k].pix + 1];
      q.b = frame.rgb[3 * pts[k].pix + 2];
    }
    pcl::PointCloud<pcl::PointXYZRGB> down;
    pcl::VoxelGrid<pcl::PointXYZRGB> grid;
    const float leaf = static_cast<float>(params_.voxel_leaf);
    grid.setLeafSize(leaf, leaf, leaf);
    grid.setInputCloud(full);
    grid.filter(down);
    pts.clear();
    const auto cam_from_base = cam.base_from_camera.inverse();
    for (const auto& q : down) {
      const Vec3 p(q.x, q.y, q.z);
      double pu = 0, pv = 0;
      if (!project(cam, p, pu, pv)) continue;
      const int iu = std::clamp(static_cast<int>(std::lround(pu)), 0, w - 1);
      const int iv = std::clamp(static_cast<int>(std::lround(pv)), 0, h - 1);
      const uint8_t c[3] = {q.r, q.g, q.b};
      pts.push_back(make_sample(p, (cam_from_base * p).z(), static_cast<std::size_t>(iv) * w + iu, c));
    }
  }
  if (coloured * 100 < sampled) out.missing |= core::kPerceptNoColour;
  if (valid_depth < 100 || pts.size() < 100) {
    out.missing |= core::kPerceptNoDepth | core::kPerceptNoTable;
    expected_missing(out);
    return out;
  }

  // 2. RANSAC plane (perpendicular to base z within 15 degrees) on an even subset.
  const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud = scr.cloud;
  cloud->resize(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i)
    (*cloud)[i] = pcl::PointXYZ(static_cast<float>(pts[i].p.x()), static_cast<float>(pts[i].p.y()),
                                static_cast<float>(pts[i].p.z()));
  pcl::IndicesPtr subset(new pcl::Indices);
  const std::size_t step = std::max<std::size_t>(1, pts.size() / std::max(1, params_.ransac_max_points));
  for (std::size_t i = 0; i < pts.size(); i += step) subset->push_back(static_cast<int>(i));
  pcl::SACSegmentation<pcl::PointXYZ> sac;
  sac.setOptimizeCoefficients(true);
  sac.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
  sac.setMethodType(pcl::SAC_RANSAC);
  sac.setAxis(Eigen::Vector3f::UnitZ());
  sac.setEpsAngle(15.0 * M_PI / 180.0);
  sac.setDistanceThreshold(params_.plane_threshold);
  sac.setMaxIterations(params_.ransac_iterations);
  sac.setInputCloud(cloud);
  sac.setIndices(subset);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coef;
  sac.segment(inliers, coef);
  Eigen::Vector4d plane(0, 0, 1, -table_height_);
  if (coef.values.size() == 4 && inliers.indices.size() >= subset->size() / 5 && inliers.indices.size() >= 30) {
    plane = Eigen::Vector4d(coef.values[0], coef.values[1], coef.values[2], coef.values[3]);
    const double n = plane.head<3>().norm();
    plane /= (plane[2] < 0 ? -n : n);
  } else {
    out.missing |= core::kPerceptNoTable;  // carry on with the board's table height
  }
  auto above_plane = [&](const Vec3& p) { return plane.head<3>().dot(p) + plane[3]; };
  auto plane_z_at = [&](double x, double y) { return -(plane[0] * x + plane[1] * y + plane[3]) / plane[2]; };

  // 3. Object points: a point of a task colour belongs to an object wherever it is (the table has
  //    none, and a ring's lower half is at the table's height: from a low viewpoint that is most of
  //    what is seen of it); an uncoloured one only when higher than the plane's noise can put it
  //    (noise_sigmas + 1 sigma: of some 10^4 table points a few lie beyond 3 sigma, and could cluster).
  //    After calibration, points on the stored pegs go (moved along their ray by up to k sigma
  //    they meet the peg inflated by the margin), so a ring around its peg is not merged with it.
  std::vector<int>& obj = scr.obj;
  obj.clear();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Sample& s = pts[i];
    const double d = above_plane(s.p);
    const bool maybe = s.colour >= 0 || d >= params_.min_object_height;  // (most table points stop here)
    const double sigma = maybe ? sigma_of(s) : 0.0;
    const bool object = maybe && (s.colour >= 0 ? d > -(params_.plane_threshold + k_sigma * sigma)
                                               : d >= (k_sigma + 1) * sigma);
    if (!object) {
      if (seg && std::abs(d) <= params_.plane_threshold) seg->table_pixels.push_back(s.pix);
      continue;
    }
    bool on_peg = false;
    if (use_calibration) {
      const Vec3 dir = (s.p - eye).normalized();
      for (int c = 0; c < core::kMaxPegs && !on_peg; ++c) {
        const auto& pg = pegs_[c];
        if (!pg.found) continue;
        const double m = params_.peg_filter_margin;
        if ((s.p - pg.top).head<2>().norm() > peg_radius_[c] + m + reach_bound(s.depth)) continue;
        on_peg = detail::segment_meets_cylinder(s.p, dir, k_sigma * sigma, pg.top.x(), pg.top.y(), peg_radius_[c] + m,
                                                -1e9, pg.top.z() + m);
      }
    }
    if (!on_peg) obj.push_back(static_cast<int>(i));
  }

  // 4. Euclidean clustering (PCL) of each colour's points on its own (uncoloured points too), the
  //    distance at least cluster_spacings sample spacings at the colour's farthest depth: samples
  //    one stride apart are stride * depth / f apart on a surface facing the camera, more on one
  //    seen at a grazing angle (a peg's side seen from above).
  std::vector<Group> groups;
  for (int col = -1; col < core::kColourCount; ++col) {
    std::vector<int>& idx = scr.idx;
    idx.clear();
    double far = 0;
    for (const int i : obj)
      if (pts[i].colour == col) {
        idx.push_back(i);
        far = std::max(far, pts[i].depth);
      }
    if (idx.size() < 5) continue;
    pcl::PointCloud<pcl::PointXYZ>::Ptr sub(new pcl::PointCloud<pcl::PointXYZ>);
    sub->resize(idx.size());
    for (std::size_t k = 0; k < idx.size(); ++k) (*sub)[k] = (*cloud)[idx[k]];
    const double tol = std::max(params_.cluster_tolerance, params_.cluster_spacings * stride * far / focal);
    // Octree search: FLANN's kd-tree enters an OpenMP region (one thread) per radius query,
    // which costs more than the query itself here.
    pcl::search::Search<pcl::PointXYZ>::Ptr tree(new pcl::search::Octree<pcl::PointXYZ>(tol));
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
    ec.setClusterTolerance(tol);
    ec.setMinClusterSize(1);
    ec.setMaxClusterSize(static_cast<int>(idx.size()));
    ec.setSearchMethod(tree);
    ec.setInputCloud(sub);
    std::vector<pcl::PointIndices> clusters;
    ec.extract(clusters);
    for (const auto& cl : clusters) {
      Group g;
      g.colour = col;
      for (const int k : cl.indices) g.members.push_back(idx[k]);
      std::sort(g.members.begin(), g.members.end());
      groups.push_back(std::move(g));
    }
  }
  auto describe = [&](Group& g) {
    g.centroid.setZero();
    g.area = 0;
    for (const int pi : g.members) {
      g.centroid += pts[pi].p;
      g.area += area_of(pts[pi]);
    }
    g.centroid /= static_cast<double>(g.members.size());
    g.height = 0;
    g.radius = 0;
    for (const int pi : g.members) {
      g.height = std::max(g.height, above_plane(pts[pi].p));
      // (Less what the range noise can add along the ray's horizontal direction: a far peg's points
      // scatter by centimetres toward and away from the camera, not across.)
      const Sample& s = pts[pi];
      const double along = (s.p - eye).head<2>().norm() / (s.p - eye).norm();
      g.radius = std::max(g.radius, (s.p.head<2>() - g.centroid.head<2>()).norm() - k_sigma * along * sigma_of(s));
    }
    // After calibration the pegs are known (and their points gone): what is left is rings or
    // unknown, and a piece of a held ring, high and narrow, is not taken for a new peg.
    g.peg_like = !use_calibration && g.colour >= 0 && g.height >= params_.peg_min_height &&
                 g.radius <= params_.peg_max_radius;
  };
  for (auto& g : groups) describe(g);
  // A peg seen from above is a cap and a few strips of side, far apart in 3-D: pieces of one colour
  // standing on one vertical line (narrow, centroids within a peg's width) are one object.
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t a = 0; a < groups.size() && !merged; ++a)
      for (std::size_t b = a + 1; b < groups.size() && !merged; ++b) {
        Group& ga = groups[a];
        Group& gb = groups[b];
        if (ga.colour != gb.colour || ga.colour < 0 || ga.radius > params_.peg_max_radius ||
            gb.radius > params_.peg_max_radius ||
            (ga.centroid - gb.centroid).head<2>().norm() > params_.peg_max_radius)
          continue;
        ga.members.insert(ga.members.end(), gb.members.begin(), gb.members.end());
        std::sort(ga.members.begin(), ga.members.end());
        describe(ga);
        groups.erase(groups.begin() + static_cast<std::ptrdiff_t>(b));
        merged = true;
      }
  }
  // Groups too small to be anything (noise) go; what is left is measured by its area, not by its
  // number of points (which falls with the square of the distance).
  groups.erase(std::remove_if(groups.begin(), groups.end(),
                              [&](const Group& g) { return g.members.size() < 5 || g.area < params_.min_group_area; }),
               groups.end());
  // Rings of different colours touching: points of two ring-like groups within the clustering
  // distance of each other.
  for (std::size_t a = 0; a < groups.size(); ++a)
    for (std::size_t b = a + 1; b < groups.size(); ++b) {
      const Group& ga = groups[a];
      const Group& gb = groups[b];
      if (ga.colour < 0 || gb.colour < 0 || ga.colour == gb.colour || ga.peg_like || gb.peg_like) continue;
      const double reach = ga.radius + gb.radius + params_.cluster_tolerance;
      if ((ga.centroid - gb.centroid).head<2>().norm() > reach) continue;
      bool touch = false;
      const std::size_t sa = (ga.members.size() + 199) / 200, sb = (gb.members.size() + 199) / 200;
      for (std::size_t i = 0; i < ga.members.size() && !touch; i += sa)
        for (std::size_t j = 0; j < gb.members.size() && !touch; j += sb)
          touch = (pts[ga.members[i]].p - pts[gb.members[j]].p).norm() <= params_.cluster_tolerance;
      if (touch) out.missing |= core::kPerceptRingsTouching;
    }

  auto add_segment = [&](Segment::Kind kind, int colour, const std::vector<int>& members) {
    if (!seg) return;
    Segment s;
    s.kind = kind;
    s.colour = colour;
    for (const int pi : members) s.pixels.push_back(pts[pi].pix);
    seg->segments.push_back(std::move(s));
  };

  // 5. Rings, per colour: ring-like groups, largest first, each merged with the same-colour
  //    groups near it (a ring split by an occluder) into a candidate; every candidate is fitted
  //    with the ring's model; the candidate with a good fit and the most points is the ring, the
  //    others are unknown objects. A good fit: most points within k sigma of the torus and their
  //    rms within ring_max_rms plus the noise they carry.
  for (int col = 0; col < core::kColourCount; ++col) {
    const double R = ring_major_[col], r = ring_minor_[col];
    std::vector<int> order;
    for (int gi = 0; gi < static_cast<int>(groups.size()); ++gi)
      if (groups[gi].colour == col && !groups[gi].peg_like) order.push_back(gi);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return groups[a].members.size() > groups[b].members.size(); });
    std::vector<bool> taken(groups.size(), false);
    struct Candidate {
      std::vector<int> members;
      std::vector<Vec3> points;
      std::vector<double> sigma;
      TorusFit fit;
      double noise_rms = 0;
    };
    std::vector<Candidate> cands;
    for (const int seed : order) {
      if (taken[seed]) continue;
      Candidate cand;
      for (const int gi : order) {
        if (taken[gi] || (groups[gi].centroid - groups[seed].centroid).norm() > 2 * (R + r)) continue;
        taken[gi] = true;
        cand.members.insert(cand.members.end(), groups[gi].members.begin(), groups[gi].members.end());
      }
      std::sort(cand.members.begin(), cand.members.end());
      cand.points.reserve(cand.members.size());
      double ss = 0;
      for (const int pi : cand.members) {
        cand.points.push_back(pts[pi].p);
        cand.sigma.push_back(sigma_of(pts[pi]));
        ss += cand.sigma.back() * cand.sigma.back();
      }
      cand.noise_rms = std::sqrt(ss / static_cast<double>(cand.members.size()));
      cand.fit = fit_torus(cand.points, R, r, params_.fit_axis, cand.sigma, &eye);
      cands.push_back(std::move(cand));
    }
    int best = -1;
    for (int k = 0; k < static_cast<int>(cands.size()); ++k) {
      const auto& c = cands[k];
      if (!c.fit.ok || c.fit.inlier_fraction < params_.ring_min_inliers ||
          c.fit.inlier_rms > params_.ring_max_rms + 1.5 * c.noise_rms)
        continue;
      if (best < 0 || c.points.size() > cands[best].points.size()) best = k;
    }
    for (int k = 0; k < static_cast<int>(cands.size()); ++k) {
      if (k == best) continue;
      out.missing |= core::kPerceptUnknownObject;
      add_segment(Segment::kUnknown, col, cands[k].members);
    }
    if (best < 0) continue;
    const auto& c = cands[best];
    // A ring the image border cuts: its fit holds as long as its points still cover enough of
    // its circle (measured over the camera sector: within 1 mm from half of it; from a fifth
    // and less, 4 cm off: test_camera_border.cpp), and then what is out of the image is not a
    // part hidden (partial), only one not seen: sectors whose rim lies outside the image count
    // as seen for `partial`.
    std::array<bool, 16> sectors = angular_sectors(c.points, c.fit.centre, c.fit.axis);
    int seen = 0;
    for (const bool hit : sectors) seen += hit ? 1 : 0;
    const double coverage = seen / 16.0;
    if (rim_cut_by_border(cam, c.fit.centre, c.fit.axis, R + r, 2.0 * stride)) {
      out.missing |= core::kPerceptObjectAtImageEdge;
      if (coverage < params_.border_min_coverage) {
        add_segment(Segment::kUnknown, col, c.members);
        continue;
      }
      const Vec3 a = c.fit.axis.normalized(), e1 = a.unitOrthogonal(), e2 = a.cross(e1);
      for (int k = 0; k < 16; ++k) {
        if (sectors[static_cast<std::size_t>(k)]) continue;
        const double th = -3.141592653589793 + (k + 0.5) * 3.141592653589793 / 8;
        if (outside_image(cam, c.fit.centre + R * (std::cos(th) * e1 + std::sin(th) * e2), 2.0 * stride)) ++seen;
      }
    }
    auto& ring = out.rings[col];
    ring.found = true;
    ring.colour = col;
    ring.centre = c.fit.centre;
    ring.axis = c.fit.axis;
    ring.grasp = grasp_point(c.fit.centre, c.fit.axis, R);
    ring.points = static_cast<int32_t>(c.points.size());
    ring.fit_rms = c.fit.rms;
    ring.partial = seen / 16.0 < params_.partial_coverage;
    if (ring.partial) out.missing |= core::kPerceptRingPartial;
    add_segment(Segment::kRing, col, c.members);
  }

  // 6. Pegs (only when not calibrated: calibrated pegs were removed before clustering), fitted
  //    along their rays (fit_peg) standing on the plane.
  //    A colour of one peg (or of none the board knows, whose slot is free) has one slot: its
  //    largest peg-like group; a colour several pegs share fills its slots by position, largest
  //    group first, each taking the slot of the nearest of the board's pegs of that colour.
  for (int col = 0; col < core::kColourCount; ++col) {
    const bool shared = colour_slot_[static_cast<std::size_t>(col)] == -2;
    const int own_slot = colour_slot_[static_cast<std::size_t>(col)] >= 0
                             ? colour_slot_[static_cast<std::size_t>(col)]
                             : (col < core::kMaxPegs && peg_colour_[static_cast<std::size_t>(col)] < 0 ? col : -1);
    int best = -1;
    std::vector<int> by_area;
    for (int gi = 0; gi < static_cast<int>(groups.size()); ++gi) {
      const auto& g = groups[gi];
      if (g.colour != col || !g.peg_like) continue;
      if (best < 0 || g.area > groups[best].area) best = gi;
      by_area.push_back(gi);
    }
    if (shared) std::stable_sort(by_area.begin(), by_area.end(), [&](int a, int b) { return groups[a].area > groups[b].area; });
    double prad = 0.006;  // the peg model of the colour
    for (int k = core::kMaxPegs - 1; k >= 0; --k)
      if (peg_colour_[static_cast<std::size_t>(k)] == col) prad = peg_radius_[static_cast<std::size_t>(k)];
    if (own_slot >= 0) prad = peg_radius_[static_cast<std::size_t>(own_slot)];
    for (const int gi : by_area) {
      const auto& g = groups[gi];
      if ((!shared && (gi != best || own_slot < 0)) || use_calibration) {
        out.missing |= core::kPerceptUnknownObject;  // a second peg of a colour, or a new one
        add_segment(Segment::kUnknown, col, g.members);
        continue;
      }
      std::vector<Vec3> pp, fp;
      std::vector<double> ps, fs;
      std::vector<std::size_t> member_pix;
      for (const int pi : g.members) {
        pp.push_back(pts[pi].p);
        ps.push_back(sigma_of(pts[pi]));
        member_pix.push_back(pts[pi].pix);
      }
      // The sampled pixels next to the peg's that are not the peg (they saw past it, or something in
      // front): the fit may not stop the rays of the former.
      std::sort(member_pix.begin(), member_pix.end());
      std::vector<std::size_t> free_pix;
      for (const std::size_t i : member_pix) {
        const int u = static_cast<int>(i % w), v = static_cast<int>(i / w);
        for (int dv = -stride; dv <= stride; dv += stride)
          for (int du = -stride; du <= stride; du += stride) {
            if (u + du < 0 || v + dv < 0 || u + du >= w || v + dv >= h) continue;
            const std::size_t j = static_cast<std::size_t>(v + dv) * w + (u + du);
            if (!std::binary_search(member_pix.begin(), member_pix.end(), j)) free_pix.push_back(j);
          }
      }
      std::sort(free_pix.begin(), free_pix.end());
      free_pix.erase(std::unique(free_pix.begin(), free_pix.end()), free_pix.end());
      for (const std::size_t j : free_pix) {
        const float* q = &frame.xyz[3 * j];
        if (!std::isfinite(q[2])) continue;
        Sample s;
        s.p = rot * Vec3(q[0], q[1], q[2]) + eye;
        s.depth = q[2];
        fp.push_back(s.p);
        fs.push_back(sigma_of(s));
      }
      const PegFit fit = fit_peg(pp, ps, prad, plane_z_at(g.centroid.x(), g.centroid.y()), eye, fp, fs);
      if (!fit.ok) continue;
      if (rim_cut_by_border(cam, fit.top, Vec3::UnitZ(), prad, 2.0 * stride) ||
          rim_cut_by_border(cam, Vec3(fit.top.x(), fit.top.y(), plane_z_at(fit.top.x(), fit.top.y())), Vec3::UnitZ(), prad, 2.0 * stride)) {
        out.missing |= core::kPerceptObjectAtImageEdge;
        add_segment(Segment::kUnknown, col, g.members);
        continue;
      }
      int slot = own_slot;
      if (shared) {
        double nearest = peg_match_[static_cast<std::size_t>(col)];
        slot = -1;
        for (int k = 0; k < core::kMaxPegs; ++k) {
          if (peg_colour_[static_cast<std::size_t>(k)] != col) continue;
          const double d = (fit.top.head<2>() - peg_nominal_[static_cast<std::size_t>(k)]).norm();
          if (d <= nearest) {
            nearest = d;
            slot = k;
          }
        }
      }
      if (slot < 0 || out.pegs[static_cast<std::size_t>(slot)].found) {
        out.missing |= core::kPerceptUnknownObject;  // no peg of the board's there, or its slot already found
        add_segment(Segment::kUnknown, col, g.members);
        continue;
      }
      out.pegs[static_cast<std::size_t>(slot)].found = true;
      out.pegs[static_cast<std::size_t>(slot)].colour = col;
      out.pegs[static_cast<std::size_t>(slot)].top = fit.top;
      add_segment(Segment::kPeg, col, g.members);
    }
  }
  for (const auto& g : groups)
    if (g.colour < 0) {
      out.missing |= core::kPerceptUnknownObject;
      add_segment(Segment::kUnknown, -1, g.members);
    }
  expected_missing(out);
  return out;
}

}  // namespace surgauto::camera
