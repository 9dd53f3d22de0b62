// The executor: construction, queries, start and step on SystemRanks, broken
// assumptions. The open world and the worker: executor_open_world.cpp.
// What is guaranteed, and on which thread: ../include/gr1x/executor.hpp.
#include "gr1x/executor.hpp"

#include <algorithm>
#include <bit>

#include "executor_internal.hpp"
#include "gr1x/error.hpp"
#include "gr1x/large_array.hpp"
#include "gr1x/slugsin.hpp"

namespace gr1x {

using detail::set_value;

namespace {

// The mutation check of the tests (docs): true skips the ⊑ label check of a
// lifted move, and tests/exec/executor_reduced_test.cpp must fail.
constexpr bool kSkipLabelCheckForMutationTest = false;

bool ends_with(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// A move's place in the order of SystemRanks::best_move (class, then the
// successor's rank), then fewer actions on, then no self-loop, then the
// seeded hash or the edge: smaller is better.
struct MoveKey {
  std::uint64_t k[5];
  bool operator<(const MoveKey& o) const { return std::lexicographical_compare(k, k + 5, o.k, o.k + 5); }
};

MoveKey move_key(const GameGraph& g, std::span<const std::uint64_t> action_mask, std::uint64_t seed, StateId s,
                 std::uint64_t cls, std::uint64_t sub, EdgeId e) {
  const StateId t = g.successors[e];
  std::uint64_t on = 0;
  const Valuation val = g.valuation(t);
  for (std::size_t w = 0; w < val.size(); ++w) on += static_cast<std::uint64_t>(std::popcount(val[w] & action_mask[w]));
  return {{cls, sub, on, t == s ? 1u : 0u, seed ? detail::mix64(seed ^ (std::uint64_t{e} << 1)) : e}};
}

}  // namespace

const char* to_string(StepResult::Status status) {
  switch (status) {
    case StepResult::Status::Moved: return "moved";
    case StepResult::Status::Recovered: return "recovered";
    case StepResult::Status::Stopped: return "stopped";
  }
  return "moved";
}

// ---------------------------------------------------------------- construction

Executor::Executor(Mission mission, ExecutorOptions options, ExecutorCallbacks callbacks)
    : Executor(std::optional<Mission>(std::move(mission)), std::nullopt, std::move(options), std::move(callbacks)) {}

Executor::Executor(Spec spec, ExecutorOptions options, ExecutorCallbacks callbacks)
    : Executor(std::nullopt, std::optional<Spec>(std::move(spec)), std::move(options), std::move(callbacks)) {}

Executor::Executor(std::optional<Mission> mission, std::optional<Spec> spec, ExecutorOptions options,
                   ExecutorCallbacks callbacks)
    : mission_(std::move(mission)), options_(std::move(options)), callbacks_(std::move(callbacks)) {
  semantics_ = options_.semantics.value_or(mission_ ? Semantics::Robotics : Semantics::Standard);
  engine_info(options_.engine);  // an unknown engine fails before any work
  // A re-solve releases the game two re-solves back (the previous one is
  // kept until the new one is complete) at about the size of the next:
  // kept mapped, its pages serve the next game instead of fresh ones
  // (large_array.hpp). Up to a quarter of the memory budget; raised only,
  // as the setting is the process's.
  const std::size_t pool = (options_.max_memory ? options_.max_memory : default_memory_budget()) / 4;
  if (const std::size_t before = keep_released_buffers(pool); before > pool) keep_released_buffers(before);
  GroupContents groups = mission_ ? mission_->initial_groups() : GroupContents{};
  Spec initial = mission_ ? translate(*mission_, groups) : std::move(*spec);
  install(solve_initial(std::move(initial), std::move(groups)));
  pending_ = current_->groups;
  worker_ = std::thread([this] { worker_loop(); });
}

std::unique_ptr<Executor> Executor::open(const std::string& path, ExecutorOptions options,
                                         ExecutorCallbacks callbacks) {
  if (ends_with(path, ".spec"))
    return std::make_unique<Executor>(load_mission(path), std::move(options), std::move(callbacks));
  if (ends_with(path, ".slugsin") || ends_with(path, ".slugs"))
    return std::make_unique<Executor>(read_slugsin_file(path), std::move(options), std::move(callbacks));
  throw Error(ErrorKind::Input, "cannot tell the format of '" + path + "': expected a .spec or .slugsin file");
}

Executor::~Executor() {
  {
    std::lock_guard lock(worker_mutex_);
    worker_stop_ = true;
    cancel_ = true;
  }
  worker_wake_.notify_all();
  if (worker_.joinable()) worker_.join();
}

void Executor::set_callbacks(ExecutorCallbacks callbacks) { callbacks_ = std::move(callbacks); }

std::shared_ptr<SolvedMission> Executor::solve_initial(Spec spec, GroupContents groups) {
  SolveRequest request;
  request.semantics = semantics_;
  request.engine = options_.engine;
  request.threads = options_.threads;
  request.max_memory = options_.max_memory;
  request.reduce_choices = options_.reduced_game;
  Resynthesis r = resolve(nullptr, spec, request, options_.resolve);
  auto m = std::make_shared<SolvedMission>();
  m->groups = std::move(groups);
  m->spec = std::move(spec);
  m->solved = std::move(r.result);
  m->goals = detail::goal_infos(m->spec, m->game());
  if (m->winning().any()) m->ranks = std::make_unique<SystemRanks>(m->game(), m->winning());
  m->choices = ChoiceIndex(m->game());
  return m;
}

std::string_view Executor::intern(const std::string& name) {
  auto it = names_.find(name);
  if (it != names_.end()) return it->second;
  const std::string& stored = name_store_.emplace_back(name);
  return names_.emplace(stored, std::string_view(stored)).first->second;
}

void Executor::install(std::shared_ptr<const SolvedMission> mission) {
  current_ = std::move(mission);
  const Spec& spec = current_->spec;
  const GameGraph& game = current_->game();
  var_names_.clear();
  var_index_.clear();
  region_vars_.clear();
  action_vars_.clear();
  region_names_.clear();
  group_action_vars_.clear();
  resynthesize_var_.reset();
  action_mask_.assign(game.words_per_state, 0);
  for (VarId v = 0; v < spec.num_vars(); ++v) {
    const std::string_view name = intern(spec.var_name(v));
    var_names_.push_back(name);
    var_index_.emplace(name, v);
    if (spec.is_input(v)) continue;
    if (mission_ && mission_->regions.find(spec.var_name(v)) >= 0) {
      region_vars_.push_back(v);
      region_names_.push_back(name);
      continue;
    }
    action_vars_.push_back(v);
    action_mask_[v / 64] |= std::uint64_t{1} << (v % 64);
    if (detail::lower(name) == "resynthesize") resynthesize_var_ = v;
  }
  if (mission_)
    for (const GroupAction& a : mission_->group_actions)
      if (const auto v = spec.find_var(a.output); v >= 0) group_action_vars_.push_back({static_cast<VarId>(v), a});
  // The goals as bit masks (or flat programs), once per mission: the label
  // check of a lift evaluates up to every goal on the real edge.
  goal_labels_sys_.clear();
  goal_labels_env_.clear();
  if (spec.sys_liveness.size() == game.sys_goals.size())
    for (FormulaId f : spec.sys_liveness) goal_labels_sys_.emplace_back(spec.formulas, f, game.words_per_state);
  if (spec.env_liveness.size() == game.env_goals.size())
    for (FormulaId f : spec.env_liveness) goal_labels_env_.emplace_back(spec.formulas, f, game.words_per_state);
  goal_next_support_.assign(goal_labels_sys_.size() * game.words_per_state, 0);
  for (std::size_t j = 0; j < goal_labels_sys_.size(); ++j) {
    // A state goal is evaluated on t' alone: its current variables are t''s too.
    const Support read = support(spec.formulas, spec.sys_liveness[j]);
    for (VarId v : read.next) goal_next_support_[j * game.words_per_state + v / 64] |= std::uint64_t{1} << (v % 64);
    if (game.sys_goals[j].kind == Goal::Kind::State)
      for (VarId v : read.current)
        goal_next_support_[j * game.words_per_state + v / 64] |= std::uint64_t{1} << (v % 64);
  }
  input_mask_.assign(game.words_per_state, 0);
  for (VarId v = 0; v < game.num_inputs; ++v) input_mask_[v / 64] |= std::uint64_t{1} << (v % 64);
  decided_input_mask_ = input_mask_;
  if (!game.label_only_inputs.empty())
    for (std::size_t w = 0; w < game.words_per_state; ++w) decided_input_mask_[w] &= ~game.label_only_inputs[w];
  safety_memo_.reset(2 * game.words_per_state + 1, 1024);
  move_orders_.reset(game);
  input_bits_.assign(game.words_per_state, 0);
  real_.resize(game.words_per_state, 0);
  actions_.reserve(action_vars_.size());
  std::lock_guard lock(snapshot_mutex_);
  snapshot_.mission = current_->id;
}

// ---------------------------------------------------------------- queries

std::string_view Executor::region() const {
  if (!started_) return {};
  for (std::size_t i = 0; i < region_vars_.size(); ++i)
    if (value_of(real_, region_vars_[i])) return region_names_[i];
  return {};
}

bool Executor::value(std::string_view name) const {
  const auto it = var_index_.find(name);
  if (it == var_index_.end())
    throw Error(ErrorKind::Usage, "the mission has no proposition '" + std::string(name) + "'");
  return started_ && value_of(real_, it->second);
}

bool Executor::resynthesis_running() const {
  std::lock_guard lock(worker_mutex_);
  return worker_busy_ || job_ || outcome_;
}

ExecutorSnapshot Executor::snapshot() const {
  ExecutorSnapshot s;
  {
    std::lock_guard lock(snapshot_mutex_);
    s = snapshot_;
  }
  s.resynthesis_running = resynthesis_running();
  return s;
}

// ---------------------------------------------------------------- callbacks

void Executor::report_failure(const char* callback, const std::string& what) {
  if (!callbacks_.callback_failed) return;
  try {
    callbacks_.callback_failed(CallbackFailure{callback, what, step_});
  } catch (...) {
  }
}

// ---------------------------------------------------------------- start and step

StepResult Executor::start(const SensorReadings& readings, std::string_view region) {
  if (started_) throw Error(ErrorKind::Usage, "the executor has started already");
  for (const auto& [name, v] : readings) {
    if (const auto it = var_index_.find(name); it != var_index_.end() && !current_->spec.is_input(it->second))
      throw Error(ErrorKind::Usage, "'" + name + "' is a robot proposition, not a sensor");
    sensors_[name] = v;
  }
  const SolvedMission& m = *current_;
  const GameGraph& g = m.game();
  std::optional<VarId> region_var;
  if (!region.empty()) {
    for (std::size_t i = 0; i < region_vars_.size(); ++i)
      if (region_names_[i] == region) region_var = region_vars_[i];
    if (!region_var) {
      std::string known;
      for (auto r : region_names_) known += (known.empty() ? "" : ", ") + std::string(r);
      throw Error(ErrorKind::Usage, "no region '" + std::string(region) + "' in the mission" +
                                        (known.empty() ? " (it has no map)" : " (regions: " + known + ")"));
    }
  }
  std::vector<std::uint64_t> x(g.words_per_state, 0);
  for (VarId v = 0; v < g.num_inputs; ++v) {
    const auto it = sensors_.find(var_names_[v]);
    if (it != sensors_.end() && it->second) x[v / 64] |= std::uint64_t{1} << (v % 64);
  }
  // On a reduced game the inputs a state leaves free stand for every value
  // (initial states: initial_free_inputs; any state: the label-only inputs,
  // which key no bundle): the robot's state takes the readings there.
  const std::vector<std::uint64_t> no_inputs(g.words_per_state, 0);
  const std::vector<std::uint64_t>& initial_free = g.initial_free_inputs.empty() ? no_inputs : g.initial_free_inputs;
  const std::vector<std::uint64_t>& label_only = g.label_only_inputs.empty() ? no_inputs : g.label_only_inputs;
  const std::vector<std::uint64_t>* free_inputs = &initial_free;
  auto matches = [&](StateId s) {
    for (VarId v = 0; v < g.num_inputs; ++v)
      if (g.value(s, v) != value_of(x, v) && !value_of(*free_inputs, v)) return false;
    return !region_var || g.value(s, *region_var);
  };
  auto actions_on = [&](StateId s) {
    std::size_t n = 0;
    const Valuation val = g.valuation(s);
    for (std::size_t w = 0; w < val.size(); ++w) n += static_cast<std::size_t>(std::popcount(val[w] & action_mask_[w]));
    return n;
  };
  auto pick = [&](auto&& candidates) -> std::optional<StateId> {
    std::optional<StateId> best;
    for (StateId s : candidates)
      if (m.winning().test(s) && matches(s) && (!best || actions_on(s) < actions_on(*best))) best = s;
    return best;
  };
  const std::string where = region_var ? " in " + std::string(region) : "";
  if (!m.ranks) throw Error(ErrorKind::Input, "no state of the mission is winning: it is unrealizable from everywhere");
  std::optional<StateId> s = pick(g.init_states);
  StepResult::Status status = StepResult::Status::Moved;
  if (!s) {
    AssumptionViolation violation;
    for (std::size_t i = 0; i < m.spec.env_init.size(); ++i)
      if (!evaluate(m.spec.formulas, m.spec.env_init[i], x, x))
        violation.broken.push_back({to_infix(m.spec, m.spec.env_init[i]),
                                    i < m.spec.env_init_origin.size() ? m.spec.env_init_origin[i] : Origin{}});
    if (violation.broken.empty())
      throw Error(ErrorKind::Input, "no winning initial state has these sensor values" + where +
                                        ": the mission cannot be won from there");
    std::vector<StateId> all(g.num_states());
    for (StateId t = 0; t < g.num_states(); ++t) all[t] = t;
    free_inputs = &label_only;
    s = pick(all);
    violation.recovered = s.has_value();
    violation.message = "the initial sensor values break the environment's initial condition (" +
                        violation.broken.front().formula + ")" +
                        (s ? "; starting from a winning state that matches them"
                           : "; no winning state matches them" + where);
    if (callbacks_.assumption_violated)
      guarded("assumption_violated", [&] { callbacks_.assumption_violated(violation); });
    if (!s) throw Error(ErrorKind::Input, "cannot start: " + violation.message);
    status = StepResult::Status::Recovered;
  }
  state_ = *s;
  goal_ = 0;
  step_ = 0;
  started_ = true;
  real_.assign(g.valuation(state_).begin(), g.valuation(state_).end());
  for (VarId v = 0; v < g.num_inputs; ++v) set_value(real_, v, value_of(x, v));
  std::copy(real_.begin(), real_.end(), input_bits_.begin());
  return finish_step(status, false);
}

StepResult Executor::step(const SensorReadings& readings, std::span<const Arrival> arrivals) {
  if (!started_) throw Error(ErrorKind::Usage, "step() before start()");
  const std::size_t ni = current_->spec.num_inputs();
  // readings, var_index_ and sensors_ are sorted by the same order (by
  // name): one merge walk, not two lookups per reading. A name not met
  // before goes into sensors_ at its place (the hint).
  auto var_it = var_index_.begin();
  auto sensor_it = sensors_.begin();
  for (const auto& [name, v] : readings) {
    while (var_it != var_index_.end() && var_it->first < name) ++var_it;
    if (var_it != var_index_.end() && var_it->first == name) {
      const VarId id = var_it->second;
      if (id >= ni) throw Error(ErrorKind::Usage, "'" + name + "' is a robot proposition, not a sensor");
      if (v) input_bits_[id / 64] |= std::uint64_t{1} << (id % 64);
      else input_bits_[id / 64] &= ~(std::uint64_t{1} << (id % 64));
    }
    while (sensor_it != sensors_.end() && sensor_it->first < name) ++sensor_it;
    if (sensor_it != sensors_.end() && sensor_it->first == name) sensor_it->second = v;
    else sensor_it = sensors_.emplace_hint(sensor_it, name, v);
  }
  arrivals_.insert(arrivals_.end(), arrivals.begin(), arrivals.end());
  // A new mission installed now continues from the current state; the
  // readings were given for the old inputs, so re-apply them after.
  if (options_.resynthesis == ResynthesisMode::Background && take_outcome(false)) {
    for (const auto& [name, v] : readings)
      if (const auto it = var_index_.find(name); it != var_index_.end() && it->second < current_->spec.num_inputs()) {
        const VarId var = it->second;
        if (v) input_bits_[var / 64] |= std::uint64_t{1} << (var % 64);
        else input_bits_[var / 64] &= ~(std::uint64_t{1} << (var % 64));
      }
    return advance(input_bits_, true);
  }
  return advance(input_bits_, false);
}

StepResult Executor::step_values(std::span<const std::uint8_t> inputs) {
  if (!started_) throw Error(ErrorKind::Usage, "step() before start()");
  if (inputs.size() != current_->spec.num_inputs())
    throw Error(ErrorKind::Usage, "step_values: " + std::to_string(inputs.size()) + " values for " +
                                      std::to_string(current_->spec.num_inputs()) + " inputs");
  if (options_.resynthesis == ResynthesisMode::Background) {
    // A new mission may take over first: its inputs differ, so the values
    // (given in the old order) go in by name.
    const auto before = current_;
    if (take_outcome(false)) {
      SensorReadings readings;
      for (VarId v = 0; v < inputs.size(); ++v) readings[before->spec.inputs[v]] = inputs[v] != 0;
      for (const auto& [name, value] : readings)
        if (const auto it = var_index_.find(name); it != var_index_.end() && it->second < current_->spec.num_inputs()) {
          const VarId var = it->second;
          if (value) input_bits_[var / 64] |= std::uint64_t{1} << (var % 64);
          else input_bits_[var / 64] &= ~(std::uint64_t{1} << (var % 64));
        }
      return advance(input_bits_, true);
    }
  }
  // Word by word, without a branch per value (random sensors mispredict).
  for (std::size_t first = 0; first < inputs.size(); first += 64) {
    const std::size_t n = std::min<std::size_t>(64, inputs.size() - first);
    std::uint64_t word = 0;
    for (std::size_t i = 0; i < n; ++i) word |= std::uint64_t{inputs[first + i] != 0} << i;
    const std::uint64_t keep = n == 64 ? 0 : ~std::uint64_t{0} << n;
    input_bits_[first / 64] = (input_bits_[first / 64] & keep) | word;
  }
  return advance(input_bits_, false);
}

// The best move by MoveKey. The later keys are computed only on a tie: on a
// big game each is a read of another array, and a cache miss.
EdgeId Executor::choose_move(StateId s, std::uint32_t goal, ChoiceId c) const {
  const SystemRanks& ranks = *current_->ranks;
  const GameGraph& g = current_->game();
  EdgeId best = 0;
  bool found = false;
  MoveKey best_key{};
  for (EdgeId e = g.choice_edges[c]; e < g.choice_edges[c + 1]; ++e) {
    const std::uint32_t cls = ranks.move_class(s, goal, e);
    if (cls == SystemRanks::kBadMove || (found && cls > best_key.k[0])) continue;
    const StateId t = g.successors[e];
    const std::uint32_t sub = cls == 0 ? ranks.rank(goal_after(goal, e), t) : cls == 1 ? ranks.rank(goal, t) : 0;
    if (found && cls == best_key.k[0] && sub > best_key.k[1]) continue;
    const MoveKey key = move_key(g, action_mask_, options_.seed, s, cls, sub, e);
    if (!found || key < best_key) {
      best_key = key;
      best = e;
      found = true;
    }
  }
  if (!found)
    throw Error(ErrorKind::Internal, "executor: no move of the strategy from state " + std::to_string(s) +
                                         " for goal " + std::to_string(goal) + " (the winning region is wrong)");
  return best;
}

// choose_move() over moves whose class and sub-rank are known (the good
// moves of choice c from s, in edge order): the same pick.
EdgeId Executor::pick_move(StateId s, ChoiceId c, std::span<const MoveScratch> moves) const {
  const GameGraph& g = current_->game();
  EdgeId best = 0;
  bool found = false;
  MoveKey best_key{};
  for (const MoveScratch& mv : moves) {
    if (found && (mv.cls > best_key.k[0] || (mv.cls == best_key.k[0] && mv.sub > best_key.k[1]))) continue;
    const MoveKey key = move_key(g, action_mask_, options_.seed, s, mv.cls, mv.sub, mv.edge);
    if (!found || key < best_key) {
      best_key = key;
      best = mv.edge;
      found = true;
    }
  }
  if (!found)
    throw Error(ErrorKind::Internal, "executor: no move of the strategy from state " + std::to_string(s) +
                                         " for goal " + std::to_string(goal_) + ", choice " + std::to_string(c) +
                                         " (the winning region is wrong)");
  return best;
}

bool Executor::readings_allowed(Valuation next_inputs) const {
  if (!started_) return false;
  if (!current_->game().reduces_choices) return current_->choices.find(state_, next_inputs).has_value();
  return env_allows(next_inputs);
}

bool Executor::env_allows(Valuation next_inputs) const {
  // The robot's valuation with the next inputs (ρe reads x, y and x').
  const std::size_t W = real_.size();
  scratch_next_.resize(W);
  for (std::size_t w = 0; w < W; ++w) {
    const std::uint64_t x = w < next_inputs.size() ? next_inputs[w] : 0;
    scratch_next_[w] = (real_[w] & ~input_mask_[w]) | (x & input_mask_[w]);
  }
  return safety_holds(false, real_, scratch_next_);
}

// ρe and ρs read no label-only input (that is what the word means), so
// their value on a pair of valuations is memoised on the pair without those
// inputs: however the letters come, a robot's steps meet few such pairs,
// and evaluating the mission's safety formulas was most of a step.
void Executor::SafetyMemo::reset(std::size_t words, std::size_t slots) {
  key_words = words;
  size = 0;
  mask = slots - 1;  // slots: a power of two
  keys.assign(slots * words, 0);
  values.assign(slots, -1);
}

void Executor::MoveOrders::reset(const GameGraph& g) {
  game = &g;
  goals = g.sys_goals.size();
  first_slot.assign(g.num_states() <= kMaxSlots ? g.num_states() : 0, kUnknown);
  slots.clear();
  pool.clear();
}

std::pair<std::uint32_t, std::uint32_t>* Executor::MoveOrders::range(StateId s, std::uint32_t goal,
                                                                      std::uint32_t local) {
  if (first_slot.empty()) return nullptr;
  const BundleId b = game->state_bundle[s];
  const std::size_t choices = game->bundle_choices[b + 1] - game->bundle_choices[b];
  if (goals * choices > kMaxSlots) return nullptr;
  auto forget = [&] {
    std::fill(first_slot.begin(), first_slot.end(), kUnknown);
    slots.clear();
    pool.clear();
  };
  for (;;) {
    if (first_slot[s] == kUnknown) {
      if (slots.size() + goals * choices > kMaxSlots) forget();
      first_slot[s] = static_cast<std::uint32_t>(slots.size());
      slots.resize(slots.size() + goals * choices, {kUnknown, 0});
    }
    auto* r = &slots[first_slot[s] + goal * choices + local];
    if (r->first != kUnknown || pool.size() <= kMaxPool) return r;
    forget();  // a new run past the pool's bound: start afresh
  }
}

bool Executor::safety_holds(bool system, Valuation now, Valuation next) const {
  const SolvedMission& m = *current_;
  const GameGraph& g = m.game();
  SafetyMemo& memo = safety_memo_;
  if (memo.size >= kSafetyMemoEntries) memo.reset(memo.key_words, memo.mask + 1);
  const std::size_t W = g.words_per_state;
  safety_key_.resize(2 * W + 1);
  std::uint64_t h = 0x9ae16a3b2f90404full ^ static_cast<std::uint64_t>(system);
  for (std::size_t w = 0; w < W; ++w) {
    const std::uint64_t keep = g.label_only_inputs.empty() ? ~std::uint64_t{0} : ~g.label_only_inputs[w];
    safety_key_[w] = now[w] & keep;
    safety_key_[W + w] = next[w] & keep;
    h = detail::mix64(h ^ safety_key_[w]);
    h = detail::mix64(h ^ safety_key_[W + w]);
  }
  safety_key_[2 * W] = system;
  const std::size_t K = memo.key_words;
  std::size_t slot = static_cast<std::size_t>(h) & memo.mask;
  for (;; slot = (slot + 1) & memo.mask) {
    if (memo.values[slot] < 0) break;
    const std::uint64_t* key = memo.keys.data() + slot * K;
    bool same = true;
    for (std::size_t w = 0; w < K && same; ++w) same = key[w] == safety_key_[w];
    if (same) return memo.values[slot] != 0;
  }
  const Spec& spec = m.spec;
  bool holds = true;
  eval_.start();
  for (FormulaId f : system ? spec.sys_safety : spec.env_safety)
    if (!eval_.value(spec.formulas, f, now, next)) {
      holds = false;
      break;
    }
  // At most half full: grow (and place every key again) before inserting.
  if (2 * (memo.size + 1) > memo.mask + 1) {
    SafetyMemo grown;
    grown.reset(K, 2 * (memo.mask + 1));
    for (std::size_t s = 0; s <= memo.mask; ++s) {
      if (memo.values[s] < 0) continue;
      const auto key = memo.keys.begin() + static_cast<std::ptrdiff_t>(s * K);
      std::uint64_t hk = 0x9ae16a3b2f90404full ^ key[K - 1];
      for (std::size_t w = 0; w < W; ++w) {
        hk = detail::mix64(hk ^ key[w]);
        hk = detail::mix64(hk ^ key[W + w]);
      }
      std::size_t t = static_cast<std::size_t>(hk) & grown.mask;
      while (grown.values[t] >= 0) t = (t + 1) & grown.mask;
      std::copy(key, key + static_cast<std::ptrdiff_t>(K), grown.keys.begin() + static_cast<std::ptrdiff_t>(t * K));
      grown.values[t] = memo.values[s];
    }
    grown.size = memo.size;
    memo = std::move(grown);
    slot = static_cast<std::size_t>(h) & memo.mask;
    while (memo.values[slot] >= 0) slot = (slot + 1) & memo.mask;
  }
  std::copy(safety_key_.begin(), safety_key_.end(), memo.keys.begin() + static_cast<std::ptrdiff_t>(slot * K));
  memo.values[slot] = holds;
  ++memo.size;
  return holds;
}

// Whether the robot may answer the shadow's edge e with `real_next`: the
// same bundle key as the shadow's successor, ρs from the robot's state, and
// labels at least as good for the system (enumerate_reduce.hpp: label(c, t)
// ⊑ label(real edge): every guarantee the shadow edge meets, the real one
// meets; every assumption the real edge meets, the shadow one meets).
bool Executor::lifts(EdgeId e, Valuation real_next, std::size_t* failed_label) const {
  const SolvedMission& m = *current_;
  const GameGraph& g = m.game();
  const Valuation t = g.valuation(g.successors[e]);
  for (std::size_t w = 0; w < g.words_per_state; ++w)
    if ((t[w] ^ real_next[w]) & g.bundle_variables[w]) return false;
  // The labels first (a few word operations per goal), then ρs (a memo lookup).
  if (!kSkipLabelCheckForMutationTest && !labels_lift(e, real_next)) {
    if (failed_label) *failed_label = last_failed_env_ ? kNoGoal : last_failed_sys_;
    return false;
  }
  return safety_holds(true, real_, real_next);
}

// label(c, t) ⊑ label(v → t') on the compiled goals. Only the labels the
// order can fail on are evaluated: a guarantee the shadow edge meets, an
// assumption it does not meet. Edge goals read (v, t'), state goals t' alone.
// The guarantee that failed last is tried first: within a step the moves
// tried one after the other mostly fail on the same one (a letter the robot
// carries and the shadow's move does not), and the order of a conjunction
// does not change its value.
bool Executor::labels_lift(EdgeId e, Valuation real_next) const {
  const GameGraph& g = current_->game();
  auto sys_fails = [&](std::size_t j) {
    const Goal& goal = g.sys_goals[j];
    return g.goal_holds(goal, e) &&
           !goal_labels_sys_[j](goal.kind == Goal::Kind::Edge ? Valuation(real_) : real_next, real_next);
  };
  last_failed_env_ = false;
  if (last_failed_sys_ < goal_labels_sys_.size() && sys_fails(last_failed_sys_)) return false;
  for (std::size_t j = 0; j < goal_labels_sys_.size(); ++j)
    if (j != last_failed_sys_ && sys_fails(j)) {
      last_failed_sys_ = j;
      return false;
    }
  last_failed_env_ = true;
  for (std::size_t i = 0; i < goal_labels_env_.size(); ++i) {
    const Goal& goal = g.env_goals[i];
    if (g.goal_holds(goal, e)) continue;
    if (goal_labels_env_[i](goal.kind == Goal::Kind::Edge ? Valuation(real_) : real_next, real_next)) return false;
  }
  return true;
}

// SystemRanks::goal_after, without a division per goal: the goal counter
// past the goals edge e meets.
std::uint32_t Executor::goal_after(std::uint32_t goal, EdgeId e) const {
  const GameGraph& g = current_->game();
  const auto n = static_cast<std::uint32_t>(g.sys_goals.size());
  std::uint32_t k = goal;
  do {
    if (!g.goal_holds(g.sys_goals[k], e)) break;
    k = k + 1 == n ? 0 : k + 1;
  } while (k != goal);
  return k;
}

// The goal counter past the goals the robot's own step (before_real_ →
// real_) meets. goal_after() skips those the shadow's edge meets; the real
// edge meets at least those (the lift's label order) and often more: a
// letter the shadow carries (its kept choice has every letter) but the
// robot does not is a goal the robot meets anywhere. Moving the counter on
// is sound at any step that meets the goal: the strategy wins from every
// state of W for every counter value, so the counter moves on infinitely
// often (each time past a goal the real play meets) or, from some step on,
// the shadow stays on one goal and follows its ranks, and then an
// assumption fails from then on in the shadow, hence in the real play (an
// assumption the real edge meets, the shadow's meets too).
std::uint32_t Executor::real_goal_after(std::uint32_t goal) const {
  const GameGraph& g = current_->game();
  if (goal_labels_sys_.empty()) return goal;  // the one goal `true`
  const auto n = static_cast<std::uint32_t>(g.sys_goals.size());
  std::uint32_t k = goal;
  for (std::uint32_t tried = 0; tried < n; ++tried) {
    const bool state_goal = g.sys_goals[k].kind == Goal::Kind::State;
    const Valuation from = state_goal ? Valuation(real_) : Valuation(before_real_);
    if (!goal_labels_sys_[k](from, real_)) break;
    k = k + 1 == n ? 0 : k + 1;
  }
  return k;
}

// The shadow play (enumerate_reduce.hpp; the top of executor.hpp): a kept
// choice c of the shadow's bundle, a move t of the strategy for c, and the
// robot's answer (x', y') with y' from t (or, failing that, any y' with t's
// key). Kept choices whose inputs are x' outside the label-only inputs come
// first, and the strategy's preferred move of each first.
std::optional<Executor::ShadowMove> Executor::shadow_move(Valuation next_inputs) {
  const SolvedMission& m = *current_;
  const GameGraph& g = m.game();
  const SystemRanks& ranks = *m.ranks;
  const Spec& spec = m.spec;
  const BundleId b = g.state_bundle[state_];
  const std::size_t W = g.words_per_state;
  auto same_decided_inputs = [&](ChoiceId c) {
    const Valuation t = g.valuation(g.successors[g.choice_edges[c]]);
    for (std::size_t w = 0; w < W; ++w)
      if ((t[w] ^ next_inputs[w]) & decided_input_mask_[w]) return false;
    return true;
  };
  choice_scratch_.clear();
  for (int pass = 0; pass < 2; ++pass)
    for (ChoiceId c = g.bundle_choices[b]; c < g.bundle_choices[b + 1]; ++c)
      if (g.choice_edges[c] != g.choice_edges[c + 1] && same_decided_inputs(c) == (pass == 0))
        choice_scratch_.push_back(c);
  auto answer = [&](EdgeId e) {
    // x' with the outputs of the shadow's successor.
    const Valuation t = g.valuation(g.successors[e]);
    scratch_.resize(W);
    for (std::size_t w = 0; w < W; ++w) scratch_[w] = (t[w] & ~input_mask_[w]) | (next_inputs[w] & input_mask_[w]);
  };
  // The strategy's moves of c: choose_move()'s pick first, then the other
  // good moves by (class, sub-rank). One pass computes each edge's class
  // and sub-rank; the pick is choose_move()'s order over them. They depend
  // on (state, goal, c) alone: kept per mission (move_orders_).
  auto good_edges = [&](ChoiceId c) -> std::span<const std::pair<std::uint64_t, EdgeId>> {
    const std::uint32_t local = c - g.bundle_choices[b];
    std::pair<std::uint32_t, std::uint32_t>* range = move_orders_.range(state_, goal_, local);
    if (range && range->first != MoveOrders::kUnknown)
      return {move_orders_.pool.data() + range->first, range->second};
    move_scratch_.clear();
    for (EdgeId e = g.choice_edges[c]; e < g.choice_edges[c + 1]; ++e) {
      const std::uint32_t cls = ranks.move_class(state_, goal_, e);
      if (cls == SystemRanks::kBadMove) continue;
      const StateId t = g.successors[e];
      const std::uint32_t sub = cls == 0 ? ranks.rank(goal_after(goal_, e), t) : cls == 1 ? ranks.rank(goal_, t) : 0;
      move_scratch_.push_back({e, cls, sub});
    }
    const EdgeId first = pick_move(state_, c, move_scratch_);
    edge_scratch_.clear();
    edge_scratch_.push_back({0, first});
    for (const MoveScratch& mv : move_scratch_)
      if (mv.edge != first) edge_scratch_.push_back({(std::uint64_t{mv.cls} + 1) << 32 | mv.sub, mv.edge});
    std::sort(edge_scratch_.begin() + 1, edge_scratch_.end());
    if (!range) return edge_scratch_;
    *range = {static_cast<std::uint32_t>(move_orders_.pool.size()), static_cast<std::uint32_t>(edge_scratch_.size())};
    move_orders_.pool.insert(move_orders_.pool.end(), edge_scratch_.begin(), edge_scratch_.end());
    return {move_orders_.pool.data() + range->first, range->second};
  };
  // Among the lifts, the strategy's order (class, then rank: the first
  // entries of good_edges()), then fewer robot actions on, as on the full
  // game: an action the mission does not force goes back to false (an `add
  // to group` action must not rise because the shadow's choice had the
  // sensor that raises it). Each move is tried with y'(t) and with y'(t)'s
  // actions outside the bundle key off.
  std::optional<ShadowMove> best;
  std::uint64_t best_score = ~std::uint64_t{0};
  auto actions_on = [&](const std::vector<std::uint64_t>& v) {
    std::uint64_t on = 0;
    for (std::size_t w = 0; w < v.size(); ++w) on += static_cast<std::uint64_t>(std::popcount(v[w] & action_mask_[w]));
    return on;
  };
  for (ChoiceId c : choice_scratch_) {
    const auto moves = good_edges(c);
    for (std::size_t i = 0; i < moves.size(); ++i) {
      const auto [order, e] = moves[i];
      // The strategy's best move of c first (order 0), then by class and rank.
      const std::uint64_t rank_part = i == 0 ? 0 : (order >> 32) << 20 | std::min<std::uint64_t>(order & 0xffffffffu, 0xfffff);
      if (best && (rank_part << 12) > best_score) break;
      // The guarantee variant 0's labels failed on (none: kNoGoal): when it
      // reads none of the actions variant 1 turns off, variant 1 fails on it too.
      std::size_t failed_on = kNoGoal;
      for (int variant = 0; variant < 2; ++variant) {
        answer(e);
        if (variant == 1) {
          bool changed = false, same_failure = failed_on != kNoGoal;
          for (std::size_t w = 0; w < scratch_.size(); ++w) {
            const std::uint64_t off = scratch_[w] & action_mask_[w] & ~g.bundle_variables[w];
            changed = changed || off;
            if (same_failure) same_failure = (off & goal_next_support_[failed_on * W + w]) == 0;
            scratch_[w] &= ~off;
          }
          if (!changed || same_failure) break;
        }
        const std::uint64_t score = rank_part << 12 | std::min<std::uint64_t>(actions_on(scratch_), 0xfff);
        if (best && score >= best_score) continue;
        if (!lifts(e, scratch_, &failed_on)) continue;
        best_score = score;
        best_real_.swap(scratch_);
        best = ShadowMove{e, &best_real_};
      }
      // The strategy's best move of a choice, lifted with as few actions as
      // it allows: the other moves could only switch fewer actions that key
      // bundles, at a worse rank. Stop here (a step is then one or two lifts).
      if (best && i == 0 && best->edge == e) break;
    }
    if (best && best_score >> 12 == 0) break;
  }
  if (best) {
    scratch_.swap(best_real_);
    best->real = &scratch_;
    return best;
  }
  // No y' of a shadow successor fits (a dropped choice's answers can differ
  // from every kept one's): search the outputs outside the bundle key.
  std::vector<VarId> free_outputs;
  for (VarId v = static_cast<VarId>(g.num_inputs); v < spec.num_vars(); ++v)
    if (!value_of(g.bundle_variables, v)) free_outputs.push_back(v);
  if (free_outputs.size() <= 16)
    for (ChoiceId c : choice_scratch_) {
      for (const auto& [key, e] : good_edges(c)) {
        answer(e);
        for (std::uint32_t bits = 0; bits < (std::uint32_t{1} << free_outputs.size()); ++bits) {
          for (std::size_t i = 0; i < free_outputs.size(); ++i) set_value(scratch_, free_outputs[i], (bits >> i) & 1u);
          if (lifts(e, scratch_)) {
            ++shadow_searches_;
            return ShadowMove{e, &scratch_};
          }
        }
      }
    }
  return std::nullopt;
}

StepResult Executor::advance(Valuation next_inputs, bool switched) {
  ++step_;
  const SolvedMission& m = *current_;
  const GameGraph& g = m.game();
  EdgeId e = 0;
  if (!g.reduces_choices) {
    const std::optional<ChoiceId> c = m.ranks ? m.choices.find(state_, next_inputs) : std::nullopt;
    if (!c) return violation(next_inputs, switched);
    e = choose_move(state_, goal_, *c);
    const Valuation t = g.valuation(g.successors[e]);
    scratch_.assign(t.begin(), t.end());
  } else {
    if (!m.ranks || !env_allows(next_inputs)) return violation(next_inputs, switched);
    const std::optional<ShadowMove> move = shadow_move(next_inputs);
    // By the dominance proof some kept choice and move of the strategy
    // lift whenever ρe holds: if none does, the reduction or this search is
    // wrong. The robot does not move.
    if (!move)
      throw Error(ErrorKind::Internal,
                  "executor: no move of the reduced game's strategy lifts to the sensor readings of step " +
                      std::to_string(step_) + " from shadow state " + std::to_string(state_) + " (goal " +
                      std::to_string(goal_) + "): the choice reduction is unsound here; run with the full game");
    e = move->edge;
  }
  before_real_.swap(real_);
  real_.swap(scratch_);
  last_move_ = {true, state_, e, goal_, m.id};
  goal_ = goal_after(goal_, e);
  if (g.reduces_choices) goal_ = real_goal_after(goal_);
  state_ = g.successors[e];
  status_ = StepResult::Status::Moved;
  if (mission_ && !group_action_vars_.empty()) {
    open_world(before_real_, real_);
    if (resynthesis_due()) switched = request_resynthesis() || switched;
  }
  return finish_step(StepResult::Status::Moved, switched);
}

StepResult Executor::violation(Valuation next_inputs, bool switched) {
  const SolvedMission& m = *current_;
  const GameGraph& g = m.game();
  // The readings with the robot as it is: the inputs of the step, the outputs of now.
  std::vector<std::uint64_t> target(real_.begin(), real_.end());
  for (VarId v = 0; v < g.num_inputs; ++v) {
    if (value_of(next_inputs, v)) target[v / 64] |= std::uint64_t{1} << (v % 64);
    else target[v / 64] &= ~(std::uint64_t{1} << (v % 64));
  }
  AssumptionViolation report;
  report.step = step_;
  const Valuation now = real_;
  for (std::size_t i = 0; i < m.spec.env_safety.size(); ++i)
    if (!evaluate(m.spec.formulas, m.spec.env_safety[i], now, target))
      report.broken.push_back({to_infix(m.spec, m.spec.env_safety[i]),
                               i < m.spec.env_safety_origin.size() ? m.spec.env_safety_origin[i] : Origin{}});
  std::optional<StateId> t = m.states().find(target);
  report.recovered = t && m.winning().test(*t);
  std::string what = report.broken.empty() ? std::string("the sensor readings are not allowed from the current state")
                                           : "the sensor readings break the assumption " + report.broken[0].formula;
  if (!report.broken.empty() && !report.broken[0].origin.text.empty())
    what += " (" + (report.broken[0].origin.where.str().empty() ? "" : report.broken[0].origin.where.str() + ": ") +
            "\"" + report.broken[0].origin.text + "\")";
  if (report.broken.size() > 1) what += " and " + std::to_string(report.broken.size() - 1) + " more";
  const std::string here = region().empty() ? "" : " in " + std::string(region());
  if (report.recovered) {
    report.message = "step " + std::to_string(step_) + ": " + what +
                     "; recovered: the robot continues from the winning state with these readings" + here;
    state_ = *t;  // on a reduced game: a shadow state with the readings' key
    real_ = target;
    status_ = StepResult::Status::Recovered;
  } else {
    report.message = "step " + std::to_string(step_) + ": " + what +
                     "; stopped: no winning state has these readings with the robot as it is; it stays" + here +
                     " and waits for readings the assumptions allow";
    status_ = StepResult::Status::Stopped;
  }
  // Continue from the same inputs as the state the robot is in.
  std::copy(real_.begin(), real_.end(), input_bits_.begin());
  last_move_.valid = false;
  if (callbacks_.assumption_violated) guarded("assumption_violated", [&] { callbacks_.assumption_violated(report); });
  return finish_step(status_, switched);
}

StepResult Executor::finish_step(StepResult::Status status, bool resynthesized) {
  actions_.clear();
  for (VarId v : action_vars_)
    if (value_of(real_, v)) actions_.push_back(var_names_[v]);
  StepResult r;
  r.status = status;
  r.step = step_;
  r.state = state_;
  r.goal = goal_;
  r.region = region();
  r.actions = actions_;
  r.resynthesized = resynthesized;
  std::lock_guard lock(snapshot_mutex_);
  snapshot_.started = true;
  snapshot_.step = step_;
  snapshot_.state = state_;
  snapshot_.goal = goal_;
  snapshot_.mission = current_->id;
  snapshot_.region = r.region;
  snapshot_.status = status;
  return r;
}

}  // namespace gr1x
