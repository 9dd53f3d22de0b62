// Building maps of corridors and rooms (building_map.hpp).
#include "building_map.hpp"

#include <cmath>
#include <random>
#include <sstream>

#include "gr1x/error.hpp"

namespace gr1x::bench {

namespace {

// Layout units: a column is 10 wide; a band is 30 high (north rooms 0–10,
// corridor 10–20, south rooms 20–30); stairs are 10-wide strips outside the
// bands' ends, from the corridor of band b−1 to the corridor of band b.
constexpr double kColumn = 10, kBand = 30, kMargin = 10;

struct Layout {
  BuildingMap map;
  std::size_t target = 0;
  bool full() const { return map.places.size() >= target; }

  std::size_t add(std::string name, BuildingPlace::Kind kind, double x, double y, double w, double h) {
    map.places.push_back({std::move(name), kind, x, y, w, h});
    return map.places.size() - 1;
  }
  void door(std::size_t a, std::size_t b, double x1, double y1, double x2, double y2) {
    if (a > b) std::swap(a, b);
    map.doors.push_back({a, b, x1, y1, x2, y2});
  }
};

}  // namespace

std::vector<std::size_t> BuildingMap::rooms() const {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < places.size(); ++i)
    if (places[i].kind == BuildingPlace::Kind::Room) out.push_back(i);
  return out;
}

std::vector<std::size_t> BuildingMap::corridors() const {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < places.size(); ++i)
    if (places[i].kind != BuildingPlace::Kind::Room) out.push_back(i);
  return out;
}

BuildingMap make_building_map(const BuildingMapOptions& options) {
  if (options.regions < 2 || options.regions > 1'000'000)
    throw Error(ErrorKind::Usage, "building map: the number of regions must be from 2 to 1000000, not " +
                                      std::to_string(options.regions));
  std::mt19937_64 rng(options.seed * 0x9E3779B97F4A7C15ull + options.regions);
  auto chance = [&](unsigned eighths) { return rng() % 8 < eighths; };

  Layout l;
  l.target = options.regions;
  l.map.regions = options.regions;
  l.map.seed = options.seed;
  const auto columns = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(options.regions))));
  const std::size_t w = std::max<std::size_t>(2, columns);
  std::size_t rooms = 0;
  std::size_t previous_end = 0;  // band b−1's corridor segment at the end the stairs leave from
  for (std::size_t band = 0; !l.full(); ++band) {
    const double top = kMargin + static_cast<double>(band) * kBand;
    const bool left_to_right = band % 2 == 0;
    std::size_t stairs = 0;
    if (band > 0) {
      // Stairs at the end where band b−1 finished: right after an even band, left after an odd one.
      const double x = left_to_right ? kMargin - kColumn : kMargin + static_cast<double>(w) * kColumn;
      stairs = l.add("s" + std::to_string(band), BuildingPlace::Kind::Stairs, x, top - kBand + 10, kColumn, kBand);
      const double face_x = left_to_right ? kMargin : x;
      l.door(previous_end, stairs, face_x, top - kBand + 10, face_x, top - kBand + 20);
      if (l.full()) break;
    }
    // Room slots of this band: index by column, north/south; SIZE_MAX when empty.
    std::vector<std::size_t> north(w, SIZE_MAX), south(w, SIZE_MAX);
    std::size_t last = SIZE_MAX;
    for (std::size_t step = 0; step < w && !l.full(); ++step) {
      const std::size_t col = left_to_right ? step : w - 1 - step;
      const double x = kMargin + static_cast<double>(col) * kColumn;
      const std::size_t seg = l.add("h" + std::to_string(band) + "_" + std::to_string(col),
                                    BuildingPlace::Kind::Corridor, x, top + 10, kColumn, 10);
      if (step == 0 && band > 0) {
        const double face_x = left_to_right ? kMargin : kMargin + static_cast<double>(w) * kColumn;
        l.door(stairs, seg, face_x, top + 10, face_x, top + 20);
      }
      if (last != SIZE_MAX) {
        const double face_x = left_to_right ? x : x + kColumn;
        l.door(last, seg, face_x, top + 10, face_x, top + 20);
      }
      last = seg;
      previous_end = seg;
      for (int side = 0; side < 2 && !l.full(); ++side) {
        const bool first_room = band == 0 && step == 0 && side == 0;
        if (!first_room && !chance(7)) continue;
        const double y = side == 0 ? top : top + 20;
        const std::string name = first_room ? "mailRoom" : "r" + std::to_string(++rooms);
        const std::size_t room = l.add(name, BuildingPlace::Kind::Room, x, y, kColumn, 10);
        const double face_y = side == 0 ? top + 10 : top + 20;
        l.door(seg, room, x, face_y, x + kColumn, face_y);
        auto& slots = side == 0 ? north : south;
        slots[col] = room;
        // A suite: a door to the neighbouring room laid out just before.
        const std::size_t before = left_to_right ? (col > 0 ? col - 1 : SIZE_MAX) : (col + 1 < w ? col + 1 : SIZE_MAX);
        if (before != SIZE_MAX && slots[before] != SIZE_MAX && chance(1)) {
          const double face_x = left_to_right ? x : x + kColumn;
          l.door(slots[before], room, face_x, y, face_x, y + 10);
        }
      }
    }
    l.map.height = top + kBand + kMargin;
  }
  l.map.width = static_cast<double>(w) * kColumn + 2 * kMargin;
  return l.map;
}

std::string to_regions_text(const BuildingMap& map) {
  std::ostringstream out;
  out << "# This is a region definition file for the LTLMoP toolkit.\n"
         "# Format details are described at the beginning of each section below.\n"
         "# Note that all values are separated by *tabs*.\n"
         "# gr1x benchmark building (bench/building_map.hpp): "
      << map.regions << " regions, seed " << map.seed << ".\n\n";
  out << "Background: # Relative path of background image file\nNone\n\n";
  out << "CalibrationPoints: # Vertices to use for map calibration: (vertex_region_name, vertex_index)\n\n";
  out << "Obstacles: # Names of regions to treat as obstacles\n\n";
  out << "Regions: # Name, Type, Pos X, Pos Y, Width, Height, Color R, Color G, Color B, Vertices (x1, y1, x2, y2, ...)\n";
  out << "boundary\trect\t0\t0\t" << map.width << "\t" << map.height << "\t0\t0\t255\n";
  for (const auto& p : map.places) {
    const char* colour = p.kind == BuildingPlace::Kind::Room       ? "255\t255\t0"
                         : p.kind == BuildingPlace::Kind::Corridor ? "0\t255\t0"
                                                                   : "160\t32\t240";
    if (p.name == "mailRoom") colour = "255\t0\t0";
    out << p.name << "\trect\t" << p.x << "\t" << p.y << "\t" << p.width << "\t" << p.height << "\t" << colour
        << "\n";
  }
  out << "\nThumbnail: # Relative path of image file that has region shapes overlayed on background image\nNone\n\n";
  out << "Transitions: # Region 1 Name, Region 2 Name, Bidirectional transition faces (face1_x1, face1_y1, "
         "face1_x2, face1_y2, face2_x1, ...)\n";
  for (const auto& d : map.doors)
    out << map.places[d.a].name << "\t" << map.places[d.b].name << "\t" << d.x1 << "\t" << d.y1 << "\t" << d.x2
        << "\t" << d.y2 << "\n";
  return out.str();
}

std::vector<std::string> spread_rooms(const BuildingMap& map, std::size_t count, std::size_t offset) {
  const std::vector<std::size_t> rooms = map.rooms();
  std::vector<std::string> out;
  if (rooms.size() < 2 || count == 0) return out;
  const std::size_t others = rooms.size() - 1;  // not mailRoom
  const std::size_t n = std::min(count, others);
  for (std::size_t i = 0; i < n; ++i) out.push_back(map.places[rooms[1 + (offset + i * others / n) % others]].name);
  return out;
}

}  // namespace gr1x::bench
