// parse_mission: a .spec's settings and sentences → Mission. The
// propositions are collected and checked here; each line then goes to
// sentence_forms.cpp, which finds its form and parses it.
#include <map>

#include "sentence_forms.hpp"
#include "sentence_parser.hpp"
#include "text.hpp"

namespace gr1x {

using text::lower;
using text::trim;

namespace {

// Every enabled proposition, with its declaration; disabled ones aside.
// Names must be proposition names and may not repeat (case-insensitively:
// regions count as propositions).
void collect_propositions(Mission& m, const SpecSettings& settings, const RegionMap& regions,
                          const std::string& file) {
  const auto declare = [&](const DeclaredProp& d, PropKind kind) {
    const SourceLocation where{file, d.line, d.line > 0 ? (d.column > 0 ? d.column : 1) : 0};
    if (const std::string why = proposition_name_error(d.name); !why.empty())
      throw_input_error(where, "'" + d.name + "' cannot name " + with_article(kind) + ": " + why);
    if (d.enabled) m.propositions.push_back({d.name, kind, where});
    else m.disabled.push_back(d.name);
  };
  for (const auto& d : settings.sensors) declare(d, PropKind::Sensor);
  for (const auto& d : settings.actions) declare(d, PropKind::Action);
  for (const auto& d : settings.customs) declare(d, PropKind::Custom);
  for (const auto& r : regions.regions) m.propositions.push_back({r, PropKind::Region, {regions.file, 0, 0}});

  auto described = [](const Proposition& p) {
    return with_article(p.kind) + (p.where.line > 0 ? " on line " + std::to_string(p.where.line)
                                                     : " in " + p.where.str());
  };
  std::map<std::string, const Proposition*> seen;
  for (const auto& p : m.propositions) {
    if (const std::string why = proposition_name_error(p.name); !why.empty())
      throw_input_error(p.where, "'" + p.name + "' cannot name " + with_article(p.kind) + ": " + why);
    const auto [it, fresh] = seen.emplace(lower(p.name), &p);
    if (fresh) continue;
    // Report at whichever of the two has a line (regions have none).
    const Proposition& first = *it->second;
    const Proposition& at = p.where.line > 0 ? p : first;
    const Proposition& other = &at == &p ? first : p;
    throw_input_error(at.where, "proposition '" + at.name + "' is declared twice, as " + described(other) +
                                    " and as " + with_article(at.kind) +
                                    " (names are case-insensitive; regions count as propositions)");
  }
}

}  // namespace

Mission parse_mission(const SpecSettings& settings, const RegionMap& regions, const std::string& file) {
  Mission m;
  m.file = file;
  const auto slash = file.find_last_of('/');
  m.name = slash == std::string::npos ? file : file.substr(slash + 1);
  m.regions = regions;
  collect_propositions(m, settings, regions, file);
  for (const auto& p : m.propositions)
    if (lower(p.name) == "resynthesize" && p.kind != PropKind::Action && p.kind != PropKind::Custom)
      throw_input_error(p.where, "'resynthesize' is the robot's action that asks for a new strategy; it cannot be " +
                                     with_article(p.kind));

  auto parser = settings.compile_options.find("parser");
  const std::string parser_name = parser == settings.compile_options.end() ? "structured" : lower(parser->second);
  if (parser_name == "ltl") {
    m.ltl = true;
    std::string text;
    for (const auto& l : settings.spec_lines) text += l + "\n";
    m.sentences = parse_ltl(text, settings.spec_first_line, m);
    return m;
  }
  if (parser_name != "structured" && parser_name != "nltk")
    throw_input_error({file, 0, 0}, "CompileOptions parser: " + parser->second +
                                        " is not supported (use structured, nltk or ltl)");

  struct Line {
    std::string text;
    SourceLocation where;
    std::vector<Token> tokens;
  };
  std::vector<Line> lines;
  for (std::size_t i = 0; i < settings.spec_lines.size(); ++i) {
    std::string raw = settings.spec_lines[i];
    const auto hash = raw.find('#');
    if (hash != std::string::npos) raw = raw.substr(0, hash);
    if (trim(raw).empty()) continue;
    SourceLocation where{file, settings.spec_first_line + static_cast<int>(i),
                         static_cast<int>(raw.find_first_not_of(" \t")) + 1};
    lines.push_back({trim(raw), where, tokenize(raw, where)});
  }
  // Declarations first, so that a sentence may use a group declared below it.
  for (const bool declarations : {true, false})
    for (const auto& l : lines) {
      SentenceParser p(m, l.text, l.where, l.tokens);
      parse_sentence(p, declarations);
    }
  return m;
}

Mission mission_from_text(const std::string& spec_text, const std::vector<std::string>& sensors,
                          const std::vector<std::string>& actions,
                          const std::vector<std::string>& customs, const RegionMap& regions,
                          const std::string& file) {
  SpecSettings s;
  for (const auto& x : sensors) s.sensors.push_back({x});
  for (const auto& x : actions) s.actions.push_back({x});
  for (const auto& x : customs) s.customs.push_back({x});
  s.spec_first_line = 1;
  std::string line;
  for (char c : spec_text) {
    if (c == '\n') s.spec_lines.push_back(line), line.clear();
    else line += c;
  }
  if (!line.empty()) s.spec_lines.push_back(line);
  return parse_mission(s, regions, file);
}

}  // namespace gr1x
