// STUB: being written.
#include "commands.hpp"
#include "gr1x/error.hpp"

namespace gr1x::cli {

const char* const kSolveHelp = "usage: gr1x solve (not implemented yet)\n";

int cmd_solve(const Args&) { throw Error(ErrorKind::Usage, "gr1x solve is not implemented yet"); }

}  // namespace gr1x::cli
