// Helpers shared by the gr1x subcommands: option parsing, value parsing
// (sizes, counts, choices), and the progress line on stderr.
//
// Every parse error is a gr1x::Error (ErrorKind::Usage), which main.cpp turns
// into a message and exit code 2.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <initializer_list>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "commands.hpp"

namespace gr1x::cli {

// One option a subcommand accepts, spelled with its dashes ("--engine").
struct OptionSpec {
  enum class Value {
    None,  // a flag: `--stats`; `--stats=x` is an error
    Required,  // `--engine NAME` or `--engine=NAME`
    Optional,  // `--stats` or `--stats=json` (only the `=` form takes a value)
  };
  const char* name;
  Value value = Value::None;
};

struct ParsedOption {
  std::string name;  // as in the OptionSpec
  std::optional<std::string> value;  // absent for flags and bare optional-value options
};

struct ParsedArgs {
  std::vector<ParsedOption> options;  // in command-line order
  std::vector<std::string> positional;  // everything else (all of it after `--`)

  // The last occurrence of an option (a repeated option overrides), or null.
  const ParsedOption* last(std::string_view name) const;
  bool has(std::string_view name) const { return last(name) != nullptr; }
  // The value of the last occurrence of a Required option, or `fallback`.
  std::string value_or(std::string_view name, std::string fallback) const;
};

// Parses a subcommand's arguments. Unknown options, missing values and values
// given to flags are Usage errors that name the command; `command` is the
// subcommand ("solve" or "gr1x solve").
ParsedArgs parse_args(std::string_view command, const Args& args, std::span<const OptionSpec> specs);

// Exactly `count` positional arguments, else a Usage error that names them
// (`what`, e.g. "FILE").
void expect_positional(std::string_view command, const ParsedArgs& parsed, std::size_t count, std::string_view what);

// A size in bytes: a positive number, optionally with a fraction, followed by
// an optional K, M, G or T (powers of 1024; case-insensitive; a trailing B or
// iB is accepted): "4096", "512M", "1.5G", "4GiB".
std::size_t parse_size(std::string_view option, std::string_view text);

// A decimal integer in [min, max].
unsigned parse_unsigned(std::string_view option, std::string_view text, unsigned min, unsigned max);

// One of `choices`, returned as its index.
std::size_t parse_choice(std::string_view option, std::string_view text, std::span<const std::string_view> choices);
std::size_t parse_choice(std::string_view option, std::string_view text,
                         std::initializer_list<std::string_view> choices);

// "standard" or "robotics".
Semantics parse_semantics(std::string_view option, std::string_view text);

// A single updating status line on stderr while a long phase runs.
//
// Only when stderr is a terminal: a background thread redraws
// "gr1x: PHASE  12.3 s  DONE/TOTAL" with `\r` a few times a second once the
// phase has run longer than about a second; the line is erased when the phase
// ends and when the object is destroyed (also on exceptions). When stderr is
// not a terminal, nothing is ever written and no thread is started.
class ProgressLine {
 public:
  ProgressLine();  // enabled iff isatty(stderr)
  ~ProgressLine();
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  bool enabled() const { return enabled_; }
  // Starts a phase (ends the previous one).
  void begin(std::string phase);
  // Ends the current phase and erases the line.
  void end();
  // A gr1x::ProgressFn that records counts for the current display; safe to
  // call from any thread.
  ProgressFn callback();

 private:
  void run();
  void draw_locked();
  void erase_locked();

  bool enabled_ = false;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  bool active_ = false;
  std::string phase_;
  std::string detail_;  // the latest counts reported by the callback
  std::chrono::steady_clock::time_point started_;
  std::size_t drawn_width_ = 0;  // characters currently shown
  std::thread thread_;
};

}  // namespace gr1x::cli
