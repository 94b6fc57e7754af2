#pragma once
// The controller's settings as text: one "name value..." line per setting of
// core::visit_settings(), in its order, numbers in their shortest round-trip form, so that a
// session records exactly the settings its core ran with and a changed default shows as a
// changed line. Vec3: three numbers; the per-ring arrays: kMaxRings numbers (read: 1 .. kMaxRings, the rest keep their value); bool: 0 or 1;
// enums: their integer code.
//
// parse_settings() is strict: every setting exactly once (any order), no unknown names, values
// of the right kind. Errors are InputErrors naming the text's name, the line and the setting.
#include <string>

#include "surgauto/core/controller_config.hpp"

namespace surgauto::io {

std::string format_settings(const core::ControllerSettings& settings);
core::ControllerSettings parse_settings(const std::string& text, const std::string& name);

}  // namespace surgauto::io
