/** \file command.h
 * \brief How a subcommand of the topopose CLI registers itself: each
 * cmd_<name>.cpp defines one TOPOPOSE_COMMAND that declares its options on
 * a CLI11 subcommand and returns the action that runs it.
 */
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace topopose::app {

/** \brief Declares the options of a subcommand on `sub` and returns the
 * action to run once they are parsed. The action returns the exit status;
 * it throws InputError for bad input (exit 1) and anything else for an
 * internal error (exit 2). */
using CommandSetup = std::function<std::function<int()>(CLI::App& sub)>;

struct CommandDef {
  std::string name;
  std::string description;
  CommandSetup setup;
};

std::vector<CommandDef>& commandRegistry();

/** \brief Runs `argv[1]`, a command of the tool that this executable does
 * not hold. The front end `topopose` holds only the commands that need no
 * heavy library (docs/ARCHITECTURE.md, "The tool: two executables") and
 * replaces itself with the full tool, which holds them all; the full tool
 * answers nullopt (the command is not built). Defined once per executable:
 * front_end.cpp or full_tool.cpp. */
std::optional<int> runElsewhere(char** argv);

struct CommandRegistrar {
  CommandRegistrar(std::string name, std::string description, CommandSetup setup) {
    commandRegistry().push_back({std::move(name), std::move(description), std::move(setup)});
  }
};

}  // namespace topopose::app

#define TOPOPOSE_CONCAT_INNER(a, b) a##b
#define TOPOPOSE_CONCAT(a, b) TOPOPOSE_CONCAT_INNER(a, b)
/** \brief TOPOPOSE_COMMAND("synth", "one line of help", [](CLI::App& sub) {...}) */
// Variadic, so that commas inside the lambda's braces do not split it.
#define TOPOPOSE_COMMAND(name, description, ...)                         \
  static ::topopose::app::CommandRegistrar TOPOPOSE_CONCAT(topopose_command_, \
                                                           __LINE__)(name, description, __VA_ARGS__)
