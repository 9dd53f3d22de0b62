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

bool is_utf8(std::string_view s);
// Bytes outside printable ASCII (and the backslash) as \xNN, for messages.
std::string escaped(std::string_view s);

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

// The largest id, goal or rank a strategy file may hold (0xffffffff is
// Strategy::kNoState).
constexpr std::uint64_t kMaxNumber = 0xfffffffeu;
// "NAME is too large: 4294967295 (at most 4294967294)".
std::string too_large(const std::string& what, std::string_view number, std::uint64_t limit);

// Fills st.inputs/outputs/spec_name from the spec after checking that the
// file's variable list `vars` (inputs first) is the spec's.
void split_variables(Strategy& st, const std::vector<std::string>& vars, const StrategyReadOptions& options);

// Collects a reader's nodes in the order the file gives them (ids in any
// order), under the memory budget, and lays them out by id at the end.
// Before the first node the reader sets st.player, the variables and
// st.words_per_node. `what` names a node in messages ("node", "state").
class NodeAssembler {
 public:
  NodeAssembler(Strategy& st, const StrategyReadOptions& options, std::string_view text, const char* what);

  // Starts node `id` (`line`: where, 0 = unknown). An id given twice, or too
  // large for a file of this size to hold every smaller id, is an Error.
  void begin(std::uint64_t id, std::uint32_t goal, std::uint8_t flags = 0, std::uint32_t blocked = 0, int line = 0);
  void set_flag(std::uint8_t flag);  // of the current node
  void set_value(VarId v);           // variable v of the current node is 1
  void add_successor(std::uint64_t id);
  // Checks that the ids are 0..n-1 and every successor exists; lays out the
  // nodes and the successor CSR by id.
  void finish();
  std::size_t nodes() const { return ids_.size(); }

 private:
  void check_budget();
  std::string at(std::size_t slot) const;  // "state 5 (line 7)"

  Strategy& st_;
  const StrategyReadOptions& options_;
  const char* what_;
  std::size_t text_bytes_;
  std::size_t budget_;
  std::uint64_t id_limit_;             // ids must be below: each node takes more than 8 bytes of text
  std::vector<std::uint32_t> ids_;     // slot (file order) -> id
  std::vector<int> lines_;             // slot -> line
  std::vector<std::uint64_t> defined_;  // bit per id
  std::size_t max_id_ = 0;
};


}  // namespace gr1x::detail
