#include "cli_common.hpp"

namespace surgauto::harness {
void register_motion_commands(CLI::App& app) { (void)app; }
}  // namespace surgauto::harness
