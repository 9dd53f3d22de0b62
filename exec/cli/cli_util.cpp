#include "cli_util.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "gr1x/error.hpp"

namespace gr1x::cli {

namespace {

[[noreturn]] void usage_error(const std::string& message) { throw Error(ErrorKind::Usage, message); }

std::string quoted(std::string_view s) { return "'" + std::string(s) + "'"; }

char lower(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }

const OptionSpec* find_spec(std::span<const OptionSpec> specs, std::string_view name) {
  for (const auto& s : specs)
    if (name == s.name) return &s;
  return nullptr;
}

// "gr1x solve" from "solve" or "gr1x solve".
std::string command_line_name(std::string_view command) {
  return command.starts_with("gr1x ") ? std::string(command) : "gr1x " + std::string(command);
}

std::string known_options(std::span<const OptionSpec> specs) {
  std::string s;
  for (const auto& o : specs) s += std::string(s.empty() ? "" : ", ") + o.name;
  return s;
}

}  // namespace

const ParsedOption* ParsedArgs::last(std::string_view name) const {
  for (auto it = options.rbegin(); it != options.rend(); ++it)
    if (it->name == name) return &*it;
  return nullptr;
}

std::string ParsedArgs::value_or(std::string_view name, std::string fallback) const {
  const ParsedOption* o = last(name);
  return o && o->value ? *o->value : std::move(fallback);
}

ParsedArgs parse_args(std::string_view command, const Args& args, std::span<const OptionSpec> specs) {
  ParsedArgs parsed;
  const std::string see_help = " (see '" + command_line_name(command) + " --help')";
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--") {
      parsed.positional.insert(parsed.positional.end(), args.begin() + static_cast<std::ptrdiff_t>(i) + 1, args.end());
      break;
    }
    if (arg.size() < 2 || arg[0] != '-') {  // "-" alone is a positional (stdin by convention)
      parsed.positional.push_back(arg);
      continue;
    }
    const std::size_t eq = arg.find('=');
    const std::string name = arg.substr(0, eq);
    const OptionSpec* spec = find_spec(specs, name);
    if (!spec) usage_error("unknown option " + quoted(name) + "; known options: " + known_options(specs) + see_help);
    ParsedOption option{name, std::nullopt};
    if (eq != std::string::npos) {
      if (spec->value == OptionSpec::Value::None) usage_error("option " + name + " takes no value" + see_help);
      option.value = arg.substr(eq + 1);
    } else if (spec->value == OptionSpec::Value::Required) {
      if (i + 1 >= args.size()) usage_error("option " + name + " needs a value" + see_help);
      option.value = args[++i];
    }
    if (spec->value == OptionSpec::Value::Required && option.value->empty())
      usage_error("option " + name + " needs a non-empty value" + see_help);
    parsed.options.push_back(std::move(option));
  }
  return parsed;
}

void expect_positional(std::string_view command, const ParsedArgs& parsed, std::size_t count, std::string_view what) {
  const std::string name = command_line_name(command);
  const std::string usage =
      " (usage: " + name + " " + std::string(what) + " [OPTIONS]; see '" + name + " --help')";
  if (parsed.positional.size() < count) usage_error("missing " + std::string(what) + usage);
  if (parsed.positional.size() > count) usage_error("unexpected argument " + quoted(parsed.positional[count]) + usage);
}

std::size_t parse_size(std::string_view option, std::string_view text) {
  const auto bad = [&]() -> std::size_t {
    usage_error(std::string(option) + " expects a size such as 4096, 512M or 4G (K, M, G, T are powers of 1024), got " +
                quoted(text));
  };
  std::size_t i = 0;
  double number = 0;
  bool digits = false;
  while (i < text.size() && text[i] >= '0' && text[i] <= '9') {
    number = number * 10 + (text[i++] - '0');
    digits = true;
  }
  if (i < text.size() && text[i] == '.') {
    double scale = 0.1;
    for (++i; i < text.size() && text[i] >= '0' && text[i] <= '9'; ++i, scale /= 10) {
      number += (text[i] - '0') * scale;
      digits = true;
    }
  }
  if (!digits) return bad();
  std::string suffix;
  for (; i < text.size(); ++i) suffix += lower(text[i]);
  double multiplier = 1;
  if (!suffix.empty() && suffix != "b") {
    const std::string_view units = "kmgt";
    const std::size_t power = units.find(suffix[0]);
    if (power == std::string_view::npos) return bad();
    const std::string_view rest = std::string_view(suffix).substr(1);
    if (!rest.empty() && rest != "b" && rest != "ib") return bad();
    multiplier = std::ldexp(1.0, 10 * static_cast<int>(power + 1));
  }
  const double bytes = std::floor(number * multiplier);
  if (bytes < 1) usage_error(std::string(option) + " must be at least 1 byte, got " + quoted(text));
  if (bytes >= static_cast<double>(std::numeric_limits<std::size_t>::max()))
    usage_error(std::string(option) + " is too large: " + quoted(text));
  return static_cast<std::size_t>(bytes);
}

unsigned parse_unsigned(std::string_view option, std::string_view text, unsigned min, unsigned max) {
  const std::string expects = std::string(option) + " expects a whole number from " + std::to_string(min) + " to " +
                              std::to_string(max) + ", got " + quoted(text);
  std::uint64_t n = 0;
  bool digits = !text.empty(), overflow = false;
  for (char c : text) {
    if (c < '0' || c > '9') {
      digits = false;
      break;
    }
    if (n > (std::numeric_limits<std::uint64_t>::max() - static_cast<std::uint64_t>(c - '0')) / 10) overflow = true;
    else n = n * 10 + static_cast<std::uint64_t>(c - '0');
  }
  if (!digits) usage_error(expects);
  if (overflow || n > max) usage_error(expects + ": too large (at most " + std::to_string(max) + ")");
  if (n < min) usage_error(expects + ": too small (at least " + std::to_string(min) + ")");
  return static_cast<unsigned>(n);
}

std::size_t parse_choice(std::string_view option, std::string_view text,
                         std::initializer_list<std::string_view> choices) {
  return parse_choice(option, text, std::span<const std::string_view>(choices.begin(), choices.size()));
}

std::size_t parse_choice(std::string_view option, std::string_view text, std::span<const std::string_view> choices) {
  std::size_t index = 0;
  std::string list;
  for (std::string_view c : choices) {
    if (c == text) return index;
    list += (index++ ? ", " : "") + std::string(c);
  }
  usage_error(std::string(option) + " expects one of " + list + ", got " + quoted(text));
}

Semantics parse_semantics(std::string_view option, std::string_view text) {
  return parse_choice(option, text, {"standard", "robotics"}) == 0 ? Semantics::Standard : Semantics::Robotics;
}

// ---------------------------------------------------------------------------
// ProgressLine

namespace {
constexpr auto kShowAfter = std::chrono::seconds(1);
constexpr auto kRedrawEvery = std::chrono::milliseconds(200);
}  // namespace

ProgressLine::ProgressLine() : enabled_(::isatty(STDERR_FILENO) == 1) {
  if (enabled_) thread_ = std::thread([this] { run(); });
}

ProgressLine::~ProgressLine() {
  if (!enabled_) return;
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
    active_ = false;
    erase_locked();
  }
  wake_.notify_all();
  thread_.join();
}

void ProgressLine::begin(std::string phase) {
  if (!enabled_) return;
  std::lock_guard lock(mutex_);
  erase_locked();
  phase_ = std::move(phase);
  detail_.clear();
  started_ = std::chrono::steady_clock::now();
  active_ = true;
}

void ProgressLine::end() {
  if (!enabled_) return;
  std::lock_guard lock(mutex_);
  active_ = false;
  erase_locked();
}

ProgressFn ProgressLine::callback() {
  if (!enabled_) return {};
  return [this](const char* phase, std::uint64_t done, std::uint64_t total) {
    std::string detail = phase ? phase : "";
    detail += ' ' + std::to_string(done);
    if (total) detail += '/' + std::to_string(total);
    std::lock_guard lock(mutex_);
    detail_ = std::move(detail);
  };
}

void ProgressLine::run() {
  std::unique_lock lock(mutex_);
  while (!stop_) {
    wake_.wait_for(lock, kRedrawEvery);
    if (!stop_ && active_ && std::chrono::steady_clock::now() - started_ >= kShowAfter) draw_locked();
  }
}

void ProgressLine::draw_locked() {
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  char time[32];
  std::snprintf(time, sizeof time, "%.1f s", seconds);
  std::string line = "gr1x: " + phase_ + "  " + time;
  if (!detail_.empty()) line += "  (" + detail_ + ")";
  if (line.size() > 79) line.resize(79);  // one terminal row, so `\r` can redraw it
  const std::size_t width = line.size();
  if (width < drawn_width_) line.append(drawn_width_ - width, ' ');
  std::fprintf(stderr, "\r%s", line.c_str());
  std::fflush(stderr);
  drawn_width_ = width;
}

void ProgressLine::erase_locked() {
  if (drawn_width_ == 0) return;
  std::fprintf(stderr, "\r%s\r", std::string(drawn_width_, ' ').c_str());
  std::fflush(stderr);
  drawn_width_ = 0;
}

}  // namespace gr1x::cli
