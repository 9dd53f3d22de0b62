// Strategy writers and readers: gr1x-json, slugs-json, aut, dot.
#include "gr1x/strategy_io.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "gr1x/error.hpp"

namespace gr1x {

const char* to_string(StrategyFormat f) {
  switch (f) {
    case StrategyFormat::Gr1xJson: return "gr1x-json";
    case StrategyFormat::SlugsJson: return "slugs-json";
    case StrategyFormat::Aut: return "aut";
    case StrategyFormat::Dot: return "dot";
  }
  return "?";
}

StrategyFormat parse_strategy_format(std::string_view name) {
  for (StrategyFormat f : {StrategyFormat::Gr1xJson, StrategyFormat::SlugsJson, StrategyFormat::Aut, StrategyFormat::Dot})
    if (name == to_string(f)) return f;
  throw Error(ErrorKind::Usage,
              "unknown strategy format '" + std::string(name) + "' (known: gr1x-json, slugs-json, aut, dot)");
}

StrategyFormat strategy_format_for_path(const std::string& path) {
  auto ends_with = [&](std::string_view suffix) {
    return path.size() >= suffix.size() && path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (ends_with(".slugs.json")) return StrategyFormat::SlugsJson;
  if (ends_with(".json")) return StrategyFormat::Gr1xJson;
  if (ends_with(".aut")) return StrategyFormat::Aut;
  if (ends_with(".dot") || ends_with(".gv")) return StrategyFormat::Dot;
  throw Error(ErrorKind::Usage, "cannot tell the strategy format from '" + path +
                                    "' (use .json, .slugs.json, .aut or .dot, or --format)");
}

// ---------------------------------------------------------------------------
// Writers

namespace {

using NodeId = Strategy::NodeId;

void write_bits(std::ostream& out, const Strategy& st, NodeId n, std::size_t count, bool named) {
  for (std::size_t v = 0; v < count; ++v) {
    if (v) out << ", ";
    if (named) out << (v < st.inputs.size() ? st.inputs[v] : st.outputs[v - st.inputs.size()]) << ':';
    out << (st.value(n, static_cast<VarId>(v)) ? '1' : '0');
  }
}

void write_ids(std::ostream& out, std::span<const NodeId> ids) {
  for (std::size_t k = 0; k < ids.size(); ++k) {
    if (k) out << ", ";
    out << ids[k];
  }
}

std::string json_string(const std::string& s) { return nlohmann::json(s).dump(); }

// slugs' extensionExtractExplicitStrategy layout (jsonOutput = true).
void write_slugs_json(std::ostream& out, const Strategy& st) {
  out << "{\"version\": 0,\n \"slugs\": \"0.0.1\",\n\n \"variables\": [";
  for (std::size_t v = 0; v < st.num_vars(); ++v) {
    if (v) out << ", ";
    out << json_string(v < st.inputs.size() ? st.inputs[v] : st.outputs[v - st.inputs.size()]);
  }
  out << "],\n\n \"nodes\": {\n";
  for (NodeId n = 0; n < st.num_nodes(); ++n) {
    out << '"' << n << "\": {\n\t\"rank\": " << st.goal[n] << ",\n\t\"state\": [";
    write_bits(out, st, n, st.num_vars(), false);
    out << "],\n\t\"trans\": [";
    write_ids(out, st.successors(n));
    out << "]\n}";
    if (n + 1 < st.num_nodes()) out << ',';
    out << "\n\n";
  }
  out << "}}\n";
}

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

void write_gr1x_json(std::ostream& out, const Strategy& st) {
  const bool env = st.player == Player::Environment;
  out << "{\"format\": \"gr1x-strategy\", \"version\": 1,\n";
  out << " \"player\": \"" << (env ? "environment" : "system") << "\", \"semantics\": \"" << to_string(st.semantics)
      << "\", \"engine\": " << json_string(st.engine) << ", \"spec\": " << json_string(st.spec_name) << ",\n";
  out << " \"goal\": \""
      << (env ? "environment assumption the node drives towards; blocked: the system goal kept from happening"
              : "system goal the node pursues")
      << "\",\n";
  auto names = [&](const std::vector<std::string>& v) {
    out << '[';
    for (std::size_t k = 0; k < v.size(); ++k) out << (k ? ", " : "") << json_string(v[k]);
    out << ']';
  };
  out << " \"inputs\": ";
  names(st.inputs);
  out << ",\n \"outputs\": ";
  names(st.outputs);
  out << ",\n \"notes\": ";
  names(st.notes);
  out << ",\n \"nodes\": [";
  for (NodeId n = 0; n < st.num_nodes(); ++n) {
    out << (n ? ",\n  " : "\n  ") << "{\"id\": " << n << ", \"initial\": " << (st.is_initial(n) ? "true" : "false")
        << ", \"goal\": " << st.goal[n];
    if (env) out << ", \"blocked\": " << st.blocked_goal[n] << ", \"deadlock\": " << (st.is_deadlock(n) ? "true" : "false");
    out << ", \"state\": [";
    write_bits(out, st, n, st.num_vars(), false);
    out << "], \"trans\": [";
    write_ids(out, st.successors(n));
    out << "]}";
  }
  out << "\n ]}\n";
}

std::string dot_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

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

}  // namespace

void write_strategy(std::ostream& out, const Strategy& strategy, StrategyFormat format) {
  switch (format) {
    case StrategyFormat::Gr1xJson: write_gr1x_json(out, strategy); break;
    case StrategyFormat::SlugsJson: write_slugs_json(out, strategy); break;
    case StrategyFormat::Aut: write_aut(out, strategy); break;
    case StrategyFormat::Dot: write_dot(out, strategy); break;
  }
}

std::string strategy_to_string(const Strategy& strategy, StrategyFormat format) {
  std::ostringstream out;
  write_strategy(out, strategy, format);
  return out.str();
}

void write_strategy_file(const std::string& path, const Strategy& strategy, StrategyFormat format) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw Error(ErrorKind::Input, "cannot write strategy file '" + path + "'");
  write_strategy(out, strategy, format);
  out.flush();
  if (!out) throw Error(ErrorKind::Input, "writing strategy file '" + path + "' failed");
}

// ---------------------------------------------------------------------------
// Readers

namespace {

[[noreturn]] void fail(const std::string& file, int line, const std::string& msg) {
  throw_input_error(SourceLocation{file, line, 0}, msg);
}

int line_of(std::string_view text, std::size_t byte) {
  byte = std::min(byte, text.size());
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(byte), '\n'));
}

// Splits the variable list at the spec's inputs.
void split_variables(Strategy& st, const std::vector<std::string>& vars, const Spec* spec, const std::string& file) {
  if (!spec)
    fail(file, 0, "this strategy format does not say which variables are inputs: the spec is needed to read it");
  if (vars.size() != spec->num_vars())
    fail(file, 0, "the strategy has " + std::to_string(vars.size()) + " variables, the spec " +
                      std::to_string(spec->num_vars()));
  for (std::size_t v = 0; v < vars.size(); ++v)
    if (vars[v] != spec->var_name(static_cast<VarId>(v)))
      fail(file, 0, "variable " + std::to_string(v) + " of the strategy is '" + vars[v] + "', the spec has '" +
                        spec->var_name(static_cast<VarId>(v)) + "'");
  st.inputs = spec->inputs;
  st.outputs = spec->outputs;
  st.spec_name = spec->name;
}

std::uint32_t as_u32(const nlohmann::json& j, const std::string& file, int line, const char* what) {
  if (!j.is_number_unsigned() || j.get<std::uint64_t>() > 0xfffffffeu)
    fail(file, line, std::string("expected a non-negative integer for ") + what);
  return j.get<std::uint32_t>();
}

std::vector<bool> as_bits(const nlohmann::json& j, std::size_t count, const std::string& file, int line) {
  if (!j.is_array()) fail(file, line, "expected \"state\" to be an array of 0/1");
  if (j.size() != count)
    fail(file, line, "\"state\" has " + std::to_string(j.size()) + " values, expected " + std::to_string(count));
  std::vector<bool> bits;
  for (const auto& b : j) {
    if (!b.is_number_unsigned() || b.get<std::uint64_t>() > 1) fail(file, line, "\"state\" values must be 0 or 1");
    bits.push_back(b.get<std::uint64_t>() == 1);
  }
  return bits;
}

void finish(Strategy& st, const std::vector<std::vector<NodeId>>& trans, const std::string& file) {
  for (NodeId n = 0; n < trans.size(); ++n) {
    for (NodeId m : trans[n]) {
      if (m >= trans.size())
        fail(file, 0, "node " + std::to_string(n) + " has successor " + std::to_string(m) + ", which does not exist");
      st.succ.push_back(m);
    }
    st.succ_begin.push_back(static_cast<std::uint32_t>(st.succ.size()));
  }
}

Strategy parse_json(std::string_view text, const std::string& file, const Spec* spec) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::parse_error& e) {
    fail(file, line_of(text, e.byte ? e.byte - 1 : 0), std::string("malformed JSON: ") + e.what());
  }
  if (!doc.is_object()) fail(file, 1, "expected a JSON object");
  Strategy st;
  std::vector<std::vector<NodeId>> trans;
  try {
    if (doc.contains("format")) {
      if (doc["format"] != "gr1x-strategy") fail(file, 1, "unknown \"format\" (expected \"gr1x-strategy\")");
      const bool env = doc.value("player", "system") == "environment";
      st.player = env ? Player::Environment : Player::System;
      st.semantics = doc.value("semantics", "standard") == "robotics" ? Semantics::Robotics : Semantics::Standard;
      st.engine = doc.value("engine", "");
      st.spec_name = doc.value("spec", "");
      st.inputs = doc.at("inputs").get<std::vector<std::string>>();
      st.outputs = doc.at("outputs").get<std::vector<std::string>>();
      if (doc.contains("notes")) st.notes = doc["notes"].get<std::vector<std::string>>();
      st.words_per_node = std::max<std::size_t>(1, (st.num_vars() + 63) / 64);
      const auto& nodes = doc.at("nodes");
      if (!nodes.is_array()) fail(file, 1, "expected \"nodes\" to be an array");
      for (std::size_t k = 0; k < nodes.size(); ++k) {
        const auto& nd = nodes[k];
        if (!nd.is_object()) fail(file, 0, "node " + std::to_string(k) + " is not an object");
        if (as_u32(nd.at("id"), file, 0, "\"id\"") != k)
          fail(file, 0, "node " + std::to_string(k) + " has id " + nd.at("id").dump() + " (ids must be 0, 1, ...)");
        std::uint8_t flags = nd.value("initial", false) ? Strategy::kInitial : 0;
        if (env && nd.value("deadlock", false)) flags |= Strategy::kDeadlock;
        st.add_node(as_bits(nd.at("state"), st.num_vars(), file, 0), as_u32(nd.at("goal"), file, 0, "\"goal\""),
                    flags, env ? as_u32(nd.value("blocked", nlohmann::json(0u)), file, 0, "\"blocked\"") : 0);
        std::vector<NodeId> t;
        for (const auto& id : nd.at("trans")) t.push_back(as_u32(id, file, 0, "a successor id"));
        trans.push_back(std::move(t));
      }
    } else {
      // slugs --jsonOutput
      const auto vars = doc.at("variables").get<std::vector<std::string>>();
      split_variables(st, vars, spec, file);
      st.marks_initial = false;
      st.words_per_node = std::max<std::size_t>(1, (st.num_vars() + 63) / 64);
      const auto& nodes = doc.at("nodes");
      if (!nodes.is_object()) fail(file, 1, "expected \"nodes\" to be an object");
      std::vector<const nlohmann::json*> by_id(nodes.size(), nullptr);
      for (auto it = nodes.begin(); it != nodes.end(); ++it) {
        std::uint32_t id = 0;
        const std::string& key = it.key();
        auto [p, ec] = std::from_chars(key.data(), key.data() + key.size(), id);
        if (ec != std::errc() || p != key.data() + key.size() || id >= by_id.size() || by_id[id])
          fail(file, 0, "node key \"" + key + "\" is not one of 0.." + std::to_string(by_id.size() - 1) + " exactly once");
        by_id[id] = &it.value();
      }
      for (std::size_t k = 0; k < by_id.size(); ++k) {
        const auto& nd = *by_id[k];
        st.add_node(as_bits(nd.at("state"), st.num_vars(), file, 0), as_u32(nd.at("rank"), file, 0, "\"rank\""));
        std::vector<NodeId> t;
        for (const auto& id : nd.at("trans")) t.push_back(as_u32(id, file, 0, "a successor id"));
        trans.push_back(std::move(t));
      }
    }
  } catch (const nlohmann::json::exception& e) {
    fail(file, 0, std::string("unexpected strategy JSON: ") + e.what());
  }
  if (spec && st.player == Player::System && (st.inputs != spec->inputs || st.outputs != spec->outputs))
    fail(file, 0, "the strategy's variables differ from the spec's");
  finish(st, trans, file);
  return st;
}

// "State N with rank R -> <a:0, b:1>" then "\tWith successors : 1, 2"
// (or "\tWith no successors." for a counter-strategy deadlock).
Strategy parse_aut(std::string_view text, const std::string& file, const Spec* spec) {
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
  split_variables(st, vars, spec, file);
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

}  // namespace

Strategy parse_strategy(std::string_view text, const std::string& file, const Spec* spec) {
  std::size_t k = 0;
  while (k < text.size() && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
  if (k < text.size() && text[k] == '{') return parse_json(text, file, spec);
  if (text.substr(k).rfind("State ", 0) == 0 || k == text.size()) return parse_aut(text, file, spec);
  fail(file, line_of(text, k), "not a strategy: expected JSON ('{') or slugs' text format ('State 0 with rank ...')");
}

Strategy read_strategy_file(const std::string& path, const Spec* spec) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorKind::Input, "cannot read strategy file '" + path + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_strategy(ss.str(), path, spec);
}

}  // namespace gr1x
