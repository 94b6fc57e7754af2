#include "surgauto/sim/verdict.hpp"

#include <cmath>

namespace surgauto::sim {

bool hole_around_peg_axis(const RingState& ring, const scene::Ring& geometry, const scene::Peg& peg,
                          double table_height) noexcept {
  const Eigen::Vector3d& n = ring.axis;
  // A ring standing on its edge (axis near horizontal) has no hole a vertical axis goes through.
  if (std::abs(n.z()) < 1e-6) return false;
  const Eigen::Vector3d foot(peg.base.x(), peg.base.y(), table_height);
  const double t = n.dot(ring.centre - foot) / n.z();
  const Eigen::Vector3d hit = foot + t * Eigen::Vector3d::UnitZ();
  if (hit.z() < table_height || hit.z() > table_height + peg.height) return false;
  return (hit - ring.centre).norm() < geometry.major_radius - geometry.minor_radius;
}

Verdict judge(const WorldState& state, const scene::Board& board, const RestRule& rest) {
  Verdict v;
  const size_t n = std::min(state.rings.size(), board.rings.size());
  for (size_t i = 0; i < n; ++i) {
    const RingState& rs = state.rings[i];
    const scene::Ring& ring = board.rings[i];
    RingVerdict rv;
    for (size_t p = 0; p < board.pegs.size() && rv.around_peg < 0; ++p)
      if (hole_around_peg_axis(rs, ring, board.pegs[p], state.table_height)) rv.around_peg = static_cast<int>(p);
    rv.at_rest = rs.rest_s >= rest.min_rest_s;
    const scene::Peg* goal = scene::peg_in_slot(board, ring.goal());
    rv.threaded = rv.at_rest && goal && rv.around_peg >= 0 && &board.pegs[static_cast<size_t>(rv.around_peg)] == goal;
    rv.off_table = rs.centre.z() < state.table_height - kOffTableDrop_m;
    v.threaded += rv.threaded ? 1 : 0;
    v.off_table += rv.off_table ? 1 : 0;
    v.rings.push_back(rv);
  }
  return v;
}

}  // namespace surgauto::sim
