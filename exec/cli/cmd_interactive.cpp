// STUB: being written.
#include "commands.hpp"
#include "gr1x/error.hpp"

namespace gr1x::cli {

const char* const kInteractiveHelp = "usage: gr1x interactive (not implemented yet)\n";

int cmd_interactive(const Args&) { throw Error(ErrorKind::Usage, "gr1x interactive is not implemented yet"); }

}  // namespace gr1x::cli
