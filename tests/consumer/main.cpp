// What a controller author does with the installed package: configure a Controller from the
// installed fixtures (the ontology, the two DMP files and the paper's board, with the paper's ring
// order) through the installed loader, step it through the recorded paper session, and get the
// golden outputs byte for byte.
#include <cstdio>
#include <exception>
#include <string>

#include <surgauto/config/controller_files.hpp>
#include <surgauto/core/controller.hpp>
#include <surgauto/session/replay.hpp>
#include <surgauto/session/session.hpp>

int main() {
  using namespace surgauto;
  const std::string fx = SURGAUTO_FIXTURES;
  try {
    config::TaskOptions opt;
    opt.sequence = {"red", "blue", "green"};
    const core::ControllerConfig cfg = config::load_controller_config(
        fx + "/tasks/peg_and_ring/ontology.owx", fx + "/tasks/peg_and_ring/dmps",
        fx + "/tasks/peg_and_ring/scenarios/paper.yaml", opt);
    core::Controller controller;
    if (controller.configure(cfg) != core::Status::kOk) {
      std::fprintf(stderr, "consumer: configuration rejected: %s: %s\n", controller.config_error().field,
                   controller.config_error().reason);
      return 2;
    }
    const session::Session s = session::parse_session(session::read_text(fx + "/tasks/peg_and_ring/sessions/paper.session.txt.zst"), "paper");
    const std::vector<std::string> action_names = session::session_action_names(s);
    std::vector<std::string> lines;
    core::ControllerOutput out;
    for (const auto& t : s.ticks) {
      controller.step(session::input_of(s, t), out);
      lines.push_back(session::format_output(out, action_names));
    }
    const session::OutputDiff d = session::compare_outputs(lines, session::read_text(fx + "/tasks/peg_and_ring/sessions/paper.outputs.txt.zst"));
    if (d.line != 0) {
      std::fprintf(stderr, "consumer: the outputs %s\n", d.message.c_str());
      return 3;
    }
    std::printf("consumer: %zu ticks, the golden outputs byte for byte; final status %s\n", lines.size(),
                core::status_name(out.status));
    return out.status == core::Status::kTaskDone ? 0 : 4;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 5;
  }
}
