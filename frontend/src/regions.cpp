// LTLMoP .regions files: the named places, obstacles and adjacency.
#include <algorithm>
#include <cctype>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "gr1x/mission.hpp"
#include "gr1x/regions.hpp"
#include "gr1x/input_file.hpp"
#include "text.hpp"

namespace gr1x {

namespace {

using text::trim;

struct Line {
  int number;
  std::string text;
};

// The JSON list is the text of `lines`, one after another: the place in the
// file of a byte offset into it.
SourceLocation json_location(const std::string& file, const std::vector<Line>& lines, std::size_t offset) {
  for (const auto& l : lines) {
    if (offset <= l.text.size()) return {file, l.number, static_cast<int>(offset) + 1};
    offset -= l.text.size() + 1;  // and its line break
  }
  return {file, lines.back().number, static_cast<int>(lines.back().text.size()) + 1};
}

// nlohmann's message without its own "[json.exception…] … at line L, column
// C:" prefix, whose position counts from the list, not from the file.
std::string json_message(const std::string& what) {
  const auto column = what.find(" column ");
  if (column != std::string::npos)
    if (const auto colon = what.find(": ", column); colon != std::string::npos) return what.substr(colon + 2);
  if (const auto bracket = what.find("] "); bracket != std::string::npos) return what.substr(bracket + 2);
  return what;
}

// A section header is `Name:` optionally followed by a `#` comment.
bool section_header(const std::string& line, std::string& name) {
  std::size_t i = 0;
  while (i < line.size() && (std::isalnum(static_cast<unsigned char>(line[i])) || line[i] == '_')) ++i;
  if (i == 0 || i >= line.size() || line[i] != ':') return false;
  const std::string rest = trim(line.substr(i + 1));
  if (!rest.empty() && rest[0] != '#') return false;
  name = line.substr(0, i);
  return true;
}

std::vector<std::string> split_tabs(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string field;
  while (std::getline(ss, field, '\t')) out.push_back(trim(field));
  return out;
}

}  // namespace

std::ptrdiff_t RegionMap::find(const std::string& name) const {
  auto it = std::find(regions.begin(), regions.end(), name);
  return it == regions.end() ? -1 : it - regions.begin();
}

bool RegionMap::are_adjacent(std::size_t a, std::size_t b) const {
  if (a == b) return true;
  const std::pair<std::size_t, std::size_t> key{std::min(a, b), std::max(a, b)};
  return std::find(adjacent.begin(), adjacent.end(), key) != adjacent.end();
}

RegionMap parse_regions(const std::string& text, const std::string& file) {
  std::map<std::string, std::vector<Line>> sections;
  std::map<std::string, int> header_line;
  std::string current;
  std::istringstream in(text);
  std::string raw;
  int number = 0;
  while (std::getline(in, raw)) {
    ++number;
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();
    std::string name;
    if (section_header(raw, name)) {
      current = name;
      sections[current];
      header_line[current] = number;
      continue;
    }
    if (current.empty() || trim(raw).empty() || trim(raw)[0] == '#') continue;
    sections[current].push_back({number, raw});
  }
  if (!sections.count("Regions"))
    throw_input_error({file, 0, 0}, "not a region file: no 'Regions:' section");

  RegionMap map;
  map.file = file;
  std::vector<Line> all;  // every region of the file, boundary included: its line and name
  const auto& region_lines = sections["Regions"];
  if (!region_lines.empty() && trim(region_lines[0].text).starts_with("[")) {
    std::string json_text;
    for (const auto& l : region_lines) json_text += l.text + "\n";
    nlohmann::json list;
    try {
      list = nlohmann::json::parse(json_text);
    } catch (const nlohmann::json::parse_error& e) {
      // e.byte: 1-based, the byte last read.
      throw_input_error(json_location(file, region_lines, e.byte > 0 ? e.byte - 1 : 0),
                        "malformed JSON region list: " + json_message(e.what()));
    } catch (const nlohmann::json::exception& e) {
      throw_input_error({file, region_lines[0].number, 1}, "malformed JSON region list: " + json_message(e.what()));
    }
    if (!list.is_array())
      throw_input_error({file, region_lines[0].number, 1}, "the JSON region list is not a list");
    for (const auto& r : list) {
      if (!r.is_object() || !r.contains("name") || !r["name"].is_string())
        throw_input_error({file, region_lines[0].number, 1},
                          "a region of the JSON list has no \"name\" string");
      const std::string name = r["name"].get<std::string>();
      // The line that names it, for messages about the name.
      int named_on = region_lines[0].number;
      const std::string quoted = nlohmann::json(name).dump();
      for (const auto& l : region_lines)
        if (l.text.find(quoted) != std::string::npos) {
          named_on = l.number;
          break;
        }
      all.push_back({named_on, name});
    }
  } else {
    for (const auto& l : region_lines) {
      auto fields = split_tabs(l.text);
      if (fields.empty() || fields[0].empty())
        throw_input_error({file, l.number, 1}, "expected a region line: name<TAB>type<TAB>…");
      all.push_back({l.number, fields[0]});
    }
  }
  std::set<std::string> not_places = {"boundary"};
  for (const auto& l : sections["Obstacles"]) not_places.insert(trim(l.text));
  std::map<std::string, const Line*> seen;  // lower-case name → first place of that name
  // Name → place, for the lookups below (RegionMap::find is a linear scan:
  // quadratic over a large map's lines).
  std::unordered_map<std::string, std::ptrdiff_t> index;
  auto find = [&](const std::string& name) {
    const auto it = index.find(name);
    return it == index.end() ? std::ptrdiff_t{-1} : it->second;
  };
  for (const auto& place : all) {
    const std::string& name = place.text;
    if (not_places.count(name) || find(name) >= 0) continue;
    const SourceLocation where{file, place.number, 1};
    if (const std::string why = proposition_name_error(name); !why.empty())
      throw_input_error(where, "region '" + name + "' cannot name a place: " + why);
    const auto [it, fresh] = seen.emplace(text::lower(name), &place);
    if (!fresh)
      throw_input_error(where, "region '" + name + "' has the name of region '" + it->second->text + "' (line " +
                                   std::to_string(it->second->number) + "): names are case-insensitive");
    index.emplace(name, static_cast<std::ptrdiff_t>(map.regions.size()));
    map.regions.push_back(name);
  }
  for (const auto& l : sections["Transitions"]) {
    auto fields = split_tabs(l.text);
    if (fields.size() < 2)
      throw_input_error({file, l.number, 1}, "expected a transition: region1<TAB>region2<TAB>faces…");
    const auto a = find(fields[0]), b = find(fields[1]);
    if (a < 0 || b < 0) {
      // Edges to the boundary or an obstacle are not moves; anything else
      // must name regions of this file.
      for (const auto& f : {fields[0], fields[1]})
        if (!not_places.count(f) && find(f) < 0)
          throw_input_error({file, l.number, 1}, "transition names unknown region '" + f + "'");
      continue;
    }
    if (a == b) continue;
    const auto i = static_cast<std::size_t>(std::min(a, b)), j = static_cast<std::size_t>(std::max(a, b));
    map.adjacent.push_back({i, j});
  }
  // Repeated transitions once each (sorted, then unique: linear in the
  // file, where a lookup per line was quadratic on large maps).
  std::sort(map.adjacent.begin(), map.adjacent.end());
  map.adjacent.erase(std::unique(map.adjacent.begin(), map.adjacent.end()), map.adjacent.end());
  map.shapes = parse_region_shapes(text, map.regions);
  return map;
}

RegionMap read_regions_file(const std::string& path) {
  return parse_regions(read_input_file(path, "region file"), path);
}

}  // namespace gr1x
