// The events format of `gr1x run --events` (../../docs/events.md).
#include <algorithm>
#include <cctype>
#include <set>
#include <sstream>

#include "gr1x/error.hpp"
#include "gr1x/input_file.hpp"
#include "gr1x/simulator.hpp"

namespace gr1x {

namespace {

struct Word {
  std::string text;
  int column;
};

std::vector<Word> words_of(const std::string& line) {
  std::vector<Word> out;
  for (std::size_t i = 0; i < line.size();) {
    if (std::isspace(static_cast<unsigned char>(line[i]))) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
    out.push_back({line.substr(i, j - i), static_cast<int>(i) + 1});
    i = j;
  }
  return out;
}

bool is_name(const std::string& s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  return std::all_of(s.begin(), s.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

std::optional<std::uint64_t> number(const std::string& s) {
  if (s.empty() || s.size() > 12 || !std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return std::nullopt;
  return std::stoull(s);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

EventScript parse_events(const std::string& text, const std::string& file) {
  EventScript script;
  script.file = file;
  std::istringstream in(text);
  std::string raw;
  int line_no = 0;
  while (std::getline(in, raw)) {
    ++line_no;
    if (const auto hash = raw.find('#'); hash != std::string::npos) raw.erase(hash);
    const std::vector<Word> w = words_of(raw);
    if (w.empty()) continue;
    auto fail = [&](const Word& at, const std::string& message) {
      throw_input_error({file, line_no, at.column}, message);
    };
    const std::string head = lower(w[0].text);
    if (head == "start") {
      if (w.size() != 2 || !is_name(w[1].text)) fail(w[0], "expected 'start REGION'");
      script.start_region = w[1].text;
      continue;
    }
    if (head == "steps") {
      if (w.size() != 2) fail(w[0], "expected 'steps N'");
      const auto n = number(w[1].text);
      if (!n || *n == 0 || *n > 100000000) fail(w[1], "expected a number of steps from 1 to 100000000, got '" + w[1].text + "'");
      script.steps = *n;
      continue;
    }
    if (head != "at")
      fail(w[0], "expected 'at STEP set …', 'at STEP letter …', 'start REGION' or 'steps N', got '" + w[0].text + "'");
    if (w.size() < 3) fail(w[0], "expected 'at STEP set NAME=0|1 …' or 'at STEP letter NAME [to REGION] [via SENSOR]'");
    const auto step = number(w[1].text);
    if (!step) fail(w[1], "expected a step number after 'at', got '" + w[1].text + "'");
    EventScript::Entry e;
    e.step = *step;
    e.line = line_no;
    const std::string verb = lower(w[2].text);
    if (verb == "set") {
      e.kind = EventScript::Entry::Kind::Set;
      if (w.size() < 4) fail(w[2], "expected NAME=0|1 after 'set'");
      for (std::size_t i = 3; i < w.size(); ++i) {
        const auto eq = w[i].text.find('=');
        const std::string name = eq == std::string::npos ? "" : w[i].text.substr(0, eq);
        const std::string value = eq == std::string::npos ? "" : w[i].text.substr(eq + 1);
        if (!is_name(name) || (value != "0" && value != "1" && value != "true" && value != "false"))
          fail(w[i], "expected NAME=0 or NAME=1, got '" + w[i].text + "'");
        e.values.push_back({name, value == "1" || value == "true"});
      }
    } else if (verb == "letter") {
      e.kind = EventScript::Entry::Kind::Letter;
      if (e.step == 0) fail(w[1], "a letter arrives at step 1 or later (step 0 is the initial state)");
      if (w.size() < 4 || !is_name(w[3].text)) fail(w[2], "expected the recipient's name after 'letter'");
      e.member = w[3].text;
      for (std::size_t i = 4; i < w.size(); i += 2) {
        const std::string key = lower(w[i].text);
        if ((key != "to" && key != "via") || i + 1 >= w.size() || !is_name(w[i + 1].text))
          fail(w[i], "expected 'to REGION' or 'via SENSOR' after the recipient, got '" + w[i].text + "'");
        (key == "to" ? e.office : e.via) = w[i + 1].text;
      }
    } else {
      fail(w[2], "expected 'set' or 'letter' after the step, got '" + w[2].text + "'");
    }
    script.entries.push_back(std::move(e));
  }
  std::stable_sort(script.entries.begin(), script.entries.end(),
                   [](const EventScript::Entry& a, const EventScript::Entry& b) { return a.step < b.step; });
  return script;
}

EventScript read_events_file(const std::string& path) {
  return parse_events(read_input_file(path, "events file"), path);
}

std::vector<std::pair<std::string, std::string>> group_triggers(const Mission& mission) {
  std::vector<std::pair<std::string, std::string>> out;
  std::function<void(const Expr&, std::set<std::string>&)> sensors = [&](const Expr& e, std::set<std::string>& acc) {
    if (e.kind == Expr::Kind::Prop)
      if (const Proposition* p = mission.find_prop(e.name); p && p->kind == PropKind::Sensor) acc.insert(p->name);
    for (const auto& a : e.args) sensors(a, acc);
  };
  for (const Sentence& s : mission.sentences) {
    for (const Requirement& r : s.requirements) {
      if (r.kind != Requirement::Kind::AddToGroup) continue;
      std::set<std::string> names;
      sensors(s.condition, names);
      for (const auto& n : names)
        if (std::find(out.begin(), out.end(), std::make_pair(n, r.group)) == out.end()) out.push_back({n, r.group});
    }
  }
  return out;
}

}  // namespace gr1x
