// Growth sequences of the re-solve suite (growth.hpp).
#include "growth.hpp"

#include <sstream>

#include "gr1x/error.hpp"
#include "gr1x/regions.hpp"

namespace gr1x::bench {

namespace {

std::string letter_name(std::size_t i) { return "l" + std::to_string(i); }

TranslateOptions encoding_for(const BuildingMap& map) {
  TranslateOptions o;
  o.region_encoding = map.regions <= kOneHotMaxRegions ? gr1x::RegionEncoding::OneHot : gr1x::RegionEncoding::Bits;
  return o;
}

std::shared_ptr<const Mission> parse(const BuildingMap& map, const MailbotMissionOptions& options) {
  // Through the front end's reader, as a .regions file on disk would go.
  const RegionMap regions =
      parse_regions(to_regions_text(map), "building-" + std::to_string(map.regions) + ".regions");
  return std::make_shared<const Mission>(mission_from_text(mailbot_mission_text(map, options), {"newLetter"},
                                                           {"resynthesize"}, {}, regions,
                                                           "mailbot-building.spec"));
}

// The offices of letters 1 … k: rooms spread over the map, in turn.
std::vector<std::string> offices(const BuildingMap& map, std::size_t letters) {
  const std::vector<std::string> rooms = spread_rooms(map, std::max<std::size_t>(letters, 1), 1);
  if (rooms.empty()) throw Error(ErrorKind::Usage, "building map: no room besides mailRoom for an office");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < letters; ++i) out.push_back(rooms[i % rooms.size()]);
  return out;
}

void add_letters(GroupContents& g, const std::vector<std::string>& office, std::size_t k) {
  for (std::size_t i = 1; i <= k; ++i) {
    // As the executor grounds a new letter: partners by position, so that
    // two letters may share an office.
    g.add_to_group("Letters", letter_name(i));
    g.set_partner("Letters", letter_name(i), "Offices", office[i - 1]);
  }
}

}  // namespace

std::string mailbot_mission_text(const BuildingMap& map, const MailbotMissionOptions& options) {
  std::ostringstream s;
  std::vector<std::string> patrol = {"mailRoom"};
  if (options.patrol_rooms > 1)
    for (const auto& r : spread_rooms(map, options.patrol_rooms - 1, 0)) patrol.push_back(r);
  s << "# The mailbot (data/ltlmop/mailbot/dynamicletters_simple.spec) on a generated building.\n";
  s << "Group Letters is empty\n";
  s << "Group Offices is empty\n";
  s << "Group PatrolRooms is";
  for (std::size_t i = 0; i < patrol.size(); ++i) s << (i ? ", " : " ") << patrol[i];
  s << "\n";
  if (options.pickups) s << "Group Pickups is empty\n";
  s << "Letters correspond to Offices\n";
  if (options.memory) {
    // One memory per letter, _after_each_1_<letter>: "carrying letter i",
    // set when its sensor is read, reset in its office.
    s << "After each time you are sensing each Letter, visit the corresponding Office\n";
  } else {
    s << "If you are sensing any Letter then go to the corresponding Office\n";
  }
  s << "If you are not sensing any Letters then visit each PatrolRoom\n";
  // Last, so that a new pickup's memory is the last output.
  if (options.pickups) s << "Visit each Pickup at least once\n";
  s << "If you are sensing newLetter then add to group Letters and resynthesize\n";
  return s.str();
}

std::string mailbot_spec_file(const BuildingMap& map, const MailbotMissionOptions& options,
                              const std::string& region_file) {
  std::ostringstream s;
  s << "# This is a specification definition file for the LTLMoP toolkit.\n"
       "# Format details are described at the beginning of each section below.\n\n\n"
       "======== SETTINGS ========\n\n"
       "Actions: # List of action propositions and their state (enabled = 1, disabled = 0)\n"
       "resynthesize, 1\n\n"
       "Customs: # List of custom propositions\n\n"
       "RegionFile: # Relative path of region description file\n"
    << region_file << "\n\n"
    << "Sensors: # List of sensor propositions and their state (enabled = 1, disabled = 0)\n"
       "newLetter, 1\n\n\n"
       "======== SPECIFICATION ========\n\n"
       "Spec: # Specification in structured English\n"
    << mailbot_mission_text(map, options);
  return s.str();
}

GrowthSequence mailbot_growth(const BuildingMap& map, std::size_t letters, bool memory) {
  GrowthSequence seq;
  seq.family = memory ? "mailbot_memory" : "mailbot";
  seq.size = map.regions;
  seq.steps = letters;
  seq.mission = parse(map, {memory, 3, false});
  const std::vector<std::string> office = offices(map, letters);
  const auto mission = seq.mission;
  seq.groups = [mission, office](std::size_t step) {
    GroupContents g = mission->initial_groups();
    add_letters(g, office, step);
    return g;
  };
  const TranslateOptions encoding = encoding_for(map);
  const auto groups = seq.groups;
  seq.spec = [mission, groups, encoding](std::size_t step) { return translate(*mission, groups(step), encoding); };
  seq.change = [memory](std::size_t) { return std::string(memory ? "sensor+memory" : "sensor"); };
  return seq;
}

GrowthSequence patrol_growth(const BuildingMap& map, std::size_t rooms, std::size_t letters) {
  GrowthSequence seq;
  seq.family = "patrol";
  seq.size = map.regions;
  seq.steps = rooms;
  seq.mission = parse(map, {false, 1, false});
  const std::vector<std::string> office = offices(map, letters);
  // New patrol rooms: spread over the map, away from the offices' offset.
  // A small map has fewer rooms than steps asked for: as many steps as rooms besides mailRoom.
  const std::vector<std::string> patrol = spread_rooms(map, rooms, 2);
  if (patrol.empty()) throw Error(ErrorKind::Usage, "building map: no room besides mailRoom to patrol");
  seq.steps = patrol.size();
  const auto mission = seq.mission;
  seq.groups = [mission, office, letters, patrol](std::size_t step) {
    GroupContents g = mission->initial_groups();
    add_letters(g, office, letters);
    for (std::size_t i = 0; i < step; ++i) g.add_to_group("PatrolRooms", patrol[i]);
    return g;
  };
  const TranslateOptions encoding = encoding_for(map);
  const auto groups = seq.groups;
  seq.spec = [mission, groups, encoding](std::size_t step) { return translate(*mission, groups(step), encoding); };
  seq.change = [](std::size_t) { return std::string("region"); };
  return seq;
}

GrowthSequence pickup_growth(const BuildingMap& map, std::size_t rooms, std::size_t letters) {
  GrowthSequence seq;
  seq.family = "mailbot_pickups";
  seq.size = map.regions;
  seq.mission = parse(map, {false, 3, true});
  const std::vector<std::string> office = offices(map, letters);
  // Pickup rooms: spread over the map, at another offset than the offices.
  const std::vector<std::string> pickups = spread_rooms(map, rooms, 3);
  if (pickups.empty()) throw Error(ErrorKind::Usage, "building map: no room besides mailRoom for a pickup");
  seq.steps = pickups.size();
  const auto mission = seq.mission;
  seq.groups = [mission, office, letters, pickups](std::size_t step) {
    GroupContents g = mission->initial_groups();
    add_letters(g, office, letters);
    for (std::size_t i = 0; i < step; ++i) g.add_to_group("Pickups", pickups[i]);
    return g;
  };
  const TranslateOptions encoding = encoding_for(map);
  const auto groups = seq.groups;
  seq.spec = [mission, groups, encoding](std::size_t step) { return translate(*mission, groups(step), encoding); };
  seq.change = [](std::size_t) { return std::string("memory"); };
  return seq;
}

GrowthSequence grid_growth(const GridSpecOptions& base, std::size_t letters) {
  GrowthSequence seq;
  seq.family = "grid";
  seq.size = base.regions;
  seq.steps = letters;
  seq.semantics = Semantics::Standard;  // as gr1x solve reads the family's slugsin
  seq.spec = [base](std::size_t step) {
    GridSpecOptions o = base;
    o.letters = base.letters + step;
    return make_grid_spec(o);
  };
  seq.change = [](std::size_t) { return std::string("sensor+memory"); };
  return seq;
}

}  // namespace gr1x::bench
