// What the executor's source files share: the worker's job and outcome, guarded
// callbacks, names, goal bookkeeping and the report text.
#pragma once

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

#include "gr1x/executor.hpp"

namespace gr1x {

// A resynthesis to run on the worker, and what it gave.
struct Executor::Job {
  std::uint64_t id = 0, step = 0;
  GroupContents groups;
  std::vector<GroupChange> changes;
  std::map<std::string, bool> values;  // the new initial state by name; missing = false
  std::shared_ptr<const SolvedMission> previous;
  bool background = false;
};

struct Executor::Outcome {
  Job job;
  std::shared_ptr<SolvedMission> mission;  // set when realizable
  std::vector<std::int64_t> old_to_new;    // goal matching
  ResynthesisReport report;
  bool dropped = false;    // the front end refused the update: forget it
  bool cancelled = false;
};

// Runs a callback; a throw is reported (callback_failed) and returns false.
template <class F>
bool Executor::guarded(const char* name, F&& f) {
  try {
    f();
    return true;
  } catch (const std::exception& e) {
    report_failure(name, e.what());
  } catch (...) {
    report_failure(name, "an exception that is not a std::exception");
  }
  return false;
}

namespace detail {

inline std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// A name a proposition can have: letters, digits and _, not first a digit.
inline bool is_identifier(const std::string& s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  return std::all_of(s.begin(), s.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

// splitmix64 finalizer (inline: the safety memo hashes with it on every step).
inline std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

inline void set_value(std::vector<std::uint64_t>& val, VarId v, bool value) {
  const std::uint64_t bit = std::uint64_t{1} << (v % 64);
  if (value) val[v / 64] |= bit;
  else val[v / 64] &= ~bit;
}

// One GoalInfo per system goal of the game (a spec without liveness has the
// one goal `true`).
std::vector<GoalInfo> goal_infos(const Spec& spec, const GameGraph& game);

// How the goals of a mission changed: formulas equal as text are the same
// goal; the rest are paired in order within each sentence (`changed`);
// what is left is gained or lost. `old_to_new[j]` is the new index of old
// goal j (same or changed), or -1.
struct GoalDiff {
  std::vector<GoalInfo> gained, lost;
  std::vector<GoalChange> changed;
  std::vector<std::int64_t> old_to_new;
};
GoalDiff diff_goals(const std::vector<GoalInfo>& before, const std::vector<GoalInfo>& after);

// "added alice to Letters, r1 to Offices (partner of alice)".
std::string describe_changes(const std::vector<GroupChange>& changes);
// The one-line summary in ResynthesisReport::message.
std::string summarize(const ResynthesisReport& report);

// The unmet goals and the safety flag of an unrealizable report, from the
// counter-strategy out of the game's (losing) initial states.
void explain_unrealizable(const SolvedMission& mission, Semantics semantics, ResynthesisReport& report);

}  // namespace detail
}  // namespace gr1x
