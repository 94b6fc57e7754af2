// surgauto: the command-line program. One subcommand per job; see `surgauto --help`.
#include <cstdio>

#include "cli_common.hpp"

int main(int argc, char** argv) {
  using namespace surgauto::harness;
  CLI::App app{"surgauto: knowledge-based autonomous peg-and-ring task (ontology + DMPs + RGB-D)"};
  app.require_subcommand(1);
  register_motion_commands(app);
#ifdef SURGAUTO_HAVE_KNOWLEDGE
  register_rules_commands(app);
#endif
#ifdef SURGAUTO_HAVE_ROBOT
  register_robot_commands(app);
#endif
#ifdef SURGAUTO_HAVE_CAMERA
  register_camera_commands(app);
#endif
#ifdef SURGAUTO_HAVE_LOOP
  register_loop_commands(app);
#endif
#ifdef SURGAUTO_HAVE_EXPORT
  register_export_commands(app);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitUsage;
  }
  return command_exit_code();
}
