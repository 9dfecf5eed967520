// The topopose command-line tool: one subcommand per stage, plus the
// pipeline (run), evaluation, synthetic captures, pictures and the demo.
#include "command.h"

#include "topopose/common/error.h"

#include <algorithm>
#include <iostream>
#include <map>

namespace topopose::app {

std::vector<CommandDef>& commandRegistry() {
  static std::vector<CommandDef> registry;
  return registry;
}

}  // namespace topopose::app

namespace {

// The subcommands of FORMATS.md section 6, in the order --help lists them.
const std::vector<std::pair<std::string, std::string>> kAllCommands = {
    {"demo", "synthesise a human and a hand capture, run, evaluate and draw them"},
    {"run", "the whole pipeline over every frame of a capture"},
    {"eval", "score results against ground truth (matching rate, false positives)"},
    {"track", "keep left and right through a take (the sequence pass)"},
    {"export", "write a run's labelled parts as trajectories (TRC marker file, CSV)"},
    {"synth", "write a synthetic capture (rig.yaml, silhouettes, ground truth)"},
    {"hull", "stage 1: the voxel hull of one frame (silhouettes, depth images, point clouds)"},
    {"skeletonize", "stage 2: the curvilinear skeleton of a hull (ACK3a thinning)"},
    {"tree", "stage 3: the data tree of a skeleton"},
    {"match", "stage 4: align a data tree with a model tree and label its parts"},
    {"render", "draw a result (hull, skeleton, tree, labelled parts) into a PNG"},
    {"models", "list the built-in model trees, or derive one from a BVH skeleton"},
};

}  // namespace

int main(int argc, char** argv) {
  using topopose::app::commandRegistry;
  CLI::App app{
      "topopose: markerless motion-capture initialization from 3D shape.\n"
      "Labels the parts of a subject (head, hands, feet; fingers; legs and tail) in each\n"
      "frame of a capture by thinning its voxel hull to a curve skeleton and aligning the\n"
      "skeleton's tree with a small model tree. Start with `topopose demo`.",
      "topopose"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("topopose 0.1.0"));
  app.footer("Each command has its own --help. Exit status: 0 done, 1 bad usage or input, "
             "2 internal error.");

  std::map<std::string, const topopose::app::CommandDef*> defs;
  for (const auto& d : commandRegistry()) defs[d.name] = &d;

  std::function<int()> action;
  for (const auto& [name, description] : kAllCommands) {
    CLI::App* sub = app.add_subcommand(name, description);
    auto it = defs.find(name);
    if (it == defs.end()) {
      sub->allow_extras();
      sub->callback([&action, n = name] {
        action = [n] {
          std::cerr << "topopose " << n << ": not built yet in this version of topopose\n";
          return 1;
        };
      });
      continue;
    }
    auto run = std::make_shared<std::function<int()>>(it->second->setup(*sub));
    sub->callback([&action, run] { action = *run; });
  }

  if (argc > 1 && argv[1][0] != '-' && !defs.count(argv[1]) &&
      std::none_of(kAllCommands.begin(), kAllCommands.end(),
                   [&](const auto& c) { return c.first == argv[1]; })) {
    std::cerr << "topopose: unknown command \"" << argv[1] << "\"; the commands are:";
    for (const auto& c : kAllCommands) std::cerr << " " << c.first;
    std::cerr << " (topopose --help tells more)\n";
    return 1;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 1;
  }
  try {
    return action ? action() : 1;
  } catch (const topopose::InputError& e) {
    std::cerr << "topopose: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "topopose: internal error: " << e.what() << "\n";
    return 2;
  }
}
