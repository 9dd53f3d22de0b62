// The strategy format table, format lookup by name and file name, and
// reading and writing strategy files. The formats themselves live in
// strategy_json.cpp and strategy_text.cpp (strategy_formats.hpp).
#include "gr1x/strategy_io.hpp"

#include <algorithm>
#include <fstream>
#include <ostream>
#include <sstream>

#include "gr1x/error.hpp"
#include "strategy_formats.hpp"

namespace gr1x {

namespace {

constexpr const char* kGr1xJsonExtensions[] = {".json"};
constexpr const char* kSlugsJsonExtensions[] = {".slugs.json"};
constexpr const char* kAutExtensions[] = {".aut"};
constexpr const char* kDotExtensions[] = {".dot", ".gv"};

// Detection order matters: gr1x-json before slugs-json (both are JSON objects).
const StrategyFormatInfo kFormats[] = {
    {StrategyFormat::Gr1xJson, "gr1x-json", kGr1xJsonExtensions, &detail::read_gr1x_json, &detail::write_gr1x_json,
     &detail::is_gr1x_json, "gr1x's own: player, initial nodes, goals"},
    {StrategyFormat::SlugsJson, "slugs-json", kSlugsJsonExtensions, &detail::read_slugs_json,
     &detail::write_slugs_json, &detail::is_json_object, "slugs --jsonOutput, byte for byte"},
    {StrategyFormat::Aut, "aut", kAutExtensions, &detail::read_aut, &detail::write_aut, &detail::is_aut,
     "slugs' text format, also LTLMoP's .aut"},
    {StrategyFormat::Dot, "dot", kDotExtensions, nullptr, &detail::write_dot, nullptr,
     "Graphviz, for small strategies (write only)"},
};

bool ends_with(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

}  // namespace

std::span<const StrategyFormatInfo> strategy_formats() { return kFormats; }

const StrategyFormatInfo& format_info(StrategyFormat format) {
  for (const auto& f : kFormats)
    if (f.format == format) return f;
  throw Error(ErrorKind::Internal, "strategy format missing from the table");
}

const StrategyFormatInfo* find_strategy_format(std::string_view name) {
  for (const auto& f : kFormats)
    if (name == f.name) return &f;
  return nullptr;
}

std::string strategy_format_names(std::string_view separator) {
  std::string names;
  for (const auto& f : kFormats) names += (names.empty() ? "" : std::string(separator)) + f.name;
  return names;
}

const char* to_string(StrategyFormat f) { return format_info(f).name; }

StrategyFormat parse_strategy_format(std::string_view name) {
  if (const StrategyFormatInfo* f = find_strategy_format(name)) return f->format;
  throw Error(ErrorKind::Usage,
              "unknown strategy format '" + std::string(name) + "' (known: " + strategy_format_names(", ") + ")");
}

StrategyFormat strategy_format_for_path(const std::string& path) {
  const StrategyFormatInfo* best = nullptr;
  std::size_t best_length = 0;
  std::string known;
  for (const auto& f : kFormats)
    for (const char* ext : f.extensions) {
      known += (known.empty() ? "" : ", ") + std::string(ext);
      const std::size_t length = std::string_view(ext).size();
      if (ends_with(path, ext) && length > best_length) {
        best = &f;
        best_length = length;
      }
    }
  if (!best)
    throw Error(ErrorKind::Usage,
                "cannot tell the strategy format from '" + path + "' (use " + known + ", or --format)");
  return best->format;
}

void write_strategy(std::ostream& out, const Strategy& strategy, StrategyFormat format) {
  format_info(format).write(out, strategy);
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

Strategy parse_strategy(std::string_view text, const StrategyReadOptions& options) {
  for (const auto& f : kFormats)
    if (f.detect && f.detect(text)) return f.read(text, options);
  const std::string_view rest = detail::skip_blanks(text);
  if (rest.empty()) return detail::read_aut(text, options);  // no nodes
  detail::fail(options.file, detail::line_of(text, text.size() - rest.size()),
               "not a strategy: expected JSON ('{') or slugs' text format ('State 0 with rank ...')");
}

Strategy parse_strategy(std::string_view text, const std::string& file, const Spec* spec) {
  StrategyReadOptions options;
  options.file = file;
  options.spec = spec;
  return parse_strategy(text, options);
}

Strategy read_strategy_file(const std::string& path, const Spec* spec) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorKind::Input, "cannot read strategy file '" + path + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_strategy(ss.str(), path, spec);
}

// ---------------------------------------------------------------------------
// Shared by the writers and readers

namespace detail {

const std::string& var_name(const Strategy& st, std::size_t v) {
  return v < st.inputs.size() ? st.inputs[v] : st.outputs[v - st.inputs.size()];
}

void write_bits(std::ostream& out, const Strategy& st, Strategy::NodeId n, std::size_t count, bool named) {
  for (std::size_t v = 0; v < count; ++v) {
    if (v) out << ", ";
    if (named) out << var_name(st, v) << ':';
    out << (st.value(n, static_cast<VarId>(v)) ? '1' : '0');
  }
}

void write_ids(std::ostream& out, std::span<const Strategy::NodeId> ids) {
  for (std::size_t k = 0; k < ids.size(); ++k) {
    if (k) out << ", ";
    out << ids[k];
  }
}

void fail(const std::string& file, int line, int column, const std::string& message) {
  throw_input_error(SourceLocation{file, line, column}, message);
}

int line_of(std::string_view text, std::size_t offset) {
  offset = std::min(offset, text.size());
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(offset), '\n'));
}

int column_of(std::string_view text, std::size_t offset) {
  offset = std::min(offset, text.size());
  const std::size_t newline = text.substr(0, offset).rfind('\n');
  return static_cast<int>(offset - (newline == std::string_view::npos ? 0 : newline + 1)) + 1;
}

std::string_view skip_blanks(std::string_view text) {
  std::size_t k = 0;
  while (k < text.size() && (text[k] == ' ' || text[k] == '\t' || text[k] == '\n' || text[k] == '\r')) ++k;
  return text.substr(k);
}

void split_variables(Strategy& st, const std::vector<std::string>& vars, const StrategyReadOptions& options) {
  const std::string& file = options.file;
  const Spec* spec = options.spec;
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

void finish(Strategy& st, const std::vector<std::vector<Strategy::NodeId>>& trans, const std::string& file) {
  for (Strategy::NodeId n = 0; n < trans.size(); ++n) {
    for (Strategy::NodeId m : trans[n]) {
      if (m >= trans.size())
        fail(file, 0, "node " + std::to_string(n) + " has successor " + std::to_string(m) + ", which does not exist");
      st.succ.push_back(m);
    }
    st.succ_begin.push_back(static_cast<std::uint32_t>(st.succ.size()));
  }
}

}  // namespace detail

}  // namespace gr1x
