// The rows of the strategy format table (gr1x/strategy_io.hpp): each
// format's reader, writer and detector, and what the readers share.
//   strategy_json.cpp  gr1x-json and slugs-json
//   strategy_text.cpp  aut (slugs' explicit text format) and dot
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "gr1x/strategy_io.hpp"

namespace gr1x::detail {

Strategy read_gr1x_json(std::string_view text, const StrategyReadOptions& options);
void write_gr1x_json(std::ostream& out, const Strategy& st);
bool is_gr1x_json(std::string_view text);  // a JSON object with a top-level "format" key

Strategy read_slugs_json(std::string_view text, const StrategyReadOptions& options);
void write_slugs_json(std::ostream& out, const Strategy& st);
bool is_json_object(std::string_view text);  // starts with '{'

Strategy read_aut(std::string_view text, const StrategyReadOptions& options);
void write_aut(std::ostream& out, const Strategy& st);
bool is_aut(std::string_view text);  // starts with "State "

void write_dot(std::ostream& out, const Strategy& st);

// --- shared by the writers ---------------------------------------------------

// The first `count` values of node n, ", "-separated; `named` as name:0/1.
void write_bits(std::ostream& out, const Strategy& st, Strategy::NodeId n, std::size_t count, bool named);
// Node ids, ", "-separated.
void write_ids(std::ostream& out, std::span<const Strategy::NodeId> ids);
const std::string& var_name(const Strategy& st, std::size_t v);

// --- shared by the readers ---------------------------------------------------

// An Error (Input) at file:line:column (0 = unknown).
[[noreturn]] void fail(const std::string& file, int line, int column, const std::string& message);
[[noreturn]] inline void fail(const std::string& file, int line, const std::string& message) {
  fail(file, line, 0, message);
}
// 1-based line and column of byte `offset` of `text`.
int line_of(std::string_view text, std::size_t offset);
int column_of(std::string_view text, std::size_t offset);
// The text without leading blanks (spaces, tabs, newlines).
std::string_view skip_blanks(std::string_view text);

// Fills st.inputs/outputs/spec_name from the spec after checking that the
// file's variable list `vars` (inputs first) is the spec's.
void split_variables(Strategy& st, const std::vector<std::string>& vars, const StrategyReadOptions& options);
// Builds the CSR from per-node successor lists, checking every id.
void finish(Strategy& st, const std::vector<std::vector<Strategy::NodeId>>& trans, const std::string& file);

}  // namespace gr1x::detail
