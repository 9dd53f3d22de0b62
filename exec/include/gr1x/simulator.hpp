// gr1x — the simulator behind `gr1x run`: an event script (or random sensor
// values) drives a gr1x::Executor; each step is recorded for the log, the
// JSON Lines trace and the SVG map.
//
//   EventScript events = read_events_file("mailbot.events");  // ../docs/events.md
//   Executor robot(load_mission("mailbot.spec"));
//   Simulation sim(robot, &events, {});
//   sim.observer().step = [](const StepRecord& r) { … };
//   sim.run();
//   write_file("map.svg", render_map_svg(robot.structured_mission()->regions, sim.drawing()));
//
// The simulation owns the executor's callbacks while it runs (it records
// resynthesis reports and violations and forwards them to its observer).
// Letters: a `letter X to Y` event raises the mission's trigger sensor (the
// sensor whose sentence adds to the group, e.g. newLetter) for one step,
// offers the Arrival {member X, partner Y, X true} and keeps the sensor X
// true while the robot carries the letter. The simulator delivers it: on
// the step after the robot was in Y with the mission knowing X, it sets X
// false (the events can also set it).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "gr1x/executor.hpp"

namespace gr1x {

// ---------------------------------------------------------------- events

struct EventScript {
  struct Entry {
    enum class Kind { Set, Letter };
    Kind kind = Kind::Set;
    std::uint64_t step = 0;
    std::vector<std::pair<std::string, bool>> values;  // Set: sensor values from this step on
    std::string member, office, via;  // Letter: recipient, office ("" = none named), trigger sensor ("" = the mission's)
    int line = 0;
  };
  std::string file;
  std::string start_region;            // `start REGION` ("" = any)
  std::optional<std::uint64_t> steps;  // `steps N`
  std::vector<Entry> entries;          // sorted by step, file order within a step
};

// Parses the events format (../docs/events.md). Throws gr1x::Error (Input)
// at file:line:column for a malformed line.
EventScript parse_events(const std::string& text, const std::string& file);
EventScript read_events_file(const std::string& path);

// The sensors whose sentences add to each group: (sensor, group) for every
// `if … sensing s … then add to group G` of the mission.
std::vector<std::pair<std::string, std::string>> group_triggers(const Mission& mission);

// ---------------------------------------------------------------- the simulation

struct SimulationOptions {
  std::uint64_t steps = 0;  // 0: the script's `steps`, else its last event + 40; 100 without a script
  std::uint64_t seed = 0;   // random sensor values
  bool auto_deliver = true;
  // Real time per step (0: as fast as possible). A robot's steps take time;
  // with background resynthesis an unpaced run can end before a solve does.
  double step_seconds = 0;
};

struct Letter {
  std::string name, group, office;
  std::uint64_t arrived = 0;    // step the trigger sensor rose
  std::string picked_up_in;     // region the robot was in then
  std::optional<std::uint64_t> delivered;  // step the robot was in the office with it
  std::string delivered_in;
};

struct StepRecord {
  StepResult::Status status = StepResult::Status::Moved;
  std::uint64_t step = 0;
  std::string region;
  std::vector<std::pair<std::string, bool>> sensors;  // the current mission's inputs
  std::vector<std::string> actions;
  GoalInfo goal;
  bool resynthesized = false;
  std::vector<std::string> notes;  // letters arriving, delivered, waiting; violations
};

struct SimulationObserver {
  std::function<void(const StepRecord&)> step;
  std::function<void(const ResynthesisStart&)> resynthesis_started;
  std::function<void(const ResynthesisReport&)> resynthesis;
  std::function<void(const AssumptionViolation&)> violation;
  std::function<void(const CallbackFailure&)> callback_failed;
};

// What the map shows: the path and the letters, with the groups' colours.
struct MapDrawing {
  std::vector<std::string> path;  // region per step (consecutive repeats allowed)
  std::vector<Letter> letters;
  std::vector<std::string> group_order;  // declared groups, for colours
  GroupContents groups;                  // final contents
  std::string title;
};

class Simulation {
 public:
  // `script` may be null (random sensors); it must outlive the simulation.
  Simulation(Executor& executor, const EventScript* script, SimulationOptions options);
  SimulationObserver& observer() { return observer_; }

  // start() and then every step; returns the number of steps run.
  std::uint64_t run();
  std::uint64_t steps_planned() const { return steps_; }

  const std::vector<Letter>& letters() const { return letters_; }
  const std::vector<ResynthesisReport>& reports() const { return reports_; }
  const std::vector<StepRecord>& records() const { return records_; }
  MapDrawing drawing() const;

 private:
  StepRecord record(const StepResult& r, std::vector<std::string> notes) const;
  void random_readings(SensorReadings& readings);
  std::string trigger_for(const std::string& via) const;

  Executor& executor_;
  const EventScript* script_;
  SimulationOptions options_;
  std::uint64_t steps_ = 0;
  SimulationObserver observer_;
  std::mt19937_64 rng_;
  std::vector<std::pair<std::string, std::string>> triggers_;  // (sensor, group)
  std::vector<Letter> letters_;
  std::vector<ResynthesisReport> reports_;
  std::vector<StepRecord> records_;
  std::vector<std::string> pending_notes_;
};

// ---------------------------------------------------------------- output

// One JSON object (one line, no newline) per record.
std::string trace_line(const StepRecord& record);
std::string trace_line(const ResynthesisReport& report);
std::string trace_line(const AssumptionViolation& violation);

// The map's colours: group i (declaration order) has group_colour(i); a
// region in a region group is filled with region_fill(that colour); the
// path is kPathColour; a letter is picked up at a disc of its group's
// colour and delivered at a square of its office group's colour.
std::array<int, 3> group_colour(std::size_t index);
std::array<int, 3> region_fill(std::array<int, 3> group_colour);
inline constexpr std::array<int, 3> kPlainRegionFill = {238, 238, 238};
inline constexpr std::array<int, 3> kPathColour = {34, 34, 34};

// Where things are drawn (SVG user units = pixels when rendered as is).
struct MapLayout {
  double width = 0, height = 0;
  std::vector<std::pair<double, double>> anchors;  // per region: a point inside it (path vertices)
  std::vector<std::pair<double, double>> pickups, deliveries;  // per letter (deliveries: NaN when not delivered)
  std::vector<std::vector<std::pair<double, double>>> polygons;  // per region, in canvas coordinates
};
MapLayout map_layout(const RegionMap& map, const MapDrawing& drawing);
std::string render_map_svg(const RegionMap& map, const MapDrawing& drawing);

}  // namespace gr1x
