// The topopose command-line tool: one subcommand per stage, plus the
// pipeline (run), evaluation, synthetic captures, pictures and the demo.
// Both executables (the front end topopose and the full tool) start here;
// each holds the commands linked into it (commandRegistry) and lists them all.
#include "command.h"
#include "command_list.h"

#include "topopose/common/error.h"

#include <algorithm>
#include <iostream>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace topopose::app {

std::vector<CommandDef>& commandRegistry() {
  static std::vector<CommandDef> registry;
  return registry;
}

}  // namespace topopose::app

namespace {

// Edits (insertions, deletions, substitutions, swaps of two neighbours) that
// turn a into b: the optimal string alignment distance.
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1,
                          d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

// The name a mistyped one most likely meant: the nearest within a third of
// its length (at least one edit), or the only one it begins; "" when none.
std::string nearestName(const std::string& typed, const std::vector<std::string>& names) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(1, typed.size() / 3) + 1;
  for (const std::string& n : names) {
    const std::size_t d = editDistance(typed, n);
    if (d < best_d) best_d = d, best = n;
  }
  if (!best.empty() || typed.size() < 3) return best;
  for (const std::string& n : names)
    if (n.compare(0, typed.size(), typed) == 0) {
      if (!best.empty()) return "";  // two names begin so: no guess
      best = n;
    }
  return best;
}

// After a parse error: for each --option of the command line that the
// command does not have, the one it probably meant.
void suggestOptions(const CLI::App& app, int argc, char** argv) {
  const CLI::App* cmd = &app;
  if (argc > 1) {
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
      if (sub->get_name() == argv[1]) cmd = sub;
  }
  std::vector<std::string> names;
  // Its own options and those of its option groups (nameless subcommands).
  std::function<void(const CLI::App*)> collect = [&](const CLI::App* a) {
    for (const CLI::Option* opt : a->get_options())
      for (const std::string& n : opt->get_lnames()) names.push_back("--" + n);
    for (const CLI::App* g : a->get_subcommands([](const CLI::App* s) { return s->get_name().empty(); }))
      collect(g);
  };
  collect(cmd);
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg.rfind("--", 0) != 0 || arg.size() < 3) continue;
    arg = arg.substr(0, arg.find('='));
    if (std::find(names.begin(), names.end(), arg) != names.end()) continue;
    const std::string guess = nearestName(arg, names);
    std::cerr << "topopose" << (cmd == &app ? "" : " " + cmd->get_name()) << ": no option " << arg
              << (guess.empty() ? "" : "; did you mean " + guess + "?") << " (topopose"
              << (cmd == &app ? "" : " " + cmd->get_name()) << " --help lists them)\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  using topopose::app::commandRegistry;
  std::map<std::string, const topopose::app::CommandDef*> defs;
  for (const auto& d : commandRegistry()) defs[d.name] = &d;
  const std::vector<topopose::app::CommandText>& commands = topopose::app::commandList();
  const auto listed = [&](const std::string& name) {
    return std::any_of(commands.begin(), commands.end(),
                       [&](const auto& c) { return c.name == name; });
  };

  if (argc > 1 && argv[1][0] != '-' && !defs.count(argv[1])) {
    // A command of the list that this executable does not hold: the front
    // end hands it, before any parsing, to the full tool.
    if (listed(argv[1])) {
      if (const std::optional<int> status = topopose::app::runElsewhere(argv)) return *status;
    } else {
      std::vector<std::string> names;
      for (const auto& c : commands) names.push_back(c.name);
      const std::string guess = nearestName(argv[1], names);
      std::cerr << "topopose: unknown command \"" << argv[1] << "\""
                << (guess.empty() ? "" : "; did you mean " + guess + "?") << " The commands are:";
      for (const auto& c : commands) std::cerr << " " << c.name;
      std::cerr << " (topopose --help tells more)\n";
      return 1;
    }
  }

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

  std::function<int()> action;
  for (const auto& [name, description] : commands) {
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

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int status = app.exit(e) == 0 ? 0 : 1;
    if (status != 0) suggestOptions(app, argc, argv);
    return status;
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
