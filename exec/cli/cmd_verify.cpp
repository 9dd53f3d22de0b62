// STUB: being written.
#include "commands.hpp"
#include "gr1x/error.hpp"

namespace gr1x::cli {

const char* const kVerifyHelp = "usage: gr1x verify (not implemented yet)\n";

int cmd_verify(const Args&) { throw Error(ErrorKind::Usage, "gr1x verify is not implemented yet"); }

}  // namespace gr1x::cli
