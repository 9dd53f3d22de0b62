// LTLMoP .spec files: the SETTINGS and SPECIFICATION sections, the region
// file they name, and the entry point load_ltlmop_spec().
#include "gr1x/ltlmop.hpp"

#include <algorithm>
#include <filesystem>
#include <set>
#include <sstream>

#include "gr1x/structured_english.hpp"
#include "gr1x/input_file.hpp"
#include "text.hpp"

namespace gr1x {

namespace {

using text::trim;

std::string strip_comment(const std::string& s) { return trim(s.substr(0, s.find('#'))); }

const std::set<std::string> kKnownKeys = {"Actions",     "Sensors",  "Customs",
                                          "RegionFile",  "CompileOptions", "CurrentConfigName",
                                          "OpenWorld",   "RegionMapping",  "Spec"};

// `Key:` optionally followed by a comment.
bool key_line(const std::string& line, std::string& key) {
  const auto colon = line.find(':');
  if (colon == std::string::npos || colon == 0) return false;
  const std::string name = line.substr(0, colon);
  if (!kKnownKeys.count(name)) return false;
  const std::string rest = trim(line.substr(colon + 1));
  if (!rest.empty() && rest[0] != '#') return false;
  key = name;
  return true;
}

bool section_banner(const std::string& line) {
  const std::string t = trim(line);
  return t.size() > 2 && t.front() == '=' && t.back() == '=';
}

// `name, 1` / `name, 0` (sensors, actions) or `name` (customs), from the
// raw line `raw` (number `number`).
DeclaredProp declared_prop(const std::string& raw, const std::string& file, int number, bool flagged) {
  const std::string line = strip_comment(raw);
  const int column = static_cast<int>(raw.find_first_not_of(" \t")) + 1;
  const auto comma = flagged ? line.find(',') : std::string::npos;
  if (comma == std::string::npos) return {line, true, number, column};
  const std::string name = trim(line.substr(0, comma));
  const std::string flag = trim(line.substr(comma + 1));
  if (flag != "0" && flag != "1")
    throw_input_error({file, number, column + static_cast<int>(comma) + 1},
                      "expected 'name, 1' (enabled) or 'name, 0' (disabled), got '" + line + "'");
  return {name, flag == "1", number, column};
}

// LTLMoP decomposes the map; `RegionMapping` names the decomposed pieces of
// each region. gr1x works on the named regions, but two things of the
// decomposition matter for the missions shipped with LTLMoP:
//  - a non-empty `others` is the free space left between the named regions:
//    a place, adjacent to every region (the geometry that would tell which
//    regions touch it is not used);
//  - a map whose region names share nothing with RegionMapping describes a
//    different map (CleanRooms ships such a file): the RegionMapping names
//    are the regions, all mutually adjacent.
void apply_region_mapping(RegionMap& map, const std::map<std::string, std::vector<std::string>>& mapping) {
  if (mapping.empty()) return;
  std::vector<std::string> named;
  bool others = false;
  for (const auto& [name, pieces] : mapping) {
    if (name == "others") {
      others = !pieces.empty();
    } else if (!pieces.empty() || map.find(name) >= 0) {
      named.push_back(name);
    }
  }
  const bool any_known = std::any_of(named.begin(), named.end(),
                                     [&](const std::string& n) { return map.find(n) >= 0; });
  if (!named.empty() && !any_known) {
    map.notes.push_back("the regions of " + map.file +
                        " are not those of the spec's RegionMapping; using the RegionMapping "
                        "regions, all mutually adjacent");
    map.regions = named;
    if (others) map.regions.push_back("others");
    map.adjacent.clear();
    for (std::size_t i = 0; i < map.regions.size(); ++i)
      for (std::size_t j = i + 1; j < map.regions.size(); ++j) map.adjacent.push_back({i, j});
    return;
  }
  if (others && map.find("others") < 0) {
    map.regions.push_back("others");
    const std::size_t o = map.regions.size() - 1;
    for (std::size_t i = 0; i < o; ++i) map.adjacent.push_back({i, o});
    map.notes.push_back("region 'others' (the free space between the named regions) is adjacent "
                        "to every region");
  }
}

}  // namespace

SpecSettings parse_spec_settings(const std::string& text, const std::string& file) {
  SpecSettings s;
  std::istringstream in(text);
  std::string raw, key;
  int number = 0;
  bool saw_banner = false;
  while (std::getline(in, raw)) {
    ++number;
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();
    if (section_banner(raw)) {
      saw_banner = true;
      key.clear();
      continue;
    }
    std::string new_key;
    if (key_line(raw, new_key)) {
      key = new_key;
      if (key == "Spec") s.spec_first_line = number + 1;
      continue;
    }
    if (key == "Spec") {
      s.spec_lines.push_back(raw);
      continue;
    }
    const std::string line = strip_comment(raw);
    if (line.empty() || key.empty()) continue;
    if (key == "Sensors") {
      s.sensors.push_back(declared_prop(raw, file, number, true));
    } else if (key == "Actions") {
      s.actions.push_back(declared_prop(raw, file, number, true));
    } else if (key == "Customs") {
      s.customs.push_back(declared_prop(raw, file, number, false));
    } else if (key == "RegionFile") {
      s.region_file = line;
      s.region_file_line = number;
    } else if (key == "CompileOptions") {
      const auto colon = line.find(':');
      if (colon != std::string::npos)
        s.compile_options[trim(line.substr(0, colon))] = trim(line.substr(colon + 1));
    } else if (key == "RegionMapping") {
      const auto eq = line.find('=');
      if (eq == std::string::npos) continue;
      std::vector<std::string> pieces;
      std::stringstream ps(line.substr(eq + 1));
      std::string piece;
      while (std::getline(ps, piece, ','))
        if (!trim(piece).empty()) pieces.push_back(trim(piece));
      s.region_mapping[trim(line.substr(0, eq))] = pieces;
    }
  }
  if (!saw_banner && s.spec_first_line == 0)
    throw_input_error({file, 0, 0},
                      "not an LTLMoP .spec file: no '===== SETTINGS =====' or 'Spec:' section");
  return s;
}

Mission load_mission(const std::string& spec_path) {
  const SpecSettings settings = parse_spec_settings(read_input_file(spec_path, "spec file"), spec_path);
  RegionMap regions;
  if (!settings.region_file.empty()) {
    const auto dir = std::filesystem::path(spec_path).parent_path();
    const std::string region_path = (dir / settings.region_file).lexically_normal().string();
    const std::string text = read_input_file(region_path, "region file", {spec_path, settings.region_file_line, 1});
    regions = parse_regions(text, region_path);
  }
  // Regions that only the spec's RegionMapping names are cited at the spec
  // (found by tests/fuzz/structured_english: their errors named no file).
  if (regions.file.empty()) regions.file = spec_path;
  apply_region_mapping(regions, settings.region_mapping);
  return parse_mission(settings, regions, spec_path);
}

Mission parse_mission_texts(const std::string& spec_text, const std::string& spec_path,
                            const std::string& regions_text, const std::string& region_path) {
  const SpecSettings settings = parse_spec_settings(spec_text, spec_path);
  RegionMap regions;
  if (!settings.region_file.empty()) regions = parse_regions(regions_text, region_path);
  // Regions that only the spec's RegionMapping names are cited at the spec
  // (found by tests/fuzz/structured_english: their errors named no file).
  if (regions.file.empty()) regions.file = spec_path;
  apply_region_mapping(regions, settings.region_mapping);
  return parse_mission(settings, regions, spec_path);
}

Spec load_ltlmop_spec(const std::string& path, const GroupOverrides& groups) {
  const Mission mission = load_mission(path);
  return translate(mission, apply_overrides(mission, groups));
}

}  // namespace gr1x
