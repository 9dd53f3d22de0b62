// The SVG map of a run: the .regions polygons filled by group, region
// names, the path taken, and where each letter was picked up and delivered.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "gr1x/simulator.hpp"

namespace gr1x {

namespace {

using Point = std::pair<double, double>;
constexpr double kMargin = 24;
constexpr double kLegendLine = 16;
constexpr double kMarkerStep = 12;

std::string hex(std::array<int, 3> c) {
  char s[8];
  std::snprintf(s, sizeof s, "#%02x%02x%02x", std::clamp(c[0], 0, 255), std::clamp(c[1], 0, 255), std::clamp(c[2], 0, 255));
  return s;
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string num(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%.1f", v);
  return s;
}

bool inside(const std::vector<Point>& poly, Point p) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const auto [xi, yi] = poly[i];
    const auto [xj, yj] = poly[j];
    if ((yi > p.second) != (yj > p.second) && p.first < (xj - xi) * (p.second - yi) / (yj - yi) + xi) in = !in;
  }
  return in;
}

// A point well inside the polygon: its centroid when that is inside, else
// the middle of the widest run of the horizontal line through it.
Point anchor_of(const std::vector<Point>& poly) {
  double a = 0, cx = 0, cy = 0;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const double cross = poly[j].first * poly[i].second - poly[i].first * poly[j].second;
    a += cross;
    cx += (poly[j].first + poly[i].first) * cross;
    cy += (poly[j].second + poly[i].second) * cross;
  }
  Point c;
  if (std::abs(a) < 1e-9) {
    for (const auto& p : poly) c.first += p.first / static_cast<double>(poly.size()), c.second += p.second / static_cast<double>(poly.size());
  } else {
    c = {cx / (3 * a), cy / (3 * a)};
  }
  if (inside(poly, c)) return c;
  std::vector<double> xs;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const auto [xi, yi] = poly[i];
    const auto [xj, yj] = poly[j];
    if ((yi > c.second) != (yj > c.second)) xs.push_back((xj - xi) * (c.second - yi) / (yj - yi) + xi);
  }
  std::sort(xs.begin(), xs.end());
  double best = -1;
  for (std::size_t k = 0; k + 1 < xs.size(); k += 2)
    if (xs[k + 1] - xs[k] > best) best = xs[k + 1] - xs[k], c.first = (xs[k] + xs[k + 1]) / 2;
  return c;
}

// The first group (declaration order) holding `name`, other than `except`.
std::optional<std::size_t> group_of(const MapDrawing& d, const std::string& name, const std::string& except = "") {
  for (std::size_t i = 0; i < d.group_order.size(); ++i) {
    if (d.group_order[i] == except) continue;
    const auto& m = d.groups.of(d.group_order[i]);
    if (std::find(m.begin(), m.end(), name) != m.end()) return i;
  }
  return std::nullopt;
}

std::size_t group_index(const MapDrawing& d, const std::string& group) {
  const auto it = std::find(d.group_order.begin(), d.group_order.end(), group);
  return it == d.group_order.end() ? d.group_order.size() : static_cast<std::size_t>(it - d.group_order.begin());
}

std::vector<std::string> legend_lines(const MapDrawing& d) {
  std::vector<std::string> lines;
  for (const auto& g : d.group_order) {
    std::string members;
    for (const auto& m : d.groups.of(g)) members += (members.empty() ? "" : ", ") + m;
    lines.push_back(g + ": " + (members.empty() ? "(empty)" : members));
  }
  for (const auto& l : d.letters)
    lines.push_back(l.name + (l.office.empty() ? "" : " -> " + l.office) + ": picked up in " + l.picked_up_in +
                    " at step " + std::to_string(l.arrived) +
                    (l.delivered ? ", delivered at step " + std::to_string(*l.delivered) : ", not delivered"));
  return lines;
}

}  // namespace

std::array<int, 3> group_colour(std::size_t index) {
  static constexpr std::array<std::array<int, 3>, 6> kPalette = {{
      {217, 95, 2},    // orange
      {27, 158, 119},  // teal
      {117, 112, 179}, // purple
      {231, 41, 138},  // magenta
      {102, 166, 30},  // green
      {230, 171, 2},   // yellow
  }};
  return kPalette[index % kPalette.size()];
}

std::array<int, 3> region_fill(std::array<int, 3> c) {
  std::array<int, 3> out;
  for (std::size_t i = 0; i < 3; ++i) out[i] = static_cast<int>(std::lround(0.4 * c[i] + 0.6 * 255));
  return out;
}

MapLayout map_layout(const RegionMap& map, const MapDrawing& drawing) {
  MapLayout layout;
  const std::size_t n = map.regions.size();
  std::vector<std::vector<Point>> polys(n);
  bool any_geometry = false;
  for (std::size_t i = 0; i < n; ++i)
    if (i < map.shapes.size() && map.shapes[i].points.size() >= 3) polys[i] = map.shapes[i].points, any_geometry = true;
  // Regions without geometry go on a grid below the others.
  double min_x = std::numeric_limits<double>::max(), min_y = min_x, max_x = -min_x, max_y = -min_x;
  for (const auto& p : polys)
    for (const auto& [x, y] : p) min_x = std::min(min_x, x), min_y = std::min(min_y, y), max_x = std::max(max_x, x), max_y = std::max(max_y, y);
  if (!any_geometry) min_x = min_y = max_x = max_y = 0;
  std::size_t grid = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!polys[i].empty()) continue;
    const double x = min_x + static_cast<double>(grid % 6) * 120, y = max_y + 20 + static_cast<double>(grid / 6) * 80;
    polys[i] = {{x, y}, {x + 110, y}, {x + 110, y + 70}, {x, y + 70}};
    ++grid;
  }
  min_x = min_y = std::numeric_limits<double>::max();
  max_x = max_y = -min_x;
  for (const auto& p : polys)
    for (const auto& [x, y] : p) min_x = std::min(min_x, x), min_y = std::min(min_y, y), max_x = std::max(max_x, x), max_y = std::max(max_y, y);
  if (n == 0) min_x = min_y = max_x = max_y = 0;
  const double dx = kMargin - min_x, dy = kMargin + kLegendLine - min_y;
  for (auto& p : polys)
    for (auto& [x, y] : p) x += dx, y += dy;
  layout.polygons = polys;
  for (const auto& p : polys) layout.anchors.push_back(anchor_of(p));
  const std::vector<std::string> lines = legend_lines(drawing);
  const std::size_t legend = lines.size();
  std::size_t longest = 0;
  for (const auto& l : lines) longest = std::max(longest, l.size());
  // About 6.5 px per character of the 11 px legend font.
  layout.width = std::max({max_x - min_x + 2 * kMargin, 480.0, kMargin + 16 + 6.5 * static_cast<double>(longest) + kMargin});
  layout.height = max_y - min_y + 2 * kMargin + kLegendLine + (static_cast<double>(legend) + 1) * kLegendLine;
  // Markers beside a region's anchor: pick-ups to its left, deliveries to
  // its right, a row below the path's vertex, wrapping every four.
  std::map<std::string, int> picked, dropped;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const Letter& l : drawing.letters) {
    const auto at = [&](const std::string& region, std::map<std::string, int>& count, double side) -> Point {
      const auto r = map.find(region);
      if (r < 0) return {nan, nan};
      const int k = count[region]++;
      const Point a = layout.anchors[static_cast<std::size_t>(r)];
      return {a.first + side * kMarkerStep * (1 + k % 4), a.second + kMarkerStep * (1 + k / 4)};
    };
    layout.pickups.push_back(at(l.picked_up_in, picked, -1));
    layout.deliveries.push_back(l.delivered ? at(l.delivered_in, dropped, +1) : Point{nan, nan});
  }
  return layout;
}

std::string render_map_svg(const RegionMap& map, const MapDrawing& d) {
  const MapLayout layout = map_layout(map, d);
  std::string s;
  s += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(layout.width) + "\" height=\"" + num(layout.height) +
       "\" viewBox=\"0 0 " + num(layout.width) + " " + num(layout.height) + "\" font-family=\"sans-serif\">\n";
  s += "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
  s += "<text x=\"" + num(kMargin) + "\" y=\"" + num(kMargin) + "\" font-size=\"13\" fill=\"#000000\">" +
       xml_escape(d.title.empty() ? "gr1x run" : "gr1x run: " + d.title) + "</text>\n";
  s += "<g id=\"regions\" stroke=\"#555555\" stroke-width=\"1\">\n";
  for (std::size_t i = 0; i < map.regions.size(); ++i) {
    const auto g = group_of(d, map.regions[i]);
    const std::array<int, 3> fill = g ? region_fill(group_colour(*g)) : kPlainRegionFill;
    std::string pts;
    for (const auto& [x, y] : layout.polygons[i]) pts += num(x) + "," + num(y) + " ";
    s += "<polygon id=\"region-" + xml_escape(map.regions[i]) + "\" points=\"" + pts + "\" fill=\"" + hex(fill) + "\"/>\n";
  }
  s += "</g>\n";
  // The path: one vertex per step at the anchor of the region the robot is in.
  std::string pts;
  std::string last;
  for (const auto& r : d.path) {
    const auto k = map.find(r);
    if (k < 0 || r == last) continue;
    last = r;
    const auto [x, y] = layout.anchors[static_cast<std::size_t>(k)];
    pts += num(x) + "," + num(y) + " ";
  }
  if (!pts.empty())
    s += "<polyline id=\"path\" points=\"" + pts + "\" fill=\"none\" stroke=\"" + hex(kPathColour) +
         "\" stroke-width=\"3\" stroke-linejoin=\"round\" stroke-linecap=\"round\"/>\n";
  if (!d.path.empty())
    if (const auto k = map.find(d.path.front()); k >= 0) {
      const auto [x, y] = layout.anchors[static_cast<std::size_t>(k)];
      s += "<circle id=\"start\" cx=\"" + num(x) + "\" cy=\"" + num(y) + "\" r=\"6\" fill=\"none\" stroke=\"" +
           hex(kPathColour) + "\" stroke-width=\"2\"/>\n";
    }
  s += "<g id=\"letters\" stroke=\"#ffffff\" stroke-width=\"1\">\n";
  for (std::size_t i = 0; i < d.letters.size(); ++i) {
    const Letter& l = d.letters[i];
    const auto [px, py] = layout.pickups[i];
    const std::size_t letter_group = group_index(d, l.group);
    if (!std::isnan(px))
      s += "<circle cx=\"" + num(px) + "\" cy=\"" + num(py) + "\" r=\"5\" fill=\"" + hex(group_colour(letter_group)) +
           "\"><title>" + xml_escape(l.name + " picked up at step " + std::to_string(l.arrived)) + "</title></circle>\n";
    const auto [qx, qy] = layout.deliveries[i];
    if (!std::isnan(qx)) {
      const auto office_group = group_of(d, l.office, l.group);
      s += "<rect x=\"" + num(qx - 5) + "\" y=\"" + num(qy - 5) + "\" width=\"10\" height=\"10\" fill=\"" +
           hex(group_colour(office_group ? *office_group : letter_group)) + "\"><title>" +
           xml_escape(l.name + " delivered at step " + std::to_string(*l.delivered)) + "</title></rect>\n";
    }
  }
  s += "</g>\n<g id=\"labels\" font-size=\"11\" text-anchor=\"middle\" fill=\"#000000\" stroke=\"#ffffff\" stroke-width=\"3\" paint-order=\"stroke\">\n";
  for (std::size_t i = 0; i < map.regions.size(); ++i) {
    const auto [x, y] = layout.anchors[i];
    s += "<text x=\"" + num(x) + "\" y=\"" + num(y - 8) + "\">" + xml_escape(map.regions[i]) + "</text>\n";
  }
  s += "</g>\n<g id=\"legend\" font-size=\"11\" fill=\"#000000\">\n";
  double y = layout.height - kMargin / 2 - static_cast<double>(legend_lines(d).size()) * kLegendLine;
  const auto lines = legend_lines(d);
  for (std::size_t i = 0; i < lines.size(); ++i, y += kLegendLine) {
    std::array<int, 3> swatch = i < d.group_order.size() ? group_colour(i)
                                                         : group_colour(group_index(d, d.letters[i - d.group_order.size()].group));
    s += "<rect x=\"" + num(kMargin) + "\" y=\"" + num(y - 9) + "\" width=\"10\" height=\"10\" fill=\"" + hex(swatch) +
         "\"/><text x=\"" + num(kMargin + 16) + "\" y=\"" + num(y) + "\">" + xml_escape(lines[i]) + "</text>\n";
  }
  s += "</g>\n</svg>\n";
  return s;
}

}  // namespace gr1x
