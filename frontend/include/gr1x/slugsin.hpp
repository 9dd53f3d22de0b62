// slugsin — the input format of the slugs GR(1) synthesizer.
// Format: ../docs/gr1-semantics.md ("slugsin, the interchange format").
#pragma once

#include <iosfwd>
#include <string>

#include "gr1x/spec.hpp"

namespace gr1x {

// Parses slugsin text. `file` names the input in error messages. Throws
// gr1x::Error (Input) with file:line:column and what was expected.
Spec parse_slugsin(const std::string& text, const std::string& file = "<input>");
// Reads and parses a file; an unreadable file is an Input error.
Spec read_slugsin_file(const std::string& path);

// Writes the spec as slugsin, one formula per line in prefix notation.
void write_slugsin(std::ostream& out, const Spec& spec);
std::string to_slugsin(const Spec& spec);

}  // namespace gr1x
