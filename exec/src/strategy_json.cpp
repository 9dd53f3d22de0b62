// The JSON strategy formats: gr1x-json (gr1x's own) and slugs-json (slugs
// --jsonOutput, byte for byte).
#include <charconv>
#include <nlohmann/json.hpp>
#include <ostream>

#include "strategy_formats.hpp"

namespace gr1x::detail {

namespace {

using NodeId = Strategy::NodeId;

std::string json_string(const std::string& s) { return nlohmann::json(s).dump(); }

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

nlohmann::json parse_document(std::string_view text, const std::string& file) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::parse_error& e) {
    fail(file, line_of(text, e.byte ? e.byte - 1 : 0), std::string("malformed JSON: ") + e.what());
  }
  if (!doc.is_object()) fail(file, 1, "expected a JSON object");
  return doc;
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

void check_against_spec(const Strategy& st, const StrategyReadOptions& options) {
  const Spec* spec = options.spec;
  if (spec && st.player == Player::System && (st.inputs != spec->inputs || st.outputs != spec->outputs))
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
  const nlohmann::json doc = parse_document(text, file);
  Strategy st;
  std::vector<std::vector<NodeId>> trans;
  try {
    if (doc.at("format") != "gr1x-strategy") fail(file, 1, "unknown \"format\" (expected \"gr1x-strategy\")");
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
      st.add_node(as_bits(nd.at("state"), st.num_vars(), file, 0), as_u32(nd.at("goal"), file, 0, "\"goal\""), flags,
                  env ? as_u32(nd.value("blocked", nlohmann::json(0u)), file, 0, "\"blocked\"") : 0);
      std::vector<NodeId> t;
      for (const auto& id : nd.at("trans")) t.push_back(as_u32(id, file, 0, "a successor id"));
      trans.push_back(std::move(t));
    }
  } catch (const nlohmann::json::exception& e) {
    fail(file, 0, std::string("unexpected strategy JSON: ") + e.what());
  }
  check_against_spec(st, options);
  finish(st, trans, file);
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
  const nlohmann::json doc = parse_document(text, file);
  Strategy st;
  std::vector<std::vector<NodeId>> trans;
  try {
    const auto vars = doc.at("variables").get<std::vector<std::string>>();
    split_variables(st, vars, options);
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
  } catch (const nlohmann::json::exception& e) {
    fail(file, 0, std::string("unexpected strategy JSON: ") + e.what());
  }
  check_against_spec(st, options);
  finish(st, trans, file);
  return st;
}

}  // namespace gr1x::detail
