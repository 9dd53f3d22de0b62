// Region polygons from a .regions file, for drawing maps. Kept apart from
// the reader of names and adjacency (regions.cpp): geometry is optional, and
// a file whose shapes cannot be read still loads.
#include <cctype>
#include <sstream>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "gr1x/structured_english.hpp"

namespace gr1x {

namespace {

std::string trim_copy(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

// `Name:` (optionally followed by a # comment) starts a section.
bool is_header(const std::string& line, std::string& name) {
  std::size_t i = 0;
  while (i < line.size() && (std::isalnum(static_cast<unsigned char>(line[i])) || line[i] == '_')) ++i;
  if (i == 0 || i >= line.size() || line[i] != ':') return false;
  const std::string rest = trim_copy(line.substr(i + 1));
  if (!rest.empty() && rest[0] != '#') return false;
  name = line.substr(0, i);
  return true;
}

// A colour channel, clamped to 0..255: a number out of int's range (1e300)
// must not be cast to int (undefined behaviour), and NaN becomes 0.
int channel(const nlohmann::json& c, std::size_t i, int fallback) {
  if (!c.is_array() || c.size() <= i || !c[i].is_number()) return fallback;
  const double v = c[i].get<double>();
  return v >= 0 && v <= 255 ? static_cast<int>(v) : v > 255 ? 255 : 0;
}

}  // namespace

std::vector<RegionShape> parse_region_shapes(const std::string& text, const std::vector<std::string>& regions) {
  std::vector<RegionShape> shapes(regions.size());
  std::unordered_map<std::string, std::size_t> index;  // a lookup per line, linear on large maps
  for (std::size_t i = 0; i < regions.size(); ++i) index.emplace(regions[i], i);
  auto slot = [&](const std::string& name) -> RegionShape* {
    const auto it = index.find(name);
    return it == index.end() ? nullptr : &shapes[it->second];
  };
  try {
    std::istringstream in(text);
    std::string line, section, json;
    std::vector<std::string> lines;
    while (std::getline(in, line)) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      std::string name;
      if (is_header(line, name)) {
        section = name;
        continue;
      }
      if (section == "Regions" && !trim_copy(line).empty() && trim_copy(line)[0] != '#') lines.push_back(line);
    }
    if (!lines.empty() && trim_copy(lines[0]).starts_with("[")) {
      for (const auto& l : lines) json += l + "\n";
      const nlohmann::json list = nlohmann::json::parse(json, nullptr, false);
      if (!list.is_array()) return shapes;
      for (const auto& r : list) {
        if (!r.is_object() || !r.contains("name") || !r["name"].is_string()) continue;
        RegionShape* s = slot(r["name"].get<std::string>());
        if (!s) continue;
        auto pair = [](const nlohmann::json& p, double& x, double& y) {
          if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) return false;
          x = p[0].get<double>(), y = p[1].get<double>();
          return true;
        };
        double x0 = 0, y0 = 0, w = 0, h = 0;
        if (r.contains("position")) pair(r["position"], x0, y0);
        if (r.contains("points") && r["points"].is_array())
          for (const auto& p : r["points"]) {
            double x, y;
            if (pair(p, x, y)) s->points.push_back({x0 + x, y0 + y});
          }
        // `rect` regions give only their position and size.
        if (s->points.empty() && r.contains("size") && pair(r["size"], w, h) && w > 0 && h > 0)
          s->points = {{x0, y0}, {x0 + w, y0}, {x0 + w, y0 + h}, {x0, y0 + h}};
        if (r.contains("color")) {
          s->red = channel(r["color"], 0, s->red);
          s->green = channel(r["color"], 1, s->green);
          s->blue = channel(r["color"], 2, s->blue);
        }
      }
      return shapes;
    }
    // Tab format: name, type, pos x, pos y, width, height, R, G, B, x1, y1, x2, y2, …
    for (const auto& l : lines) {
      std::vector<std::string> f;
      std::stringstream ss(l);
      std::string field;
      while (std::getline(ss, field, '\t')) f.push_back(trim_copy(field));
      if (f.size() < 9) continue;
      RegionShape* s = slot(f[0]);
      if (!s) continue;
      const double x0 = std::stod(f[2]), y0 = std::stod(f[3]);
      s->red = std::stoi(f[6]), s->green = std::stoi(f[7]), s->blue = std::stoi(f[8]);
      for (std::size_t i = 9; i + 1 < f.size(); i += 2) s->points.push_back({x0 + std::stod(f[i]), y0 + std::stod(f[i + 1])});
      if (s->points.empty()) {  // a rect: Pos X/Y, Width, Height
        const double w = std::stod(f[4]), h = std::stod(f[5]);
        s->points = {{x0, y0}, {x0 + w, y0}, {x0 + w, y0 + h}, {x0, y0 + h}};
      }
    }
  } catch (const std::exception&) {
    // Unreadable geometry: the regions keep what was read, the rest get none.
  }
  return shapes;
}

}  // namespace gr1x
