// LTLMoP .regions files: the named places of a map, its obstacles and which
// places touch, and (for drawing the map only) each place's outline.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace gr1x {

// The outline of a region in map coordinates (LTLMoP's: x right, y down),
// only for drawing the map.
struct RegionShape {
  std::vector<std::pair<double, double>> points;  // empty when the file gives none
  int red = 200, green = 200, blue = 200;         // the file's colour
};

// The places of a .regions file: `boundary` and Obstacles removed.
struct RegionMap {
  std::string file;
  std::vector<std::string> regions;  // in file order
  // Adjacent pairs (i < j), from Transitions; staying is always allowed.
  std::vector<std::pair<std::size_t, std::size_t>> adjacent;
  std::vector<std::string> notes;  // approximations made (printed by compile)
  // Parallel to `regions` (see parse_region_shapes).
  std::vector<RegionShape> shapes;

  std::ptrdiff_t find(const std::string& name) const;  // exact name, or -1
  bool are_adjacent(std::size_t a, std::size_t b) const;
};

// Reads both region formats (one tab-separated line per region, or a JSON
// list of objects with "name"), Obstacles and Transitions. Throws
// gr1x::Error (Input) at file:line:column for a malformed file, and for a
// place whose name is not a proposition name (gr1x/mission.hpp) or repeats
// another's up to case.
RegionMap parse_regions(const std::string& text, const std::string& file);
// Reads the file (a regular file of at most 256 MiB) and parses it.
RegionMap read_regions_file(const std::string& path);
// The polygons of `regions` in a .regions text (JSON "points" offset by
// "position", or the tab format's vertices offset by Pos X/Y), one per name;
// a region the file gives no usable geometry for gets no points. Never
// throws: the geometry is only drawn. parse_regions() fills RegionMap::shapes
// with it.
std::vector<RegionShape> parse_region_shapes(const std::string& text, const std::vector<std::string>& regions);

}  // namespace gr1x
