#pragma once
// A percept as JSON text with a fixed key order and numbers that round-trip exactly (so the same
// percept always gives the same bytes, and a byte comparison is a bit comparison).
#include <string>

#include "surgauto/core/percept.hpp"

namespace surgauto::camera {

/// Names of the set PerceptFlag bits, comma-separated ("" when none).
std::string percept_flag_names(uint32_t missing);

std::string percept_json(const core::Percept& percept);

}  // namespace surgauto::camera
