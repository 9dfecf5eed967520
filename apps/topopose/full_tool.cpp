// The full tool (topopose-full): every command is linked in, so a command
// it does not hold is one this version was built without.
#include "command.h"

namespace topopose::app {

std::optional<int> runElsewhere(char** /*argv*/) { return std::nullopt; }

}  // namespace topopose::app
