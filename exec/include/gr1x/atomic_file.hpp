// gr1x — writing output files so that a failure leaves no half file.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>

namespace gr1x {

// Calls write(out) on a temporary file in the directory of `path`, then
// renames it onto `path`: readers see the old file or the whole new one,
// and when write() throws (or the disk fills) the temporary file is removed
// and `path` is left as it was. A new file gets the usual mode (0666 less
// the umask), a replaced one keeps its mode; a symbolic link is written
// through. A `path` that exists and is not a regular file (/dev/stdout, a
// pipe) is written directly, as no rename can replace it. Failures to
// create, write or rename are an Error (Input) naming `path`; what write()
// throws is rethrown.
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

}  // namespace gr1x
