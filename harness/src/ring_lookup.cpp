// Colour to ring index (ring_lookup.hpp).
#include "ring_lookup.hpp"

namespace surgauto::harness {

int task_ring_of_colour(const core::TaskSettings& task, int colour) noexcept {
  // The last match, as settings_for_board's sequence lookup (the same one when colours are distinct).
  int ring = -1;
  for (int k = 0; k < task.ring_count; ++k)
    if (task.ring_colour[static_cast<std::size_t>(k)] == colour) ring = k;
  return ring;
}

int plant_ring_of_colour(const std::vector<scene::Ring>& rings, int colour) noexcept {
  for (std::size_t i = 0; i < rings.size(); ++i)
    if (static_cast<int>(rings[i].colour) == colour) return static_cast<int>(i);
  return -1;
}

}  // namespace surgauto::harness
