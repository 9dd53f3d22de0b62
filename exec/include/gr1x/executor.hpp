// gr1x — the executor: what a robot program links to run a mission.
//
// An Executor loads a mission (LTLMoP Structured English .spec + .regions, or
// slugsin), solves it through solve_spec() (the pipeline `gr1x solve` uses),
// and then steps: sensor readings in, the next region, the robot's actions
// and the goal it pursues out. A step reads the solved game's per-goal ranks
// (SystemRanks) directly: no Mealy machine is built, and a step costs
// microseconds however large the strategy would be as a file.
//
// Stepping the reduced game (ExecutorOptions::reduced_game, the default).
// The executor solves the game built with BuildOptions::reduce_choices:
// label-only inputs (sensors only goals read, e.g. the mailbot's letters)
// are searched instead of enumerated and dominated environment choices are
// dropped, so a bundle's kept choices no longer stand for every x' (the
// executor's mailbot game, not merged: 96–144 states for any number of
// letters, where the full game has 60·2^k). It runs the shadow play of the proof in
// solver/src/enumerate_reduce.hpp:
//   * it keeps the robot's real state v (every variable) and a shadow state
//     s of the reduced game in W with v's bundle key (GameGraph::
//     bundle_variables: what ρe, ρs and the edge goals read as current
//     values, so ρs, ρe and edge goals cannot tell v from s);
//   * on real inputs x' it checks ρe(v, x') by evaluating the spec (no: a
//     broken assumption, handled as on the full game), then tries kept
//     choices c of s's bundle — those with x''s values outside the
//     label-only inputs first — and for each the strategy's moves t (the
//     ranks' best first, then the other good ones) and answers t' = (x',
//     y'(t)) — or, if no t's outputs fit, y' with t's key found by searching
//     the outputs outside the key — when the lift holds: key(t') = key(t),
//     ρs(v, t') on the spec's formulas, and label(c, t) ⊑ label(v → t')
//     (every guarantee the shadow edge meets, the real edge meets; every
//     assumption the real edge meets, the shadow edge meets);
//   * the shadow moves to t, the robot to t'; the goal counter moves on past
//     the goals the shadow's edge meets, then past those the robot's own
//     edge meets (more: a letter the shadow's kept choice has and the robot
//     has not is a goal met anywhere). Moving on wherever a goal is met is
//     sound: σ wins from every state of W for every counter value.
// Why it wins: the shadow play is a play of σ (the ranks) in the reduced
// game, from W, so it never deadlocks and either some assumption holds
// finitely often in it or every guarantee holds infinitely often. The real
// play meets each guarantee wherever the shadow does and each assumption
// only where the shadow does, so the same is true of it. Some lift always
// exists when ρe holds: x' is dominated (label-only assignments by the
// search's antichain, dropped choices by a kept one) by a kept choice c
// whose every successor t has a successor t' of x' with t's key and labels
// no better for the environment (the dominance proof). If none is found
// the step throws Error (Internal) and the robot does not move: a bug, which
// tests/exec/executor_reduced_test.cpp checks never happens. Start: the
// shadow is an initial state that matches the readings outside
// GameGraph::initial_free_inputs (which stand for every value). Recovery
// after a broken assumption and the background switch look the shadow up by
// key (StateIndex). A resynthesis solves the reduced game again globally
// (resolve() does not reuse a reduced graph: which choices dominate depends
// on the goals); the report says which game and its size.
//
// The open world (Maniatopoulos et al., ICRA 2014, Sections V–VI). When an
// `add to group G` action of the mission rises (false → true on a step), the
// executor
//   1. asks the naming callback for the new member's name (default: the name
//      the Arrival offered with the readings carries, else
//      default_member_name(): `letter1`, …), adds it to G, and asks the
//      grounding callback for its partner in every group G corresponds to
//      (default: the partner the Arrival names, e.g. office `r1`, else a new
//      proposition);
//   2. when `resynthesize` holds and the groups differ from those of the last
//      attempt, translates the unchanged mission text again with the new
//      groups and solves again;
//   3. with the current state as the initial condition (the paper's Eq. 4):
//      θe and θs of the translated spec are replaced by the cube of the
//      current state — regions and robot propositions keep their values,
//      sensors are as read now, new propositions are false unless the
//      Arrival sets them;
//   4. continues from that state of the new game, pursuing the goal that
//      matches the one it pursued (same sentence, same or changed formula),
//      else goal 0. Every goal counter is sound there: a state of W is ranked
//      for every goal.
// An update that makes the mission unrealizable keeps the old strategy
// running, reports the goals the environment can block (from
// extract_counter_strategy) and stays pending: the next change is tried
// together with it. An update the front end refuses (a region group given a
// non-region, say) is reported and dropped. `remove from group G` works the
// same way in reverse (the naming callback names the member that leaves).
//
// The robot's control loop:
//
//   gr1x::Executor ex(gr1x::load_mission("mailbot.spec"));   // solves, blocks
//   ex.start(read_sensors(), "mailRoom");
//   for (;;) {
//     const gr1x::StepResult r = ex.step(read_sensors(), arrivals());
//     drive_to(r.region);  for (auto a : r.actions) activate(a);
//   }
//
// Threads, what blocks, what runs where:
//   * Every public member function except snapshot() is for one thread, the
//     control loop's (call them from one thread at a time). Every callback
//     runs on that thread, inside start()/step()/poll()/wait_idle(), never
//     concurrently with another; a callback may call the const queries, not
//     step().
//   * snapshot() may be called from any thread at any time (a UI, a logger).
//   * The constructor solves the initial mission on the calling thread.
//   * Resynthesis runs on one worker thread that the executor owns (the
//     solver's own threads run under it, ExecutorOptions::threads of them).
//     ResynthesisMode::Blocking: step() waits for the new strategy and
//     returns from the new game's state — deterministic; what the simulator
//     and the tests use by default. ResynthesisMode::Background: step()
//     never waits for the solver; see that enum for what is guaranteed.
//   * A step without a resynthesis does no allocation once warmed up (a
//     reading of a sensor name never seen before is stored once) and takes
//     the snapshot's lock, and in background mode the worker's, briefly.
//   * Group changes need `resynthesize` (an action of that name) to take
//     effect; until it holds they stay pending (pending_groups()).
//   * The destructor waits for a running resynthesis, which is asked to stop
//     at its next check (between phases, and at the solver's progress points
//     during enumeration and solving; the rank computation runs to its end).
//
// Failure behaviour: bad files and bad options throw gr1x::Error from the
// constructor; a callback that throws is reported through
// ExecutorCallbacks::callback_failed and the executor goes on with the old
// mission; sensor readings that break the environment's assumptions are
// reported with the formula and sentence they broke, and the robot recovers
// where the game allows it or stops (stays where it is) — never a move
// outside the strategy.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <thread>
#include <unordered_map>
#include <vector>

#include "gr1x/formula_evaluator.hpp"
#include "gr1x/pipeline.hpp"
#include "gr1x/resolve.hpp"
#include "gr1x/spec.hpp"
#include "gr1x/strategy.hpp"
#include "gr1x/structured_english.hpp"

namespace gr1x {

// ---------------------------------------------------------------- re-solving

// How a grown mission is solved again: resolve(), ResolveMode, ResolvePath
// and ResolveStats live in gr1x/resolve.hpp (the solver library), included
// here. ExecutorOptions::resolve picks the mode; Local is the default.

// `spec` with θe and θs replaced by the cube of one state: value(name) for
// each variable (inputs into env init, outputs into sys init), with the
// given origin text. The Eq. 4 initial condition. (By value: a spec moved
// in is not copied.)
Spec with_initial_state(Spec spec, const std::function<bool(const std::string& name)>& value,
                        const std::string& origin_text);

// ---------------------------------------------------------------- indexes on a solved game

// (state, next inputs) → the choice of the state's bundle, in O(1): the
// mailbot's bundles have 2^(k+1) choices, too many to scan on every step.
// With at most 32 inputs each bundle has its own table keyed by the input
// bits (a hit reads no other array of the game); beyond, one table keyed by
// a hash of (bundle, inputs), checked against the game. On a reduced game
// it holds the kept choices only, so most x' are not found: the executor
// does not use it there (a step scans the shadow bundle's few kept choices).
class ChoiceIndex {
 public:
  ChoiceIndex() = default;
  explicit ChoiceIndex(const GameGraph& game);
  // The choice for inputs `next_inputs` (packed like a valuation; bits past
  // num_inputs ignored), or nullopt when they are not admissible from s.
  std::optional<ChoiceId> find(StateId s, Valuation next_inputs) const;

 private:
  static constexpr std::uint64_t kEmptySlot = ~std::uint64_t{0};
  std::uint64_t key(BundleId b, Valuation v) const;
  const GameGraph* game_ = nullptr;
  bool direct_ = false;                // ≤ 32 inputs: per-bundle tables keyed by the input bits
  std::vector<std::uint64_t> table_;   // open addressing; see the constructor
  std::uint64_t mask_ = 0;
  std::vector<std::uint64_t> bundle_begin_, bundle_mask_;  // direct: each bundle's table
};

// Full valuation → state, in O(1): where the robot is in a new game, and
// recovery after a broken assumption. On a full game, the state with that
// valuation. On a reduced game (GameGraph::reduces_choices) a valuation
// need not be a state: the lookup is by bundle key (GameGraph::
// bundle_variables), and gives the state with that valuation if there is
// one, else a state with the same key — a shadow state (see Executor): the
// states of one key have the same choices, so they are all in W or all not.
class StateIndex {
 public:
  StateIndex() = default;
  explicit StateIndex(const GameGraph& game);
  std::optional<StateId> find(Valuation v) const;

 private:
  std::uint64_t hash(Valuation v) const;
  const GameGraph* game_ = nullptr;
  std::vector<std::uint64_t> mask_words_;  // what the lookup compares: every variable, or the bundle key
  std::vector<StateId> table_;
  std::uint64_t mask_ = 0;
};

// ---------------------------------------------------------------- a solved mission

// A liveness goal of the robot, as reported: its index, formula and sentence.
struct GoalInfo {
  std::uint32_t index = 0;
  std::string formula;  // infix
  Origin origin;
};

// One version of the mission, solved: what the executor runs. Immutable once
// built; shared with the worker thread and with callers (tests keep the one
// a step ran on).
struct SolvedMission {
  std::uint64_t id = 0;  // 0 as loaded, then one more per applied resynthesis
  GroupContents groups;
  Spec spec;
  std::unique_ptr<SolveResult> solved;
  std::unique_ptr<SystemRanks> ranks;  // null when no state wins
  ChoiceIndex choices;
  std::vector<GoalInfo> goals;  // one per game.sys_goals entry
  const GameGraph& game() const { return solved->game; }
  const Bitset& winning() const { return solved->solution.winning; }
  // Built on first use (recovery; the switch in background mode builds it
  // on the worker). Not thread-safe: the executor calls it on one thread.
  const StateIndex& states() const;

 private:
  mutable std::unique_ptr<StateIndex> states_;
};

// ---------------------------------------------------------------- callbacks and reports

// What the world says about a member that is about to join a group (a
// letter's recipient and office). Offered with the readings of the step it
// arrives on; the next rise of an add action for `group` (any group when
// empty) uses it, first come first served.
struct Arrival {
  std::string group;   // declared group name, or "" for whichever grows next
  std::string member;  // the new member's name; "" = the naming default
  // Its partners in corresponding groups: (group, partner); group "" = the
  // first group the member's group corresponds to.
  std::vector<std::pair<std::string, std::string>> partners;
  // Values that propositions new to the mission take in the new initial
  // state (e.g. {"alice", true}: the robot now carries alice's letter); the
  // others start false. A sensor that has been read keeps its reading.
  std::vector<std::pair<std::string, bool>> values;
};

struct NamingRequest {
  std::string group;       // declared name of the group that changes
  bool add = true;         // false: a member leaves (`remove from group`)
  std::string suggestion;  // the default answer (see Arrival and the top of this file)
  const GroupContents* groups = nullptr;  // contents before this change
  std::uint64_t step = 0;
};

struct GroundingRequest {
  std::string group, member;  // the new member
  std::string partner_group;  // a group `group` corresponds to
  std::string suggestion;     // the default answer
  const GroupContents* groups = nullptr;
  std::uint64_t step = 0;
};

// A member added to or removed from a group.
struct GroupChange {
  std::string group, member;
  bool added = true;
  std::string partner_of;  // grounding: the member of the corresponding group it pairs with
};

struct GoalChange {
  GoalInfo before, after;
};

struct ResynthesisStart {
  std::uint64_t id = 0;    // 1, 2, … per attempt
  std::uint64_t step = 0;  // the step whose state is the new initial state
  std::vector<GroupChange> changes;  // since the strategy in force
  bool background = false;
};

struct ResynthesisReport {
  std::uint64_t id = 0;
  std::uint64_t step = 0;        // as in ResynthesisStart
  std::uint64_t applied_at = 0;  // step from whose state the new strategy runs (applied only)
  std::vector<GroupChange> changes;
  std::vector<GoalInfo> goals_gained;
  std::vector<GoalChange> goals_changed;
  std::vector<GoalInfo> goals_lost;
  std::size_t states = 0, edges = 0, winning = 0;
  struct Seconds {
    double translate = 0, enumerate = 0, solve = 0, ranks = 0, total = 0;
  } seconds;
  ResolveMode resolve = ResolveMode::Global;  // Local when the previous game was reused
  bool reduced_game = false;  // the game solved is the reduced one (ExecutorOptions::reduced_game); states, edges: its size
  ResolveStats resolve_stats;  // the path taken ("local", "global", "local-fallback-global") and why
  std::size_t ranks_copied = 0;  // goals whose ranks came from the previous mission (local, W unchanged)
  bool realizable = false;
  bool applied = false;  // the executor now runs the new strategy
  // Unrealizable: the goals the environment can keep from holding (the
  // counter-strategy's blocked goals, the initial node's first), and whether
  // it can drive the robot where no move keeps its safety formulas.
  std::vector<GoalInfo> unmet_goals;
  bool safety_unkeepable = false;
  std::string error;    // the front end or solver refused the update
  std::string message;  // one line for a log
};

// An env safety formula the readings broke, with its sentence.
struct BrokenAssumption {
  std::string formula;  // infix
  Origin origin;
};

struct AssumptionViolation {
  std::uint64_t step = 0;
  std::vector<BrokenAssumption> broken;  // empty: env init (at start) or no single formula to blame
  bool recovered = false;  // the robot continues from a winning state matching the readings
  std::string message;
};

struct CallbackFailure {
  std::string callback;  // "name_member", "ground_partner", …
  std::string what;
  std::uint64_t step = 0;
};

// Every member may be empty (then the default applies or nothing is called).
struct ExecutorCallbacks {
  std::function<std::string(const NamingRequest&)> name_member;
  std::function<std::string(const GroundingRequest&)> ground_partner;
  std::function<void(const ResynthesisStart&)> resynthesis_started;
  // Called before the new strategy is installed: if it throws, the executor
  // keeps the old mission and the update stays pending.
  std::function<void(const ResynthesisReport&)> resynthesis_finished;
  std::function<void(const AssumptionViolation&)> assumption_violated;
  // A callback above threw (what it threw, as text). Exceptions from this
  // one are swallowed.
  std::function<void(const CallbackFailure&)> callback_failed;
};

// ---------------------------------------------------------------- options and results

enum class ResynthesisMode {
  // step() waits for the new strategy and continues from the new game's
  // initial state (the state the step reached). Deterministic.
  Blocking,
  // step() never waits for the solver. Until the new strategy is ready the
  // robot runs the old one: every move is a move of the old strategy, under
  // the old mission. When it is ready, at the start of the next step (or
  // poll()), the executor switches if the robot's current state — extended
  // with the new propositions as described at the top — is a winning state
  // of the new game: from then on every move is the new strategy's, with a
  // sound goal counter. If it is not (the robot left the part of the new
  // game reached from where the solve started), the result is reported
  // (applied = false) and the same update is solved again from the current
  // state. Changes that arrive while a solve runs are solved next.
  Background,
};

struct ExecutorOptions {
  std::optional<Semantics> semantics;  // default: robotics for .spec, standard for slugsin
  std::string engine = kDefaultEngine;
  unsigned threads = 0;       // solver threads (0 = all)
  std::size_t max_memory = 0;  // 0 = default_memory_budget()
  ResynthesisMode resynthesis = ResynthesisMode::Blocking;
  // Local: reuse the previous game where the change allows (gr1x/resolve.hpp).
  ResolveMode resolve = ResolveMode::Local;
  // Solve and step the reduced game (BuildOptions::reduce_choices: label-
  // only inputs searched, dominated environment choices dropped; the
  // mailbot's game has 96–144 states for any number of letters) through a
  // shadow play (see "Stepping the reduced game" at the top of this file).
  // false: the full game, every x' a choice (for comparison and tests).
  bool reduced_game = true;
  // Tie-breaks among equally good moves (same seed, same run). Among the
  // moves of the strategy the executor prefers the best class and rank
  // (SystemRanks::best_move's order), then fewer robot actions switched on,
  // so that an action the mission does not force goes back to false (an
  // `add to group` action must fall before it can rise again).
  std::uint64_t seed = 0;
};

// Sensor values by name. Sensors not named keep their last value (false
// before the first reading); names the mission does not know yet are kept
// for when it does (a new letter's sensor).
using SensorReadings = std::map<std::string, bool, std::less<>>;

struct StepResult {
  enum class Status : std::uint8_t {
    Moved,      // a move of the strategy
    Recovered,  // the readings broke an assumption; the robot continues from a winning state that matches them
    Stopped,    // the readings broke an assumption and no winning state matches: the robot stays as it is
  };
  Status status = Status::Moved;
  std::uint64_t step = 0;        // 0 for start(), then 1, 2, …
  StateId state = 0;             // state of the current mission's game (on a reduced game: the shadow state)
  std::uint32_t goal = 0;        // the goal pursued from here (index into the current mission's goals)
  std::string_view region;       // the region the robot is in ("" when the mission has no map)
  // Robot propositions (not regions) now true. Valid until the next call of
  // a non-const member.
  std::span<const std::string_view> actions;
  bool resynthesized = false;    // a new strategy took over at this step
};
const char* to_string(StepResult::Status status);  // "moved", "recovered", "stopped"

// What snapshot() returns: consistent, from any thread.
struct ExecutorSnapshot {
  bool started = false;
  std::uint64_t step = 0;
  StateId state = 0;
  std::uint32_t goal = 0;
  std::uint64_t mission = 0;  // SolvedMission::id in force
  std::string_view region;
  StepResult::Status status = StepResult::Status::Moved;
  bool resynthesis_running = false;
};

// ---------------------------------------------------------------- the executor

class Executor {
 public:
  // Solves the mission as declared (its groups, its initial condition).
  // Throws gr1x::Error: Input for a mission the front end refuses, Usage for
  // an unknown engine, Resource past the memory budget.
  // Both constructors raise the process's pool of released big buffers
  // (keep_released_buffers, gr1x/large_array.hpp) to a quarter of the memory
  // budget: a re-solve's game two re-solves back then stays mapped for the
  // next game instead of being faulted fresh, at the cost of staying resident.
  explicit Executor(Mission mission, ExecutorOptions options = {}, ExecutorCallbacks callbacks = {});
  // A fixed GR(1) spec (slugsin): no groups, no open world.
  explicit Executor(Spec spec, ExecutorOptions options = {}, ExecutorCallbacks callbacks = {});
  // .spec (with its .regions) or .slugsin/.slugs, by extension.
  static std::unique_ptr<Executor> open(const std::string& path, ExecutorOptions options = {},
                                        ExecutorCallbacks callbacks = {});
  ~Executor();
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  void set_callbacks(ExecutorCallbacks callbacks);

  // Picks the initial state: a winning initial state with these sensor
  // values (unnamed sensors false) and, when given, in `region`; among
  // several, the one with the fewest actions on. Readings that break the
  // environment's initial condition are reported (assumption_violated) and a
  // winning state that matches is used if there is one. Throws gr1x::Error
  // (Input) when no winning state matches, (Usage) for an unknown region or
  // a second start().
  StepResult start(const SensorReadings& readings = {}, std::string_view region = {});

  // One step: the readings are the next sensor values; `arrivals` are
  // offered for the group additions to come (see Arrival). Throws
  // gr1x::Error (Usage) before start() and for a reading that names a robot
  // proposition.
  StepResult step(const SensorReadings& readings, std::span<const Arrival> arrivals = {});
  // The same with one value (0/1) per input of the current mission, in
  // inputs() order: no name lookups. Check StepResult::resynthesized: a
  // resynthesis may add inputs (in background mode a new mission that takes
  // over at the start of this step gets these values by name).
  StepResult step_values(std::span<const std::uint8_t> inputs);

  // Background mode: installs a finished resynthesis now if it can (calls
  // the callbacks); returns true when a new strategy took over.
  bool poll();
  // Waits until no resynthesis is running or waiting to run, installing
  // results as step() would. For tests and for a robot that can wait.
  void wait_idle();

  // ---- queries (control thread, or inside callbacks)
  bool started() const { return started_; }
  std::uint64_t step_count() const { return step_; }
  // The state of the current mission's game the executor is in: on a
  // reduced game the shadow state (same bundle key as the robot's state,
  // in W); valuation() is the robot's real state.
  StateId state() const { return state_; }
  // The robot's state: every variable of the current mission (packed like
  // GameGraph::valuation). On a full game, the valuation of state().
  Valuation valuation() const { return real_; }
  std::uint32_t goal() const { return goal_; }
  const GoalInfo& goal_info() const { return current_->goals[goal_]; }
  std::string_view region() const;
  // Value of a variable of the current mission in the current state;
  // throws gr1x::Error (Usage) for an unknown name.
  bool value(std::string_view name) const;
  const std::vector<std::string>& inputs() const { return current_->spec.inputs; }
  const std::vector<std::string>& outputs() const { return current_->spec.outputs; }
  // The mission in force (the strategy being run), shared: it stays valid
  // after a resynthesis replaces it.
  std::shared_ptr<const SolvedMission> mission() const { return current_; }
  // The loaded Structured English mission; null for a slugsin spec.
  const Mission* structured_mission() const { return mission_ ? &*mission_ : nullptr; }
  // Group contents with the changes not solved yet (== mission()->groups when none).
  const GroupContents& pending_groups() const { return pending_; }
  // The last move: the edge of the current game taken from `from` while
  // pursuing `goal_before` (valid when status was Moved; tests check it
  // against SystemRanks::move_class).
  struct LastMove {
    bool valid = false;
    StateId from = 0;
    EdgeId edge = 0;
    std::uint32_t goal_before = 0;
    std::uint64_t mission = 0;
  };
  const LastMove& last_move() const { return last_move_; }
  // Reduced game: steps whose answer y' was found by searching the outputs
  // outside the bundle key (no shadow successor's y' lifted). For tests.
  std::uint64_t shadow_searches() const { return shadow_searches_; }
  bool resynthesis_running() const;
  const ExecutorOptions& options() const { return options_; }
  // Whether next inputs (packed like a valuation) keep the environment's
  // safety from the robot's state (ρe): a step with them moves.
  bool readings_allowed(Valuation next_inputs) const;
  // Thread-safe.
  ExecutorSnapshot snapshot() const;

 private:
  struct Job;
  struct Outcome;

  Executor(std::optional<Mission> mission, std::optional<Spec> spec, ExecutorOptions options,
           ExecutorCallbacks callbacks);
  std::shared_ptr<SolvedMission> solve_initial(Spec spec, GroupContents groups);
  void install(std::shared_ptr<const SolvedMission> mission);
  std::string_view intern(const std::string& name);

  StepResult advance(Valuation next_inputs, bool switched);
  StepResult violation(Valuation next_inputs, bool switched);
  EdgeId choose_move(StateId s, std::uint32_t goal, ChoiceId c) const;
  struct ShadowMove {
    EdgeId edge;                      // of the shadow game
    std::vector<std::uint64_t>* real;  // the robot's next state (scratch_)
  };
  std::optional<ShadowMove> shadow_move(Valuation next_inputs);
  bool env_allows(Valuation next_inputs) const;
  // failed_label, when given, is set to the guarantee whose label failed
  // (kNoGoal: the key, ρs or an assumption's label failed).
  static constexpr std::size_t kNoGoal = ~std::size_t{0};
  bool lifts(EdgeId e, Valuation real_next, std::size_t* failed_label = nullptr) const;
  bool labels_lift(EdgeId e, Valuation real_next) const;
  mutable std::size_t last_failed_sys_ = 0;  // labels_lift()'s first guess
  mutable bool last_failed_env_ = false;     // labels_lift() failed on an assumption
  std::uint32_t real_goal_after(std::uint32_t goal) const;
  StepResult finish_step(StepResult::Status status, bool resynthesized);
  void open_world(Valuation before, Valuation after);
  void change_group(const GroupAction& action);
  bool resynthesis_due() const;
  bool request_resynthesis();  // true when a new strategy took over (blocking mode)
  bool take_outcome(bool wait);
  bool handle_outcome(Outcome outcome);
  std::map<std::string, bool> current_values() const;

  template <class F>
  bool guarded(const char* name, F&& f);
  void report_failure(const char* callback, const std::string& what);

  void worker_loop();
  Outcome run_job(Job job);

  // Immutable after construction.
  std::optional<Mission> mission_;
  ExecutorOptions options_;
  Semantics semantics_ = Semantics::Robotics;
  ExecutorCallbacks callbacks_;

  // Stable names (string_views handed out stay valid for the executor's life).
  std::deque<std::string> name_store_;
  std::map<std::string, std::string_view, std::less<>> names_;

  // The strategy in force and where the robot is.
  std::shared_ptr<const SolvedMission> current_;
  std::vector<std::string_view> var_names_;     // current mission's variables, interned
  std::map<std::string_view, VarId, std::less<>> var_index_;
  std::vector<VarId> region_vars_, action_vars_;
  std::vector<std::uint64_t> action_mask_;      // the action variables, as valuation words
  std::vector<std::pair<VarId, GroupAction>> group_action_vars_;
  std::optional<VarId> resynthesize_var_;
  std::vector<std::string_view> region_names_;  // by region var order
  bool started_ = false;
  StateId state_ = 0;
  std::vector<std::uint64_t> real_;  // the robot's state (== valuation of state_ on a full game)
  std::vector<std::uint64_t> scratch_, before_real_, best_real_;
  mutable std::vector<std::uint64_t> scratch_next_;
  mutable FormulaEvaluator eval_;  // ρe and ρs on real valuations (memo misses)
  // The current mission's goals compiled once (install()), for the label
  // check of every lift and the goal counter: goal_labels_sys_[j] is
  // spec.sys_liveness[j] (empty when the game's goals are not the spec's:
  // the one goal `true`), goal_labels_env_[i] spec.env_liveness[i] (same).
  std::vector<CompiledFormula> goal_labels_sys_, goal_labels_env_;
  // The variables of t' each guarantee reads (W words per goal): its primed
  // ones, and for a state goal (evaluated on t' alone) its unprimed ones.
  std::vector<std::uint64_t> goal_next_support_;
  // The inputs, and those that are not label-only (a kept choice's x' must
  // match the readings there first), as valuation words.
  std::vector<std::uint64_t> input_mask_, decided_input_mask_;
  // safety_holds(): ρe or ρs on a pair of valuations, memoised without the
  // label-only inputs, for the current mission (install() empties it).
  bool safety_holds(bool system, Valuation now, Valuation next) const;
  // Open addressing, keys of key_words words (now, next, ρs or ρe) in one
  // array: a lookup is a hash and a compare, no allocation.
  struct SafetyMemo {
    std::size_t key_words = 0, size = 0, mask = 0;
    std::vector<std::uint64_t> keys;  // slot × key_words
    std::vector<std::int8_t> values;  // per slot: -1 empty, else whether the formulas hold
    void reset(std::size_t words, std::size_t slots);
  };
  static constexpr std::size_t kSafetyMemoEntries = std::size_t{1} << 16;  // then it starts afresh
  mutable SafetyMemo safety_memo_;
  mutable std::vector<std::uint64_t> safety_key_;
  // A lift's candidate moves of one kept choice: (edge, class, sub-rank).
  struct MoveScratch {
    EdgeId edge;
    std::uint32_t cls, sub;
  };
  std::vector<MoveScratch> move_scratch_;
  // The shadow's candidate moves per (state, goal, kept choice): choose_
  // move()'s pick, then the other good moves by class and sub-rank (what
  // shadow_move() tries in order), as (order key, edge) runs in one pool.
  // Filled as the shadow meets them, per mission (install() empties it).
  struct MoveOrders {
    static constexpr std::uint32_t kUnknown = ~std::uint32_t{0};
    static constexpr std::size_t kMaxSlots = std::size_t{1} << 22;  // past this: not kept
    static constexpr std::size_t kMaxPool = std::size_t{1} << 24;   // then it starts afresh
    std::size_t goals = 0;
    std::vector<std::uint32_t> first_slot;  // per state: where its goals × choices slots begin, or kUnknown
    std::vector<std::pair<std::uint32_t, std::uint32_t>> slots;  // (offset in pool, count), or (kUnknown, 0)
    std::vector<std::pair<std::uint64_t, EdgeId>> pool;
    void reset(const GameGraph& game);
    // The slot of choice `local` (index within s's bundle) for `goal`, or
    // null when the table would grow too large.
    std::pair<std::uint32_t, std::uint32_t>* range(StateId s, std::uint32_t goal, std::uint32_t local);
    const GameGraph* game = nullptr;
  };
  MoveOrders move_orders_;
  std::uint32_t goal_after(std::uint32_t goal, EdgeId e) const;
  EdgeId pick_move(StateId s, ChoiceId c, std::span<const MoveScratch> moves) const;
  std::vector<std::pair<std::uint64_t, EdgeId>> edge_scratch_;
  std::vector<ChoiceId> choice_scratch_;
  std::uint32_t goal_ = 0;
  std::uint64_t step_ = 0;
  std::uint64_t shadow_searches_ = 0;
  StepResult::Status status_ = StepResult::Status::Moved;
  LastMove last_move_;
  std::vector<std::uint64_t> input_bits_;   // the step's inputs, packed; unnamed readings keep their value
  std::vector<std::string_view> actions_;   // scratch: StepResult::actions
  SensorReadings sensors_;                  // every sensor read so far

  // The open world.
  GroupContents pending_;
  std::vector<GroupChange> pending_changes_;
  std::map<std::string, bool> pending_values_;  // Arrival::values of the pending changes
  std::deque<Arrival> arrivals_;
  std::optional<GroupContents> last_attempt_;  // groups of the last resynthesis tried
  bool resynthesis_wanted_ = false;            // due but not started yet (background, busy worker)
  std::uint64_t next_job_id_ = 1;

  // The worker.
  mutable std::mutex worker_mutex_;
  std::condition_variable worker_wake_;
  std::unique_ptr<Job> job_;  // waiting to run
  std::unique_ptr<Outcome> outcome_;  // finished, not taken yet
  bool worker_busy_ = false;
  bool worker_stop_ = false;
  std::atomic<bool> cancel_{false};
  std::thread worker_;

  mutable std::mutex snapshot_mutex_;
  ExecutorSnapshot snapshot_;
};

}  // namespace gr1x
