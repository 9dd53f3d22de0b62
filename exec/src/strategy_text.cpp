// slugs' explicit text format (aut, also LTLMoP's .aut) and Graphviz (dot).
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
// (or "\tWith no successors." for a counter-strategy deadlock).
Strategy read_aut(std::string_view text, const StrategyReadOptions& options) {
  const std::string& file = options.file;
  const Spec* spec = options.spec;
  Strategy st;
  struct Raw {
    std::uint32_t goal = 0, blocked = 0;
    std::vector<std::pair<std::string, bool>> vars;
    std::vector<NodeId> trans;
    bool deadlock = false;
    bool defined = false;
  };
  std::vector<Raw> raw;
  bool env = false, first_state = true;
  std::size_t pos = 0;
  int line_no = 0;
  Raw* pending = nullptr;
  auto parse_uint = [&](std::string_view s, const char* what) {
    std::uint32_t v = 0;
    while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
    while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec != std::errc() || p != s.data() + s.size() || v > 0x7fffffffu)
      fail(file, line_no, std::string("expected ") + what + ", found '" + std::string(s) + "'");
    return v;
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
    if (trimmed.rfind("State ", 0) == 0) {
      if (pending) fail(file, line_no, "expected 'With successors : ...' before the next state");
      const std::size_t with = trimmed.find(" with rank ");
      const std::size_t arrow = trimmed.find(" -> <");
      if (with == std::string_view::npos || arrow == std::string_view::npos || arrow < with || trimmed.back() != '>')
        fail(file, line_no, "expected 'State N with rank R -> <name:0, ...>'");
      const std::uint32_t id = parse_uint(trimmed.substr(6, with - 6), "a state number");
      if (id > 50'000'000) fail(file, line_no, "state number too large");
      if (id >= raw.size()) raw.resize(id + 1);
      if (raw[id].defined) fail(file, line_no, "state " + std::to_string(id) + " is defined twice");
      Raw& r = raw[id];
      r.defined = true;
      std::string_view rank = trimmed.substr(with + 11, arrow - with - 11);
      const bool pair = !rank.empty() && rank.front() == '(';
      if (first_state) env = pair;
      else if (pair != env) fail(file, line_no, "mixed strategy and counter-strategy ranks");
      first_state = false;
      if (pair) {
        const std::size_t comma = rank.find(',');
        if (rank.back() != ')' || comma == std::string_view::npos) fail(file, line_no, "expected a rank '(i,j)'");
        r.goal = parse_uint(rank.substr(1, comma - 1), "a rank");
        r.blocked = parse_uint(rank.substr(comma + 1, rank.size() - comma - 2), "a rank");
      } else {
        r.goal = parse_uint(rank, "a rank");
      }
      std::string_view body = trimmed.substr(arrow + 5, trimmed.size() - arrow - 6);
      while (!body.empty()) {
        std::size_t comma = body.find(", ");
        std::string_view item = body.substr(0, comma);
        body = comma == std::string_view::npos ? std::string_view{} : body.substr(comma + 2);
        const std::size_t colon = item.rfind(':');
        if (colon == std::string_view::npos || colon + 2 != item.size() || (item.back() != '0' && item.back() != '1'))
          fail(file, line_no, "expected 'name:0' or 'name:1', found '" + std::string(item) + "'");
        r.vars.emplace_back(std::string(item.substr(0, colon)), item.back() == '1');
      }
      pending = &r;
    } else if (trimmed.rfind("With successors", 0) == 0) {
      if (!pending) fail(file, line_no, "'With successors' without a state");
      std::string_view rest = trimmed.substr(15);
      while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
      if (rest.empty() || rest.front() != ':') fail(file, line_no, "expected 'With successors : ...'");
      rest.remove_prefix(1);
      while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
      while (!rest.empty()) {
        std::size_t comma = rest.find(',');
        pending->trans.push_back(parse_uint(rest.substr(0, comma), "a successor number"));
        rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
      }
      pending = nullptr;
    } else if (trimmed.rfind("With no successors", 0) == 0) {
      if (!pending) fail(file, line_no, "'With no successors' without a state");
      pending->deadlock = true;
      pending = nullptr;
    } else {
      fail(file, line_no, "expected 'State N with rank R -> <...>' or 'With successors : ...'");
    }
  }
  if (pending) fail(file, line_no, "the last state has no 'With successors' line");
  if (raw.empty()) {
    if (!spec) fail(file, 0, "empty strategy: the spec is needed to name its variables");
    st.inputs = spec->inputs;
    st.outputs = spec->outputs;
    st.marks_initial = false;
    return st;
  }
  for (std::size_t id = 0; id < raw.size(); ++id)
    if (!raw[id].defined) fail(file, 0, "state " + std::to_string(id) + " is referenced or skipped but never defined");
  // Variable names from the first complete node.
  std::vector<std::string> vars;
  for (const Raw& r : raw)
    if (!r.deadlock) {
      for (const auto& [name, value] : r.vars) vars.push_back(name);
      break;
    }
  st.player = env ? Player::Environment : Player::System;
  if (vars.empty() && spec)  // only deadlock nodes: take the names from the spec
    for (VarId v = 0; v < spec->num_vars(); ++v) vars.push_back(spec->var_name(v));
  split_variables(st, vars, options);
  st.marks_initial = false;
  st.words_per_node = std::max<std::size_t>(1, (st.num_vars() + 63) / 64);
  std::vector<std::vector<NodeId>> trans;
  for (std::size_t id = 0; id < raw.size(); ++id) {
    const Raw& r = raw[id];
    const std::size_t expect = r.deadlock ? st.inputs.size() : st.num_vars();
    if (r.vars.size() != expect)
      fail(file, 0, "state " + std::to_string(id) + " lists " + std::to_string(r.vars.size()) + " variables, expected " +
                        std::to_string(expect));
    std::vector<bool> bits(st.num_vars(), false);
    for (std::size_t v = 0; v < r.vars.size(); ++v) {
      if (r.vars[v].first != vars[v])
        fail(file, 0, "state " + std::to_string(id) + " names variable " + std::to_string(v) + " '" + r.vars[v].first +
                          "', expected '" + vars[v] + "'");
      bits[v] = r.vars[v].second;
    }
    st.add_node(bits, r.goal, r.deadlock ? Strategy::kDeadlock : 0, r.blocked);
    trans.push_back(r.trans);
  }
  finish(st, trans, file);
  return st;
}


}  // namespace gr1x::detail
