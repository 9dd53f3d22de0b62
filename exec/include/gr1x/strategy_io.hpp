// gr1x — reading and writing explicit strategies (gr1x/strategy.hpp).
//
// The formats are one table, strategy_formats(): its name (for --format), the
// file extensions that choose it, its reader, writer and detector, and a line
// for help texts. The CLI validates --format, picks the default from a file
// name and writes its help from this table; adding a format is one entry.
//
//   gr1x-json   gr1x's own: player, semantics, engine, inputs and outputs
//               named apart, and per node whether it is initial, the goal it
//               pursues (and for counter-strategies the blocked system goal
//               and deadlock nodes). Read back without the spec.
//   slugs-json  byte for byte the layout of `slugs --jsonOutput`:
//               {"version": 0, "slugs": "0.0.1", "variables": [...],
//               "nodes": {"0": {"rank": goal, "state": [bits], "trans": [ids]}}}
//   aut         slugs' explicit text format, also LTLMoP's .aut:
//               "State 0 with rank 0 -> <a:0, b:1>" / "\tWith successors : 1, 3";
//               counter-strategies as slugs --counterStrategy writes them,
//               "with rank (i,j)" and "\tWith no successors." for deadlocks.
//   dot         Graphviz, for looking at small strategies (write only).
// slugs' formats list the variables inputs first but do not say where the
// inputs end, nor which nodes are initial: their readers take the spec.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gr1x/spec.hpp"
#include "gr1x/strategy.hpp"

namespace gr1x {

enum class StrategyFormat { Gr1xJson, SlugsJson, Aut, Dot };

// What a reader needs besides the text.
struct StrategyReadOptions {
  std::string file = "<input>";  // named in every error
  // Names the inputs for slugs' formats (required for them) and is checked
  // against the strategy's variables when given.
  const Spec* spec = nullptr;
  // Refuse (Error, Resource) a strategy whose text and arrays would pass
  // this many bytes; 0 = default_memory_budget().
  std::size_t max_memory = 0;
};

// One row of the format table.
struct StrategyFormatInfo {
  StrategyFormat format;
  const char* name;                         // "gr1x-json": the --format value
  std::span<const char* const> extensions;  // ".json": a file name ending so defaults to it
  // Parses the whole text; null for write-only formats. Malformed text is an
  // Error (Input) naming the file and, where known, line:column.
  Strategy (*read)(std::string_view text, const StrategyReadOptions& options);
  void (*write)(std::ostream& out, const Strategy& strategy);
  // True when `text` is in this format; readers are tried in table order.
  // Null for write-only formats.
  bool (*detect)(std::string_view text);
  bool utf8_names;          // variable names must be valid UTF-8 (JSON strings)
  const char* description;  // one line, for help texts
};

// Every format, in the order the detectors are tried.
std::span<const StrategyFormatInfo> strategy_formats();
const StrategyFormatInfo& format_info(StrategyFormat format);
// The row named `name`, or null.
const StrategyFormatInfo* find_strategy_format(std::string_view name);
// The names joined by `separator`: "gr1x-json|slugs-json|aut|dot".
std::string strategy_format_names(std::string_view separator);

const char* to_string(StrategyFormat f);
// "gr1x-json", "slugs-json", "aut", "dot"; throws Error (Usage) otherwise.
StrategyFormat parse_strategy_format(std::string_view name);
// From the file name, by the longest extension in the table that ends it
// (*.slugs.json → slugs-json, *.json → gr1x-json, *.aut → aut, *.dot / *.gv
// → dot); throws Error (Usage) otherwise.
StrategyFormat strategy_format_for_path(const std::string& path);

// Throws Error (Input) naming the first variable whose name `format` cannot
// hold: the JSON formats hold valid UTF-8 only. The writers check this
// before writing a byte; callers may check a spec's names before the work.
void check_names_writable(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs,
                          StrategyFormat format);

// The writers check the names first (above); other text (the spec's name,
// the engine, notes) that is not UTF-8 is written with U+FFFD in JSON.
void write_strategy(std::ostream& out, const Strategy& strategy, StrategyFormat format);
std::string strategy_to_string(const Strategy& strategy, StrategyFormat format);
// Writes a file atomically (gr1x/atomic_file.hpp): on any failure nothing is
// left behind. An unwritable file is an Error (Input).
void write_strategy_file(const std::string& path, const Strategy& strategy, StrategyFormat format);

// Parses a strategy in any readable format, detected from the text. Text
// that is empty or blank, or in no readable format, is an Error (Input);
// so is anything malformed, with file:line:column where known (numbers too
// large for their field name the limit). Never lets a library exception
// (JSON, allocation) escape: past the budget is an Error (Resource) with
// the counts read so far.
Strategy parse_strategy(std::string_view text, const StrategyReadOptions& options);
Strategy parse_strategy(std::string_view text, const std::string& file = "<input>", const Spec* spec = nullptr);
// Reads a regular file, refusing directories, devices and pipes (Input) and
// files larger than the budget (Resource) before reading them.
Strategy read_strategy_file(const std::string& path, const StrategyReadOptions& options);
Strategy read_strategy_file(const std::string& path, const Spec* spec = nullptr);

}  // namespace gr1x
