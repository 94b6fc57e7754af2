#pragma once
// One place that maps a ring's colour to its index: in the task (core::TaskSettings::ring_colour,
// what the controller calls ring i) and on the simulator's table (robot::SimPlant::rings()).
#include <vector>

#include "surgauto/core/controller_config.hpp"
#include "surgauto/scene/board.hpp"

namespace surgauto::harness {

/// The task's ring of colour `colour` (0 .. ring_count - 1), -1 when the task has none. The
/// task's colours are distinct (settings_for_board: the board's distinct rings are the task's).
int task_ring_of_colour(const core::TaskSettings& task, int colour) noexcept;

/// The index in `rings` (the simulator's rings) of the ring of colour `colour`, -1 when none.
int plant_ring_of_colour(const std::vector<scene::Ring>& rings, int colour) noexcept;

}  // namespace surgauto::harness
