// gr1x benchmark maps: buildings of corridors and rooms, as LTLMoP .regions.
//
// make_building_map({regions, seed}) lays out a building of exactly
// `regions` places (2 ≤ regions ≤ 10^6), deterministically from (regions,
// seed) on every platform (mt19937_64 and plain modular arithmetic, no
// std distributions):
//
//   * bands of W = ⌈√regions⌉ columns, one under the other; a band is a
//     corridor of W segments `h<band>_<col>` with a room slot north and
//     south of each segment;
//   * a room `r<k>` (numbered in the order they are laid out) fills a slot
//     with probability 7/8 and has a door to its corridor segment; two
//     neighbouring rooms on the same side share a door with probability
//     1/8 (suites, so the map has cycles besides the corridors);
//   * stairs `s<band>` join band b−1 to band b at alternate ends (a
//     serpentine), and band b is laid out from the end its stairs reach;
//   * the first room is `mailRoom` (north of h0_0, always present).
//
// Places are added one at a time, each next to one already placed, until
// there are `regions` of them: the map is connected by construction (the
// test checks it through the front end's reader).
//
// to_regions_text() writes LTLMoP's tab-separated format (rect regions,
// a `boundary`, Transitions with the shared face of each door), the format
// data/ltlmop/hotel/hotel.regions uses; parse_regions() reads it back.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace gr1x::bench {

struct BuildingMapOptions {
  std::size_t regions = 12;  // 2 … 10^6
  std::uint64_t seed = 1;
};

struct BuildingPlace {
  enum class Kind : std::uint8_t { Corridor, Room, Stairs };
  std::string name;
  Kind kind = Kind::Room;
  double x = 0, y = 0, width = 0, height = 0;  // LTLMoP coordinates (y down)
};

struct BuildingDoor {
  std::size_t a = 0, b = 0;          // places, a < b
  double x1 = 0, y1 = 0, x2 = 0, y2 = 0;  // the shared face
};

struct BuildingMap {
  std::size_t regions = 0;
  std::uint64_t seed = 0;
  std::vector<BuildingPlace> places;  // in layout order; places[0] is h0_0, places[1] mailRoom
  std::vector<BuildingDoor> doors;
  double width = 0, height = 0;       // the boundary

  // Room indices (mailRoom first), corridor and stairs indices, in layout order.
  std::vector<std::size_t> rooms() const;
  std::vector<std::size_t> corridors() const;
};

// Throws gr1x::Error (Usage) for regions outside 2 … 10^6.
BuildingMap make_building_map(const BuildingMapOptions& options);

// The LTLMoP .regions text of the map (tab format).
std::string to_regions_text(const BuildingMap& map);

// `count` rooms spread over the map (every ⌊rooms/count⌋-th room after
// mailRoom, deterministic), for offices and patrol rounds. Fewer when the
// map has fewer rooms than `count` + 1.
std::vector<std::string> spread_rooms(const BuildingMap& map, std::size_t count, std::size_t offset = 0);

}  // namespace gr1x::bench
