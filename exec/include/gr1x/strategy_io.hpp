// gr1x — reading and writing explicit strategies (gr1x/strategy.hpp).
//
// Formats:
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

#include <iosfwd>
#include <string>
#include <string_view>

#include "gr1x/spec.hpp"
#include "gr1x/strategy.hpp"

namespace gr1x {

enum class StrategyFormat { Gr1xJson, SlugsJson, Aut, Dot };

const char* to_string(StrategyFormat f);
// "gr1x-json", "slugs-json", "aut", "dot"; throws Error (Usage) otherwise.
StrategyFormat parse_strategy_format(std::string_view name);
// From the file name: *.slugs.json → slugs-json, *.json → gr1x-json,
// *.aut → aut, *.dot / *.gv → dot; throws Error (Usage) otherwise.
StrategyFormat strategy_format_for_path(const std::string& path);

void write_strategy(std::ostream& out, const Strategy& strategy, StrategyFormat format);
std::string strategy_to_string(const Strategy& strategy, StrategyFormat format);
// Writes to a file; an unwritable file is an Error (Input).
void write_strategy_file(const std::string& path, const Strategy& strategy, StrategyFormat format);

// Parses a strategy in gr1x-json, slugs-json or aut (detected from the text).
// `spec` names the inputs for slugs' formats (required for them) and is
// checked against the strategy's variables when given. Malformed text is an
// Error (Input) with file:line and what was expected.
Strategy parse_strategy(std::string_view text, const std::string& file = "<input>", const Spec* spec = nullptr);
Strategy read_strategy_file(const std::string& path, const Spec* spec = nullptr);

}  // namespace gr1x
