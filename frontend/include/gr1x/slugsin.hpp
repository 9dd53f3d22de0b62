// slugsin — the input format of the slugs GR(1) synthesizer.
// Format: docs/formats.md ("slugsin").
//
// Reading. Sections [INPUT] [OUTPUT] [ENV_INIT] [SYS_INIT] [ENV_TRANS]
// [SYS_TRANS] [ENV_LIVENESS] [SYS_LIVENESS] may come in any order and may be
// repeated (a repeated section appends). Variables may be used before the
// section that declares them. `#` starts a comment anywhere a token may start.
// One formula per line, in prefix notation: `! f`, `& f g`, `| f g`, `^ f g`,
// `1`, `0`, `x`, `x'`, and `$ N f0 … fN-1` (N shared subformulas; the value is
// fN-1, and `? i` inside refers to fi, i below the element being read; nested
// `$` blocks open their own scope, as in slugs). Every line's formula is
// checked against its section (ENV_INIT: unprimed inputs; SYS_INIT: no
// primes; ENV_TRANS: no primed outputs). Parsing uses an explicit stack, so
// deep nesting cannot overflow the call stack, and takes time linear in the
// input.
//
// Writing. One formula per line; a formula whose DAG shares compound
// subformulas is written with one `$` block so the text stays linear in the
// DAG's size; other formulas are written exactly as gr1x::to_prefix renders
// them. parse_slugsin(to_slugsin(spec)) gives an equivalent spec (same
// variables in the same order, equivalent formulas part by part).
#pragma once

#include <cstddef>
#include <iosfwd>
#include <string>
#include <string_view>

#include "gr1x/spec.hpp"

namespace gr1x {

// What one parse did, for tests that pin the reader's cost: linear in the
// tokens, whatever the shape of the formulas.
struct SlugsinParseStats {
  std::size_t tokens = 0;         // tokens of the formula lines
  std::size_t operand_moves = 0;  // operands put into or moved between & / | lists
};

// Parses slugsin text. `file` names the input in error messages and becomes
// Spec::name. Fills the *_origin vectors (line and text of every formula).
// Throws gr1x::Error (Input) with file:line:column and what was expected,
// also for a declared name that is not a variable name (see
// is_slugsin_variable_name). `stats`, when given, receives the parse's counts.
Spec parse_slugsin(const std::string& text, const std::string& file = "<input>",
                   SlugsinParseStats* stats = nullptr);
// Reads and parses a file: a regular file of at most 256 MiB, or an Input error.
Spec read_slugsin_file(const std::string& path);

// Writes the spec as slugsin. Throws gr1x::Error (Input) when a variable name
// cannot be written as a slugsin token (see is_slugsin_variable_name), at the
// first formula that uses it.
void write_slugsin(std::ostream& out, const Spec& spec);
std::string to_slugsin(const Spec& spec);

// What a slugsin variable may be called: well-formed UTF-8, one token — no
// space, `'` or control character (tab, line break and NUL included) —, not
// starting with `#` or `[`, and not one of the operator or constant tokens
// `! & | ^ $ ? 0 1`. Such a name is also a JSON string as it is.
bool is_slugsin_variable_name(std::string_view name);

}  // namespace gr1x
