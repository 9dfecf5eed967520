/** \file command_list.h
 * \brief The commands of the tool (FORMATS.md section 6), in the order
 * --help lists them, each with its description: the text that both
 * `topopose --help` and `topopose <name> --help` print.
 */
#pragma once

#include <string>
#include <vector>

namespace topopose::app {

struct CommandText {
  std::string name;
  std::string description;
};

/** \brief Every command, in both executables. Kept apart from the commands'
 * code: the front end holds only some commands, and prints the same help as
 * the full tool, which holds them all (docs/ARCHITECTURE.md, "The tool: two
 * executables"). */
const std::vector<CommandText>& commandList();

}  // namespace topopose::app
