// The JSON strategy formats: gr1x-json (gr1x's own) and slugs-json (slugs
// --jsonOutput, byte for byte).
#include <algorithm>
#include <charconv>
#include <nlohmann/json.hpp>
#include <ostream>

#include "strategy_formats.hpp"

namespace gr1x::detail {

namespace {

using NodeId = Strategy::NodeId;

// Names are checked before writing (check_names_writable); other text that
// is not UTF-8 (a spec's file name) gets U+FFFD rather than an exception.
std::string json_string(const std::string& s) {
  return nlohmann::json(s).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

// Notes whether the top-level object has a "format" key; stops there.
class FormatKeyScan : public nlohmann::json_sax<nlohmann::json> {
 public:
  bool found = false;
  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override { return ++depth_, true; }
  bool end_object() override { return --depth_, true; }
  bool start_array(std::size_t) override { return ++depth_, true; }
  bool end_array() override { return --depth_, true; }
  bool key(string_t& k) override {
    found = depth_ == 1 && k == "format";
    return !found;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override { return false; }

 private:
  int depth_ = 0;
};

// Checks the syntax only (no document is built), so that every JSON error,
// number overflow included, is reported with its line and column.
class SyntaxCheck : public nlohmann::json_sax<nlohmann::json> {
 public:
  std::size_t error_offset = 0;
  std::string error;
  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override { return true; }
  bool end_object() override { return true; }
  bool start_array(std::size_t) override { return true; }
  bool end_array() override { return true; }
  bool key(string_t&) override { return true; }
  bool parse_error(std::size_t position, const std::string& token, const nlohmann::detail::exception& e) override {
    error = plain(e.what());
    // `position` counts the bytes read; a number's error is its whole token.
    const bool number = e.id == 406;
    error_offset = number && position >= token.size() ? position - token.size() : position ? position - 1 : 0;
    if (number) error = "number out of range: " + (token.size() > 40 ? token.substr(0, 40) + "..." : token);
    return false;
  }
  // nlohmann's message without its "[json.exception...] " and "parse error at line L, column C: " prefixes.
  static std::string plain(std::string message) {
    if (message.starts_with("[json.exception.")) message.erase(0, message.find("] ") + 2);
    if (message.starts_with("parse error at line ")) message.erase(0, message.find(": ") + 2);
    if (message.starts_with("syntax error while parsing value - ")) message.erase(0, 35);
    // The bytes read are not quoted: they may be anything, and line:column says where.
    if (const std::size_t last = message.find("; last read: "); last != std::string::npos) message.erase(last);
    return message;
  }
};

void check_syntax(std::string_view text, const std::string& file) {
  SyntaxCheck check;
  if (nlohmann::json::sax_parse(text.begin(), text.end(), &check)) return;
  fail(file, line_of(text, check.error_offset), column_of(text, check.error_offset), "malformed JSON: " + check.error);
}

// A node id, goal or rank.
std::uint32_t as_u32(const nlohmann::json& j, const std::string& file, const std::string& what) {
  if (j.is_number_unsigned()) {
    const std::uint64_t v = j.get<std::uint64_t>();
    if (v > kMaxNumber) fail(file, 0, too_large(what, std::to_string(v), kMaxNumber));
    return static_cast<std::uint32_t>(v);
  }
  if (j.is_number_integer()) fail(file, 0, what + " must not be negative, found " + j.dump());
  if (j.is_number_float() && j.get<double>() > static_cast<double>(kMaxNumber))
    fail(file, 0, too_large(what, j.dump(), kMaxNumber));
  fail(file, 0, "expected a non-negative integer for " + what + ", found " + j.dump());
}

std::vector<std::string> as_names(const nlohmann::json& j, const std::string& file, const std::string& what) {
  if (!j.is_array()) fail(file, 0, "expected " + what + " to be an array of names");
  std::vector<std::string> names;
  for (const auto& name : j) {
    if (!name.is_string()) fail(file, 0, "expected " + what + " to be an array of names, found " + name.dump());
    names.push_back(name.get<std::string>());
  }
  return names;
}

const nlohmann::json& member(const nlohmann::json& object, const char* key, const std::string& file,
                             const std::string& where) {
  const auto it = object.find(key);
  if (it == object.end()) fail(file, 0, where + " has no \"" + key + "\"");
  return *it;
}

void add_bits(NodeAssembler& nodes, const nlohmann::json& j, std::size_t count, const std::string& file,
              const std::string& where) {
  if (!j.is_array()) fail(file, 0, where + ": expected \"state\" to be an array of 0/1");
  if (j.size() != count)
    fail(file, 0,
         where + ": \"state\" has " + std::to_string(j.size()) + " values, expected " + std::to_string(count));
  VarId v = 0;
  for (const auto& b : j) {
    if (!b.is_number_unsigned() || b.get<std::uint64_t>() > 1)
      fail(file, 0, where + ": \"state\" values must be 0 or 1, found " + b.dump());
    if (b.get<std::uint64_t>() == 1) nodes.set_value(v);
    ++v;
  }
}

void add_successors(NodeAssembler& nodes, const nlohmann::json& j, const std::string& file, const std::string& where) {
  if (!j.is_array()) fail(file, 0, where + ": expected \"trans\" to be an array of node ids");
  for (const auto& id : j) nodes.add_successor(as_u32(id, file, where + ": a successor id"));
}

// Parses `text` (syntax already checked), handing every element of the
// top-level "nodes" value to `on_node(key, node)` as soon as it is complete
// and dropping it from the document, so that the document never holds more
// than one node. `key` is the node's key when "nodes" is an object, "" when
// it is an array. Every other top-level member goes to `on_member(key,
// value)` when complete, and stays in the returned document.
template <class OnMember, class OnNode>
nlohmann::json parse_streaming(std::string_view text, OnMember&& on_member, OnNode&& on_node) {
  using Event = nlohmann::json::parse_event_t;
  std::string top_key, node_key;
  bool in_nodes = false;
  auto callback = [&](int depth, Event event, nlohmann::json& parsed) -> bool {
    const bool complete = event == Event::object_end || event == Event::array_end || event == Event::value;
    if (depth == 1) {
      if (event == Event::key) {
        top_key = parsed.get<std::string>();
        in_nodes = top_key == "nodes";
      } else if (complete && !in_nodes) {
        on_member(top_key, parsed);
      }
      return true;
    }
    if (!in_nodes || depth != 2) return true;
    if (event == Event::key) {
      node_key = parsed.get<std::string>();
      return true;
    }
    if (!complete) return true;
    on_node(node_key, parsed);
    node_key.clear();
    return false;
  };
  return nlohmann::json::parse(text.begin(), text.end(), callback);
}

// Strategies and counter-strategies alike: a counter-strategy whose
// variables differ was once let through, and the verifier refused it with
// no file named (found by tests/fuzz/strategy_gr1x_json).
void check_against_spec(const Strategy& st, const StrategyReadOptions& options) {
  const Spec* spec = options.spec;
  if (spec && (st.inputs != spec->inputs || st.outputs != spec->outputs))
    fail(options.file, 0, "the strategy's variables differ from the spec's");
}

}  // namespace

// ---------------------------------------------------------------------------
// gr1x-json

bool is_gr1x_json(std::string_view text) {
  if (!is_json_object(text)) return false;
  FormatKeyScan scan;
  nlohmann::json::sax_parse(text.begin(), text.end(), &scan);
  return scan.found;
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

Strategy read_gr1x_json(std::string_view text, const StrategyReadOptions& options) {
  const std::string& file = options.file;
  check_syntax(text, file);
  Strategy st;
  NodeAssembler nodes(st, options, text, "node");
  // The nodes are read as they come once "player", "inputs" and "outputs"
  // are known (gr1x writes them first); earlier ones wait in `early`.
  bool has_player = false, has_inputs = false, has_outputs = false;
  auto header = [&] { return has_player && has_inputs && has_outputs; };
  std::vector<nlohmann::json> early;
  auto on_member = [&](const std::string& key, const nlohmann::json& value) {
    if (key == "format" && value != "gr1x-strategy")
      fail(file, 1, "unknown \"format\" " + value.dump() + " (expected \"gr1x-strategy\")");
    if (key == "player") {
      if (value != "system" && value != "environment")
        fail(file, 0, "\"player\" must be \"system\" or \"environment\", found " + value.dump());
      st.player = value == "environment" ? Player::Environment : Player::System;
      has_player = true;
    } else if (key == "inputs") {
      st.inputs = as_names(value, file, "\"inputs\"");
      has_inputs = true;
    } else if (key == "outputs") {
      st.outputs = as_names(value, file, "\"outputs\"");
      has_outputs = true;
    }
    st.words_per_node = std::max<std::size_t>(1, (st.num_vars() + 63) / 64);
  };
  auto add_node = [&](const nlohmann::json& nd) {
    const std::size_t k = nodes.nodes();
    const std::string where = "node " + std::to_string(k);
    if (!nd.is_object()) fail(file, 0, where + " is not an object");
    const std::uint32_t id = as_u32(member(nd, "id", file, where), file, where + ": \"id\"");
    if (id != k) fail(file, 0, where + " has id " + std::to_string(id) + " (ids must be 0, 1, ...)");
    const bool env = st.player == Player::Environment;
    auto flag = [&](const char* key) {
      const auto it = nd.find(key);
      if (it == nd.end()) return false;
      if (!it->is_boolean()) fail(file, 0, where + ": expected \"" + key + "\" to be true or false");
      return it->get<bool>();
    };
    std::uint8_t flags = flag("initial") ? Strategy::kInitial : 0;
    if (env && flag("deadlock")) flags |= Strategy::kDeadlock;
    const std::uint32_t goal = as_u32(member(nd, "goal", file, where), file, where + ": \"goal\"");
    const auto blocked = nd.find("blocked");
    nodes.begin(id, goal, flags, env && blocked != nd.end() ? as_u32(*blocked, file, where + ": \"blocked\"") : 0);
    add_bits(nodes, member(nd, "state", file, where), st.num_vars(), file, where);
    add_successors(nodes, member(nd, "trans", file, where), file, where);
  };
  try {
    bool nodes_is_array = true;
    const nlohmann::json doc = parse_streaming(text, on_member, [&](const std::string& key, nlohmann::json& nd) {
      if (!key.empty()) nodes_is_array = false;
      else if (header()) add_node(nd);
      else early.push_back(std::move(nd));
    });
    if (!doc.is_object()) fail(file, 1, "expected a JSON object");
    if (!doc.contains("nodes")) fail(file, 0, "the strategy has no \"nodes\"");
    if (!nodes_is_array || !doc["nodes"].is_array()) fail(file, 0, "expected \"nodes\" to be an array");
    if (!has_inputs || !has_outputs) fail(file, 0, "the strategy has no \"inputs\" or no \"outputs\"");
    for (const auto& nd : early) add_node(nd);
    auto text_field = [&](const char* key, const char* fallback) {
      const auto it = doc.find(key);
      if (it == doc.end()) return std::string(fallback);
      if (!it->is_string()) fail(file, 0, std::string("expected \"") + key + "\" to be a string");
      return it->get<std::string>();
    };
    const std::string semantics = text_field("semantics", "standard");
    if (semantics != "standard" && semantics != "robotics")
      fail(file, 0, "\"semantics\" must be \"standard\" or \"robotics\", found \"" + semantics + "\"");
    st.semantics = semantics == "robotics" ? Semantics::Robotics : Semantics::Standard;
    st.engine = text_field("engine", "");
    st.spec_name = text_field("spec", "");
    if (doc.contains("notes")) st.notes = as_names(doc["notes"], file, "\"notes\"");
  } catch (const nlohmann::json::exception& e) {
    fail(file, 0, "unexpected strategy JSON: " + SyntaxCheck::plain(e.what()));
  }
  nodes.finish();
  check_against_spec(st, options);
  return st;
}

// ---------------------------------------------------------------------------
// slugs-json

bool is_json_object(std::string_view text) {
  const std::string_view rest = skip_blanks(text);
  return !rest.empty() && rest.front() == '{';
}

// slugs' extensionExtractExplicitStrategy layout (jsonOutput = true).
void write_slugs_json(std::ostream& out, const Strategy& st) {
  out << "{\"version\": 0,\n \"slugs\": \"0.0.1\",\n\n \"variables\": [";
  for (std::size_t v = 0; v < st.num_vars(); ++v) {
    if (v) out << ", ";
    out << json_string(var_name(st, v));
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

Strategy read_slugs_json(std::string_view text, const StrategyReadOptions& options) {
  const std::string& file = options.file;
  check_syntax(text, file);
  Strategy st;
  NodeAssembler nodes(st, options, text, "node");
  // The nodes are read as they come once "variables" is known (slugs writes
  // it first); earlier ones wait in `early`.
  bool header = false;
  std::vector<std::pair<std::string, nlohmann::json>> early;
  auto on_member = [&](const std::string& key, const nlohmann::json& value) {
    if (key != "variables") return;
    split_variables(st, as_names(value, file, "\"variables\""), options);
    st.marks_initial = false;
    st.words_per_node = std::max<std::size_t>(1, (st.num_vars() + 63) / 64);
    header = true;
  };
  auto add_node = [&](const std::string& key, const nlohmann::json& nd) {
    const std::string where = "node \"" + key + "\"";
    std::uint64_t id = 0;
    const auto [p, ec] = std::from_chars(key.data(), key.data() + key.size(), id);
    if (key.empty() || p != key.data() + key.size() || (ec != std::errc() && ec != std::errc::result_out_of_range))
      fail(file, 0, where + ": node keys are node numbers \"0\", \"1\", ...");
    if (ec == std::errc::result_out_of_range || id > kMaxNumber) fail(file, 0, too_large("node key", key, kMaxNumber));
    if (!nd.is_object()) fail(file, 0, where + " is not an object");
    nodes.begin(id, as_u32(member(nd, "rank", file, where), file, where + ": \"rank\""));
    add_bits(nodes, member(nd, "state", file, where), st.num_vars(), file, where);
    add_successors(nodes, member(nd, "trans", file, where), file, where);
  };
  try {
    bool nodes_is_object = true;
    const nlohmann::json doc = parse_streaming(text, on_member, [&](const std::string& key, nlohmann::json& nd) {
      if (key.empty()) nodes_is_object = false;
      else if (header) add_node(key, nd);
      else early.emplace_back(key, std::move(nd));
    });
    if (!doc.is_object()) fail(file, 1, "expected a JSON object");
    if (!doc.contains("nodes")) fail(file, 0, "the strategy has no \"nodes\"");
    if (!nodes_is_object || !doc["nodes"].is_object()) fail(file, 0, "expected \"nodes\" to be an object");
    if (!header) fail(file, 0, "the strategy has no \"variables\"");
    for (const auto& [key, nd] : early) add_node(key, nd);
  } catch (const nlohmann::json::exception& e) {
    fail(file, 0, "unexpected strategy JSON: " + SyntaxCheck::plain(e.what()));
  }
  nodes.finish();
  check_against_spec(st, options);
  return st;
}

}  // namespace gr1x::detail
