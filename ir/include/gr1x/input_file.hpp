// How gr1x reads an input file: regular files only, and at most
// kMaxInputBytes of them, so that `RegionFile: /dev/zero`, a directory or a
// FIFO is an error instead of a hang or an endless read.
#pragma once

#include <cstddef>
#include <string>

#include "gr1x/error.hpp"

namespace gr1x {

inline constexpr std::size_t kMaxInputBytes = std::size_t{256} << 20;  // 256 MiB

// The whole file. `noun` names it in messages ("spec file", "region file");
// errors are Input errors at `cited_at` (the place that named the file), or
// at the file itself when cited_at has no file.
std::string read_input_file(const std::string& path, const std::string& noun,
                            const SourceLocation& cited_at = {});

}  // namespace gr1x
