#include "cli_common.hpp"
namespace surgauto::harness {
void register_rules_commands(CLI::App&) {}
}  // namespace surgauto::harness
