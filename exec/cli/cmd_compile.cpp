// STUB: being written.
#include "commands.hpp"
#include "gr1x/error.hpp"

namespace gr1x::cli {

const char* const kCompileHelp = "usage: gr1x compile (not implemented yet)\n";

int cmd_compile(const Args&) { throw Error(ErrorKind::Usage, "gr1x compile is not implemented yet"); }

}  // namespace gr1x::cli
