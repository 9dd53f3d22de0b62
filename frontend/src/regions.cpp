// LTLMoP .regions files: the named places, obstacles and adjacency.
#include <algorithm>
#include <cctype>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "gr1x/structured_english.hpp"

namespace gr1x {

namespace {

struct Line {
  int number;
  std::string text;
};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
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
  std::vector<std::string> all;  // every region of the file, boundary included
  const auto& region_lines = sections["Regions"];
  if (!region_lines.empty() && trim(region_lines[0].text).starts_with("[")) {
    std::string json_text;
    for (const auto& l : region_lines) json_text += l.text + "\n";
    nlohmann::json list;
    try {
      list = nlohmann::json::parse(json_text);
    } catch (const nlohmann::json::exception& e) {
      throw_input_error({file, region_lines[0].number, 1},
                        std::string("malformed JSON region list: ") + e.what());
    }
    if (!list.is_array())
      throw_input_error({file, region_lines[0].number, 1}, "the JSON region list is not a list");
    for (const auto& r : list) {
      if (!r.is_object() || !r.contains("name") || !r["name"].is_string())
        throw_input_error({file, region_lines[0].number, 1},
                          "a region of the JSON list has no \"name\" string");
      all.push_back(r["name"].get<std::string>());
    }
  } else {
    for (const auto& l : region_lines) {
      auto fields = split_tabs(l.text);
      if (fields.empty() || fields[0].empty())
        throw_input_error({file, l.number, 1}, "expected a region line: name<TAB>type<TAB>…");
      all.push_back(fields[0]);
    }
  }
  std::set<std::string> not_places = {"boundary"};
  for (const auto& l : sections["Obstacles"]) not_places.insert(trim(l.text));
  for (const auto& name : all) {
    if (not_places.count(name) || map.find(name) >= 0) continue;
    map.regions.push_back(name);
  }
  for (const auto& l : sections["Transitions"]) {
    auto fields = split_tabs(l.text);
    if (fields.size() < 2)
      throw_input_error({file, l.number, 1}, "expected a transition: region1<TAB>region2<TAB>faces…");
    const auto a = map.find(fields[0]), b = map.find(fields[1]);
    if (a < 0 || b < 0) {
      // Edges to the boundary or an obstacle are not moves; anything else
      // must name regions of this file.
      for (const auto& f : {fields[0], fields[1]})
        if (!not_places.count(f) && map.find(f) < 0)
          throw_input_error({file, l.number, 1}, "transition names unknown region '" + f + "'");
      continue;
    }
    if (a == b) continue;
    const auto i = static_cast<std::size_t>(std::min(a, b)), j = static_cast<std::size_t>(std::max(a, b));
    if (!map.are_adjacent(i, j)) map.adjacent.push_back({i, j});
  }
  std::sort(map.adjacent.begin(), map.adjacent.end());
  return map;
}

RegionMap read_regions_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_input_error({path, 0, 0}, "cannot read region file '" + path + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_regions(ss.str(), path);
}

}  // namespace gr1x
