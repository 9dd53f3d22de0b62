// The run's SVG map, rendered by a real SVG renderer (rsvg-convert, Debian's
// librsvg2-bin) and checked on the pixels: region fills by group, the path,
// the pick-up and delivery markers in their groups' colours.
#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "gr1x/executor.hpp"
#include "gr1x/simulator.hpp"
#include "test_support.hpp"

namespace gr1x {
namespace {

using Point = std::pair<double, double>;

struct Image {
  unsigned width = 0, height = 0;
  std::vector<unsigned char> rgb;
  std::array<int, 3> at(double x, double y) const {
    const auto px = static_cast<unsigned>(std::lround(x)), py = static_cast<unsigned>(std::lround(y));
    if (px >= width || py >= height) return {-1, -1, -1};
    const std::size_t i = (std::size_t(py) * width + px) * 3;
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

Image read_png(const std::string& path) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  Image out;
  if (!png_image_begin_read_from_file(&image, path.c_str())) return out;
  image.format = PNG_FORMAT_RGB;
  out.width = image.width;
  out.height = image.height;
  out.rgb.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, out.rgb.data(), 0, nullptr)) out = {};
  return out;
}

bool close_to(std::array<int, 3> a, std::array<int, 3> b, int tolerance = 6) {
  for (int i = 0; i < 3; ++i)
    if (std::abs(a[i] - b[i]) > tolerance) return false;
  return true;
}

std::string show(std::array<int, 3> c) {
  return "(" + std::to_string(c[0]) + "," + std::to_string(c[1]) + "," + std::to_string(c[2]) + ")";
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

double segment_distance(Point p, Point a, Point b) {
  const double dx = b.first - a.first, dy = b.second - a.second, len = dx * dx + dy * dy;
  double t = len > 0 ? ((p.first - a.first) * dx + (p.second - a.second) * dy) / len : 0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p.first - (a.first + t * dx), p.second - (a.second + t * dy));
}

// A point of region k far from its edges, the path, the markers and the
// labels: where only the region's fill is drawn.
std::optional<Point> clear_point(const MapLayout& layout, std::size_t k, const std::vector<std::pair<Point, Point>>& path) {
  const auto& poly = layout.polygons[k];
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (const auto& [x, y] : poly) x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
  for (double y = y0 + 6; y < y1 - 6; y += 3)
    for (double x = x0 + 6; x < x1 - 6; x += 3) {
      const Point p{x, y};
      if (!inside(poly, p)) continue;
      bool ok = true;
      for (std::size_t i = 0, j = poly.size() - 1; i < poly.size() && ok; j = i++) ok = segment_distance(p, poly[i], poly[j]) > 5;
      for (const auto& [a, b] : path) ok = ok && segment_distance(p, a, b) > 8;
      for (const auto& m : layout.pickups) ok = ok && !(std::hypot(p.first - m.first, p.second - m.second) < 10);
      for (const auto& m : layout.deliveries) ok = ok && !(std::hypot(p.first - m.first, p.second - m.second) < 10);
      for (const auto& a : layout.anchors)  // labels sit above anchors; the start ring on one
        ok = ok && !(std::abs(p.first - a.first) < 40 && p.second > a.second - 24 && p.second < a.second + 10);
      if (ok) return p;
    }
  return std::nullopt;
}

TEST(ExecutorMap, TheRenderedMapShowsGroupsPathAndLetters) {
  if (std::system("command -v rsvg-convert >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "rsvg-convert is not installed (Debian librsvg2-bin; scripts/install-deps.sh installs it)";
  Executor ex(load_mission(test::data_path("ltlmop/mailbot/dynamicletters_simple.spec")));
  const EventScript script =
      parse_events("start mailRoom\nsteps 40\nat 4 letter alice to r1\nat 12 letter bob to r4\nat 13 letter carol to r6\n", "s");
  Simulation sim(ex, &script, {});
  sim.run();
  const MapDrawing drawing = sim.drawing();
  ASSERT_EQ(drawing.letters.size(), 3u);
  for (const auto& l : drawing.letters) ASSERT_TRUE(l.delivered) << l.name;
  const RegionMap& map = ex.structured_mission()->regions;
  const MapLayout layout = map_layout(map, drawing);

  const auto dir = std::filesystem::temp_directory_path() / ("gr1x-map-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string svg = (dir / "map.svg").string(), png = (dir / "map.png").string();
  std::ofstream(svg) << render_map_svg(map, drawing);
  ASSERT_EQ(std::system(("rsvg-convert -f png -o '" + png + "' '" + svg + "'").c_str()), 0);
  const Image img = read_png(png);
  std::filesystem::remove_all(dir);
  ASSERT_EQ(img.width, static_cast<unsigned>(std::lround(layout.width)));
  ASSERT_EQ(img.height, static_cast<unsigned>(std::lround(layout.height)));

  // The path, as drawn: consecutive distinct regions.
  std::vector<std::pair<Point, Point>> path;
  std::string last;
  for (const auto& r : drawing.path) {
    if (r == last) continue;
    if (!last.empty())
      path.push_back({layout.anchors[static_cast<std::size_t>(map.find(last))], layout.anchors[static_cast<std::size_t>(map.find(r))]});
    last = r;
  }
  ASSERT_GT(path.size(), 10u);

  // Fills: group index in declaration order (Letters 0, Offices 1, PatrolRooms 2).
  const std::vector<std::string> groups = drawing.group_order;
  ASSERT_EQ(groups, (std::vector<std::string>{"Letters", "Offices", "PatrolRooms"}));
  const std::map<std::string, std::array<int, 3>> expected = {
      {"r1", region_fill(group_colour(1))},      {"r4", region_fill(group_colour(1))},
      {"r6", region_fill(group_colour(1))},      {"mailRoom", region_fill(group_colour(2))},
      {"hallW", region_fill(group_colour(2))},   {"hallN", region_fill(group_colour(2))},
      {"lounge", kPlainRegionFill},              {"closet", kPlainRegionFill},
      {"r3", kPlainRegionFill}};
  for (const auto& [region, colour] : expected) {
    const auto k = map.find(region);
    ASSERT_GE(k, 0) << region;
    const auto p = clear_point(layout, static_cast<std::size_t>(k), path);
    ASSERT_TRUE(p) << "no clear point in " << region;
    EXPECT_TRUE(close_to(img.at(p->first, p->second), colour))
        << region << " at (" << p->first << "," << p->second << "): " << show(img.at(p->first, p->second))
        << ", expected " << show(colour);
  }
  // The path's stroke, a third of the way along each segment that does not
  // run under a marker or a label.
  std::size_t checked = 0;
  for (const auto& [a, b] : path) {
    const Point p{a.first + (b.first - a.first) / 3, a.second + (b.second - a.second) / 3};
    bool under = false;
    for (const auto& m : layout.pickups) under |= std::hypot(p.first - m.first, p.second - m.second) < 10;
    for (const auto& m : layout.deliveries) under |= std::hypot(p.first - m.first, p.second - m.second) < 10;
    for (const auto& c : layout.anchors) under |= std::abs(p.first - c.first) < 40 && std::abs(p.second - c.second + 8) < 10;
    if (under) continue;
    ++checked;
    // The 3-pixel stroke is anti-aliased: one pixel next to the point is fully covered.
    bool found = false;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) found |= close_to(img.at(p.first + dx, p.second + dy), kPathColour, 12);
    EXPECT_TRUE(found) << "path at (" << p.first << "," << p.second << "): " << show(img.at(p.first, p.second));
  }
  EXPECT_GT(checked, 5u);
  // Markers: discs in the Letters colour where each letter was picked up,
  // squares in the Offices colour where it was delivered.
  for (std::size_t i = 0; i < drawing.letters.size(); ++i) {
    const auto [px, py] = layout.pickups[i];
    EXPECT_TRUE(close_to(img.at(px, py), group_colour(0))) << drawing.letters[i].name << " pick-up: " << show(img.at(px, py));
    const auto [qx, qy] = layout.deliveries[i];
    EXPECT_TRUE(close_to(img.at(qx, qy), group_colour(1))) << drawing.letters[i].name << " delivery: " << show(img.at(qx, qy));
    // The delivery square lies in the letter's office.
    EXPECT_TRUE(inside(layout.polygons[static_cast<std::size_t>(map.find(drawing.letters[i].office))], {qx, qy}));
  }
}

TEST(ExecutorMap, RegionShapesAreReadFromBothRegionFormats) {
  const RegionMap json = read_regions_file(test::data_path("ltlmop/mailbot/slurp_hospital.regions"));
  ASSERT_EQ(json.shapes.size(), json.regions.size());
  for (std::size_t i = 0; i < json.regions.size(); ++i) EXPECT_GE(json.shapes[i].points.size(), 3u) << json.regions[i];
  // r1 is a polygon at position (448, 271) with first point (0, 3); closet a
  // rect of 58 × 87 at (168, 566).
  const auto r1 = static_cast<std::size_t>(json.find("r1")), closet = static_cast<std::size_t>(json.find("closet"));
  EXPECT_EQ(json.shapes[r1].points[0], (std::pair<double, double>{448.0, 274.0}));
  EXPECT_EQ(json.shapes[closet].points[2], (std::pair<double, double>{226.0, 653.0}));
  const std::string tab =
      "Regions: # Name, Type, Pos X, Pos Y, Width, Height, Color R, Color G, Color B, Vertices\n"
      "a\tpoly\t10\t20\t5\t5\t1\t2\t3\t0\t0\t5\t0\t5\t5\n"
      "b\trect\t0\t0\t4\t2\t9\t9\t9\n"
      "c\tpoly\t0\t0\tbad\n"
      "Transitions:\n";
  const RegionMap m = parse_regions(tab, "t.regions");
  ASSERT_EQ(m.shapes.size(), 3u);
  EXPECT_EQ(m.shapes[0].points, (std::vector<std::pair<double, double>>{{10, 20}, {15, 20}, {15, 25}}));
  EXPECT_EQ(m.shapes[0].red, 1);
  EXPECT_EQ(m.shapes[1].points.size(), 4u);
  EXPECT_TRUE(m.shapes[2].points.empty());  // unreadable geometry: none, and the map still loads
}

}  // namespace
}  // namespace gr1x
