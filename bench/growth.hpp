// gr1x benchmark growth sequences: missions whose groups grow one member at
// a time, for the global-vs-local re-solve suite (tools/resolve_bench.cpp).
//
// A GrowthSequence is a mission and the group contents of each step: step 0
// is the base mission, step i has i members more. spec(i) translates it
// through the front end users call (translate(mission, groups), the call
// the executor makes when a group grows), or builds it through the public
// IR for the grid family. Families:
//
//   mailbot         Structured English mailbot (data/ltlmop/mailbot/
//                   dynamicletters_simple.spec) on a building map: step i
//                   adds letter l<i> (a sensor) and its office (a room) —
//                   change "sensor";
//   mailbot_memory  the same with a memory slot per letter, "carrying
//                   letter i" (`After each time you are sensing each
//                   Letter, visit the corresponding Office`: the memory
//                   _after_each_1_l<i> rises with the letter's sensor and
//                   falls in its office): step i adds the letter, its slot
//                   and its office — change "sensor+memory";
//   patrol          the mailbot with `letters` letters known, whose patrol
//                   group grows one room at a time — change "region";
//   mailbot_pickups the mailbot with `letters` letters known and a group
//                   Pickups (`Visit each Pickup at least once`: the memory
//                   _at_least_once_<k>_<room> rises in its room) that grows
//                   one room per step — change "memory": one new output,
//                   its update m' <-> (m | room) and the goal []<>m, nothing
//                   else (the suite's only pure memory member);
//   grid            the grid delivery family (grid_spec.hpp), M → M+1
//                   letters — change "sensor+memory" (letter_i and pending_i).
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "building_map.hpp"
#include "grid_spec.hpp"
#include "gr1x/semantics.hpp"
#include "gr1x/spec.hpp"
#include "gr1x/structured_english.hpp"

namespace gr1x::bench {

struct GrowthSequence {
  std::string family;       // "mailbot", "mailbot_memory", "patrol", "grid"
  std::size_t size = 0;     // regions of the map (grid: N)
  std::size_t steps = 0;    // growth steps after the base (spec(0) … spec(steps))
  Semantics semantics = Semantics::Robotics;
  std::function<Spec(std::size_t step)> spec;
  std::function<std::string(std::size_t step)> change;  // what step i ≥ 1 added
  // Structured English families: the mission and each step's groups.
  std::shared_ptr<const Mission> mission;
  std::function<GroupContents(std::size_t step)> groups;
};

// The Structured English of the mailbot families on `map`: patrol rooms
// are mailRoom and `patrol_rooms` − 1 rooms spread over the map (or, for
// the patrol family, only mailRoom: the group grows), letters start empty.
struct MailbotMissionOptions {
  bool memory = false;            // a memory per letter ("carrying letter i")
  std::size_t patrol_rooms = 3;   // mailRoom and 2 more
  bool pickups = false;           // a group Pickups, empty, each visited at least once (a memory per room)
};
std::string mailbot_mission_text(const BuildingMap& map, const MailbotMissionOptions& options);
// The same as a whole LTLMoP .spec file, whose RegionFile is `region_file`.
std::string mailbot_spec_file(const BuildingMap& map, const MailbotMissionOptions& options,
                              const std::string& region_file);

// Region encoding of the translated missions: one-hot (what the executor
// uses) up to kOneHotMaxRegions regions, LTLMoP's bits beyond (one-hot's
// exactly-one constraint has regions² clauses).
inline constexpr std::size_t kOneHotMaxRegions = 200;

GrowthSequence mailbot_growth(const BuildingMap& map, std::size_t letters, bool memory);
// `rooms` steps, or as many as the map has rooms besides mailRoom.
GrowthSequence patrol_growth(const BuildingMap& map, std::size_t rooms, std::size_t letters);
// `rooms` steps (fewer on a small map), each adding a pickup room.
GrowthSequence pickup_growth(const BuildingMap& map, std::size_t rooms, std::size_t letters);
GrowthSequence grid_growth(const GridSpecOptions& base, std::size_t letters);

}  // namespace gr1x::bench
