// slugs' explicit text format (aut, also LTLMoP's .aut) and Graphviz (dot).
#include <algorithm>
#include <charconv>
#include <ostream>

#include "strategy_formats.hpp"

namespace gr1x::detail {

namespace {

using NodeId = Strategy::NodeId;

std::string dot_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

void write_dot(std::ostream& out, const Strategy& st) {
  const bool env = st.player == Player::Environment;
  out << "digraph " << (env ? "counter_strategy" : "strategy") << " {\n"
      << "  node [shape=box, fontname=\"monospace\"];\n";
  for (NodeId n = 0; n < st.num_nodes(); ++n) {
    std::string label = std::to_string(n) + (env ? " env goal " : " goal ") + std::to_string(st.goal[n]);
    if (env) label += " blocks " + std::to_string(st.blocked_goal[n]);
    label += "\\n";
    std::string bits;
    const std::size_t count = st.is_deadlock(n) ? st.inputs.size() : st.num_vars();
    for (std::size_t v = 0; v < count; ++v) {
      const std::string& name = v < st.inputs.size() ? st.inputs[v] : st.outputs[v - st.inputs.size()];
      bits += (bits.empty() ? "" : " ") + std::string(st.value(n, static_cast<VarId>(v)) ? "" : "!") + name;
    }
    label += dot_escape(bits);
    if (st.is_deadlock(n)) label += "\\n(system has no move)";
    out << "  n" << n << " [label=\"" << label << "\"" << (st.is_initial(n) ? ", peripheries=2" : "") << "];\n";
  }
  for (NodeId n = 0; n < st.num_nodes(); ++n)
    for (NodeId m : st.successors(n)) out << "  n" << n << " -> n" << m << ";\n";
  out << "}\n";
}

// ---------------------------------------------------------------------------
// aut

bool is_aut(std::string_view text) { return skip_blanks(text).starts_with("State "); }

// slugs' text layout; counter-strategies as extensionExtractExplicitCounterstrategy.
void write_aut(std::ostream& out, const Strategy& st) {
  const bool env = st.player == Player::Environment;
  for (NodeId n = 0; n < st.num_nodes(); ++n) {
    out << "State " << n << " with rank ";
    if (env) out << '(' << st.goal[n] << ',' << st.blocked_goal[n] << ')';
    else out << st.goal[n];
    out << " -> <";
    if (st.is_deadlock(n)) {
      write_bits(out, st, n, st.inputs.size(), true);
      out << ">\n\tWith no successors.\n";
      continue;
    }
    write_bits(out, st, n, st.num_vars(), true);
    out << ">\n\tWith successors : ";
    write_ids(out, st.successors(n));
    out << '\n';
  }
}


// "State N with rank R -> <a:0, b:1>" then "\tWith successors : 1, 2"
// (or "\tWith no successors." for a counter-strategy deadlock, whose state
// lists the inputs only). The names must be the spec's, in its order.
Strategy read_aut(std::string_view text, const StrategyReadOptions& options) {
  const std::string& file = options.file;
  const Spec* spec = options.spec;
  if (!spec)
    fail(file, 0, "this strategy format does not say which variables are inputs: the spec is needed to read it");
  Strategy st;
  st.inputs = spec->inputs;
  st.outputs = spec->outputs;
  st.spec_name = spec->name;
  st.marks_initial = false;
  st.words_per_node = std::max<std::size_t>(1, (st.num_vars() + 63) / 64);
  NodeAssembler nodes(st, options, text, "state");
  bool first_state = true;
  std::size_t pos = 0;
  int line_no = 0;
  // The state whose successor line comes next: its id, line and how many
  // variables it listed (a deadlock lists the inputs only).
  bool pending = false;
  std::uint64_t pending_id = 0;
  int pending_line = 0;
  std::size_t pending_vars = 0;
  auto parse_number = [&](std::string_view s, const char* what) -> std::uint64_t {
    while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
    while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
    std::uint64_t v = 0;
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    const bool digits = !s.empty() && p == s.data() + s.size();
    if (digits && (ec == std::errc::result_out_of_range || (ec == std::errc() && v > kMaxNumber)))
      fail(file, line_no, too_large(std::string(what).substr(2), s, kMaxNumber));  // "a rank" → "rank"
    if (!digits || ec != std::errc()) fail(file, line_no, std::string("expected ") + what + ", found '" + std::string(s) + "'");
    return v;
  };
  auto check_listed = [&] {
    const std::size_t expect = st.flags.back() & Strategy::kDeadlock ? st.inputs.size() : st.num_vars();
    if (pending_vars != expect)
      fail(file, pending_line,
           "state " + std::to_string(pending_id) + " lists " + std::to_string(pending_vars) + " variables, expected " +
               std::to_string(expect));
  };
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    std::string_view trimmed = line;
    while (!trimmed.empty() && (trimmed.front() == ' ' || trimmed.front() == '\t')) trimmed.remove_prefix(1);
    if (trimmed.empty()) continue;
    if (trimmed.starts_with("State ")) {
      if (pending) fail(file, line_no, "expected 'With successors : ...' before the next state");
      const std::size_t with = trimmed.find(" with rank ");
      const std::size_t arrow = trimmed.find(" -> <");
      if (with == std::string_view::npos || arrow == std::string_view::npos || arrow < with || trimmed.back() != '>')
        fail(file, line_no, "expected 'State N with rank R -> <name:0, ...>'");
      const std::uint64_t id = parse_number(trimmed.substr(6, with - 6), "a state number");
      std::string_view rank = trimmed.substr(with + 11, arrow - with - 11);
      const bool pair = !rank.empty() && rank.front() == '(';
      if (first_state) st.player = pair ? Player::Environment : Player::System;
      else if (pair != (st.player == Player::Environment))
        fail(file, line_no, "mixed strategy and counter-strategy ranks");
      first_state = false;
      std::uint64_t goal = 0, blocked = 0;
      if (pair) {
        const std::size_t comma = rank.find(',');
        if (rank.back() != ')' || comma == std::string_view::npos) fail(file, line_no, "expected a rank '(i,j)'");
        goal = parse_number(rank.substr(1, comma - 1), "a rank");
        blocked = parse_number(rank.substr(comma + 1, rank.size() - comma - 2), "a rank");
      } else {
        goal = parse_number(rank, "a rank");
      }
      nodes.begin(id, static_cast<std::uint32_t>(goal), 0, static_cast<std::uint32_t>(blocked), line_no);
      std::string_view body = trimmed.substr(arrow + 5, trimmed.size() - arrow - 6);
      std::size_t v = 0;
      for (; !body.empty(); ++v) {
        const std::size_t comma = body.find(", ");
        const std::string_view item = body.substr(0, comma);
        body = comma == std::string_view::npos ? std::string_view{} : body.substr(comma + 2);
        const std::size_t colon = item.rfind(':');
        if (colon == std::string_view::npos || colon + 2 != item.size() || (item.back() != '0' && item.back() != '1'))
          fail(file, line_no, "expected 'name:0' or 'name:1', found '" + std::string(item) + "'");
        const std::string_view name = item.substr(0, colon);
        if (v >= st.num_vars())
          fail(file, line_no, "state " + std::to_string(id) + " lists more than the spec's " +
                                  std::to_string(st.num_vars()) + " variables");
        if (name != spec->var_name(static_cast<VarId>(v)))
          fail(file, line_no, "state " + std::to_string(id) + " names variable " + std::to_string(v) + " '" +
                                  std::string(name) + "', the spec has '" + spec->var_name(static_cast<VarId>(v)) + "'");
        if (item.back() == '1') nodes.set_value(static_cast<VarId>(v));
      }
      pending = true;
      pending_id = id;
      pending_line = line_no;
      pending_vars = v;
    } else if (trimmed.starts_with("With successors")) {
      if (!pending) fail(file, line_no, "'With successors' without a state");
      std::string_view rest = trimmed.substr(15);
      while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
      if (rest.empty() || rest.front() != ':') fail(file, line_no, "expected 'With successors : ...'");
      rest.remove_prefix(1);
      while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
      while (!rest.empty()) {
        const std::size_t comma = rest.find(',');
        nodes.add_successor(parse_number(rest.substr(0, comma), "a successor number"));
        rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
      }
      check_listed();
      pending = false;
    } else if (trimmed.starts_with("With no successors")) {
      if (!pending) fail(file, line_no, "'With no successors' without a state");
      nodes.set_flag(Strategy::kDeadlock);
      check_listed();
      pending = false;
    } else {
      fail(file, line_no, "expected 'State N with rank R -> <...>' or 'With successors : ...'");
    }
  }
  if (pending) fail(file, line_no, "the last state has no 'With successors' line");
  nodes.finish();
  return st;
}

}  // namespace gr1x::detail
