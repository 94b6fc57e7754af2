// The only translation unit that includes PCL headers (they are heavy: keep them here).
#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include <pcl/ModelCoefficients.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/octree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/segmentation/sac_segmentation.h>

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

// A group of points of one colour within one Euclidean cluster.
struct Group {
  int cluster = 0;
  int colour = -1;
  std::vector<int> members;  // indices into the object arrays
  Vec3 centroid = Vec3::Zero();
  double height = 0;   // highest point above the plane
  double radius = 0;   // largest horizontal distance from the centroid
  bool peg_like = false;
};

}  // namespace

Perceiver::Perceiver(const scene::Board& board, PerceptionParams params) : params_(params) {
  ring_major_.fill(0.03);
  ring_minor_.fill(0.006);
  peg_radius_.fill(0.006);
  for (const auto& r : board.rings) {
    const int c = static_cast<int>(r.colour);
    ring_expected_[c] = true;
    ring_major_[c] = r.major_radius;
    ring_minor_[c] = r.minor_radius;
  }
  for (const auto& p : board.pegs) {
    const int c = static_cast<int>(p.colour);
    peg_expected_[c] = true;
    peg_radius_[c] = p.radius;
  }
  ws_min_ = board.workspace_min;
  ws_max_ = board.workspace_max;
  table_height_ = board.table_height;
  if (params_.stride < 0) params_.stride = 0;
}

core::Percept Perceiver::calibrate(const Frame& frame, Segmentation* segmentation) {
  core::Percept p = run(frame, nullptr, false, segmentation);
  pegs_ = p.pegs;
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
  const int stride = voxel ? 1 : params_.stride > 0 ? params_.stride : std::max(1, (w + 160) / 320);

  auto expected_missing = [&](core::Percept& p) {
    for (int c = 0; c < core::kColourCount; ++c) {
      if (ring_expected_[c] && !p.rings[c].found) p.missing |= core::kPerceptRingMissing;
      if (peg_expected_[c] && !p.pegs[c].found) p.missing |= core::kPerceptPegMissing;
    }
  };
  if (use_calibration) {
    out.pegs = pegs_;
  } else {
    out.missing |= core::kPerceptPegsNotCalibrated;
  }

  // 1. Subsample the organised cloud by pixel stride, into the base frame, cropped to the workspace,
  //    without the gripper's own points.
  std::vector<Vec3> pts;
  std::vector<std::size_t> pix;
  pts.reserve(static_cast<std::size_t>(w / stride + 1) * (h / stride + 1));
  pix.reserve(pts.capacity());
  // The gripper's boxes, made once; a bounding sphere rejects most points cheaply.
  std::array<Box, kGripperBoxes> gboxes;
  Vec3 gcentre = Vec3::Zero();
  double gradius2 = -1;
  if (gripper) {
    gboxes = gripper_boxes(*gripper);
    for (const auto& b : gboxes) gcentre += b.centre / kGripperBoxes;
    double rad = 0;
    for (const auto& b : gboxes) rad = std::max(rad, (b.centre - gcentre).norm() + b.half.norm());
    rad += params_.self_filter_margin;
    gradius2 = rad * rad;
  }
  auto in_gripper = [&](const Vec3& p) {
    if ((p - gcentre).squaredNorm() > gradius2) return false;
    for (const auto& b : gboxes) {
      const Vec3 l = b.axes.transpose() * (p - b.centre);
      if ((l.array().abs() <= b.half.array() + params_.self_filter_margin).all()) return true;
    }
    return false;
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
      if (gripper && in_gripper(p)) continue;
      pts.push_back(p);
      pix.push_back(i);
    }
  }
  std::vector<std::array<uint8_t, 3>> rgb_of(pts.size());
  for (std::size_t k = 0; k < pts.size(); ++k)
    for (int j = 0; j < 3; ++j) rgb_of[k][j] = frame.rgb[3 * pix[k] + j];
  if (voxel && !pts.empty()) {
    // The straightforward pipeline, for comparison: a voxel grid over every cropped point; each
    // voxel's centroid and mean colour, mapped back to the pixel it projects to.
    pcl::PointCloud<pcl::PointXYZRGB>::Ptr full(new pcl::PointCloud<pcl::PointXYZRGB>);
    full->resize(pts.size());
    for (std::size_t k = 0; k < pts.size(); ++k) {
      auto& q = (*full)[k];
      q.x = static_cast<float>(pts[k].x());
      q.y = static_cast<float>(pts[k].y());
      q.z = static_cast<float>(pts[k].z());
      q.r = rgb_of[k][0];
      q.g = rgb_of[k][1];
      q.b = rgb_of[k][2];
    }
    pcl::PointCloud<pcl::PointXYZRGB> down;
    pcl::VoxelGrid<pcl::PointXYZRGB> grid;
    const float leaf = static_cast<float>(params_.voxel_leaf);
    grid.setLeafSize(leaf, leaf, leaf);
    grid.setInputCloud(full);
    grid.filter(down);
    pts.clear();
    pix.clear();
    rgb_of.clear();
    for (const auto& q : down) {
      const Vec3 p(q.x, q.y, q.z);
      double pu = 0, pv = 0;
      if (!project(cam, p, pu, pv)) continue;
      const int iu = std::clamp(static_cast<int>(std::lround(pu)), 0, w - 1);
      const int iv = std::clamp(static_cast<int>(std::lround(pv)), 0, h - 1);
      pts.push_back(p);
      pix.push_back(static_cast<std::size_t>(iv) * w + iu);
      rgb_of.push_back({q.r, q.g, q.b});
    }
  }
  if (coloured * 100 < sampled) out.missing |= core::kPerceptNoColour;
  if (valid_depth < 100 || pts.size() < 100) {
    out.missing |= core::kPerceptNoDepth | core::kPerceptNoTable;
    expected_missing(out);
    return out;
  }

  // 2. RANSAC plane (perpendicular to base z within 15 degrees) on an even subset.
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->resize(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i)
    (*cloud)[i] = pcl::PointXYZ(static_cast<float>(pts[i].x()), static_cast<float>(pts[i].y()),
                                static_cast<float>(pts[i].z()));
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

  // 3. Points above the plane, without the calibrated pegs.
  std::vector<int> obj;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double d = plane.head<3>().dot(pts[i]) + plane[3];
    if (d < params_.min_object_height) {
      if (seg && std::abs(d) <= params_.plane_threshold) seg->table_pixels.push_back(pix[i]);
      continue;
    }
    bool on_peg = false;
    if (use_calibration) {
      for (int c = 0; c < core::kColourCount && !on_peg; ++c) {
        const auto& pg = pegs_[c];
        if (!pg.found) continue;
        const double m = params_.peg_filter_margin;
        on_peg = (pts[i].head<2>() - pg.top.head<2>()).norm() < peg_radius_[c] + m && pts[i].z() < pg.top.z() + m;
      }
    }
    if (!on_peg) obj.push_back(static_cast<int>(i));
  }

  // 4. Euclidean clustering of the object points.
  std::vector<pcl::PointIndices> clusters;
  if (obj.size() >= static_cast<std::size_t>(params_.min_cluster_points)) {
    pcl::PointCloud<pcl::PointXYZ>::Ptr objects(new pcl::PointCloud<pcl::PointXYZ>);
    objects->resize(obj.size());
    for (std::size_t k = 0; k < obj.size(); ++k) (*objects)[k] = (*cloud)[obj[k]];
    // Octree search: FLANN's kd-tree enters an OpenMP region (one thread) per radius query,
    // which costs more than the query itself here.
    pcl::search::Search<pcl::PointXYZ>::Ptr tree(new pcl::search::Octree<pcl::PointXYZ>(0.01));
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
    ec.setClusterTolerance(params_.cluster_tolerance);
    ec.setMinClusterSize(params_.min_cluster_points);
    ec.setMaxClusterSize(static_cast<int>(obj.size()));
    ec.setSearchMethod(tree);
    ec.setInputCloud(objects);
    ec.extract(clusters);
  }

  // 5. Colour groups within each cluster, classified by shape.
  std::vector<Group> groups;
  for (int ci = 0; ci < static_cast<int>(clusters.size()); ++ci) {
    std::array<std::vector<int>, 5> by_colour;  // index colour + 1
    for (const int k : clusters[ci].indices) {
      const int pi = obj[k];
      const uint8_t* c = rgb_of[pi].data();
      by_colour[classify_colour(c[0], c[1], c[2], params_.colours) + 1].push_back(pi);
    }
    int ring_colours = 0;
    for (int col = -1; col < core::kColourCount; ++col) {
      auto& m = by_colour[col + 1];
      const int need = col < 0 ? params_.min_cluster_points : params_.min_colour_points;
      if (static_cast<int>(m.size()) < need) continue;
      Group g;
      g.cluster = ci;
      g.colour = col;
      g.members = std::move(m);
      for (const int pi : g.members) g.centroid += pts[pi];
      g.centroid /= static_cast<double>(g.members.size());
      for (const int pi : g.members) {
        g.height = std::max(g.height, plane.head<3>().dot(pts[pi]) + plane[3]);
        g.radius = std::max(g.radius, (pts[pi].head<2>() - g.centroid.head<2>()).norm());
      }
      g.peg_like = g.height >= params_.peg_min_height && g.radius <= params_.peg_max_radius;
      if (col >= 0 && !g.peg_like) ++ring_colours;
      groups.push_back(std::move(g));
    }
    if (ring_colours >= 2) out.missing |= core::kPerceptRingsTouching;
  }

  auto add_segment = [&](Segment::Kind kind, int colour, const std::vector<int>& members) {
    if (!seg) return;
    Segment s;
    s.kind = kind;
    s.colour = colour;
    for (const int pi : members) s.pixels.push_back(pix[pi]);
    seg->segments.push_back(std::move(s));
  };

  // 6. Rings, per colour: ring-like groups, largest first, each merged with the same-colour
  //    groups near it (a ring split by an occluder) into a candidate; every candidate is fitted
  //    with the ring's model; the candidate with a good fit and the most points is the ring, the
  //    others are unknown objects.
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
      TorusFit fit;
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
      for (const int pi : cand.members) cand.points.push_back(pts[pi]);
      cand.fit = fit_torus(cand.points, R, r, params_.fit_axis);
      cands.push_back(std::move(cand));
    }
    int best = -1;
    for (int k = 0; k < static_cast<int>(cands.size()); ++k) {
      const auto& c = cands[k];
      if (!c.fit.ok || c.fit.rms > params_.ring_max_rms) continue;
      if (best < 0 || c.points.size() > cands[best].points.size()) best = k;
    }
    for (int k = 0; k < static_cast<int>(cands.size()); ++k) {
      if (k == best) continue;
      out.missing |= core::kPerceptUnknownObject;
      add_segment(Segment::kUnknown, col, cands[k].members);
    }
    if (best < 0) continue;
    const auto& c = cands[best];
    auto& ring = out.rings[col];
    ring.found = true;
    ring.colour = col;
    ring.centre = c.fit.centre;
    ring.axis = c.fit.axis;
    ring.grasp = grasp_point(c.fit.centre, c.fit.axis, R);
    ring.points = static_cast<int32_t>(c.points.size());
    ring.fit_rms = c.fit.rms;
    if (angular_coverage(c.points, c.fit.centre, c.fit.axis) < params_.partial_coverage)
      out.missing |= core::kPerceptRingPartial;
    add_segment(Segment::kRing, col, c.members);
  }

  // 7. Pegs (only when not calibrated: calibrated pegs were removed before clustering).
  for (int col = 0; col < core::kColourCount; ++col) {
    int best = -1;
    for (int gi = 0; gi < static_cast<int>(groups.size()); ++gi) {
      const auto& g = groups[gi];
      if (g.colour != col || !g.peg_like) continue;
      if (best < 0 || g.members.size() > groups[best].members.size()) best = gi;
    }
    for (int gi = 0; gi < static_cast<int>(groups.size()); ++gi) {
      const auto& g = groups[gi];
      if (g.colour != col || !g.peg_like) continue;
      if (gi != best || use_calibration) {
        out.missing |= core::kPerceptUnknownObject;  // a second peg of a colour, or a new one
        add_segment(Segment::kUnknown, col, g.members);
        continue;
      }
      std::vector<Vec3> pp;
      for (const int pi : g.members) pp.push_back(pts[pi]);
      const PegFit fit = fit_peg(pp, peg_radius_[col], eye);
      if (!fit.ok) continue;
      out.pegs[col].found = true;
      out.pegs[col].colour = col;
      out.pegs[col].top = fit.top;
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
