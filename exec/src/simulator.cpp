// The simulation loop of `gr1x run`: events or random sensors → Executor,
// letters picked up and delivered, and the JSON Lines trace.
#include <algorithm>
#include <chrono>
#include <thread>
#include <deque>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "gr1x/error.hpp"
#include "gr1x/simulator.hpp"

namespace gr1x {

namespace {

const GroupAction* add_action_of(const Mission& mission, const std::string& group) {
  for (const auto& a : mission.group_actions)
    if (a.add && a.group == group) return &a;
  return nullptr;
}

}  // namespace

Simulation::Simulation(Executor& executor, const EventScript* script, SimulationOptions options)
    : executor_(executor), script_(script), options_(options), rng_(options.seed) {
  if (const Mission* m = executor.structured_mission()) triggers_ = group_triggers(*m);
  if (options.steps) steps_ = options.steps;
  else if (script && script->steps) steps_ = *script->steps;
  else if (script) steps_ = (script->entries.empty() ? 0 : script->entries.back().step) + 40;
  else steps_ = 100;
}

std::string Simulation::trigger_for(const std::string& via) const {
  if (!via.empty()) return via;
  return triggers_.empty() ? std::string() : triggers_.front().first;
}

StepRecord Simulation::record(const StepResult& r, std::vector<std::string> notes) const {
  StepRecord rec;
  rec.status = r.status;
  rec.step = r.step;
  rec.region = std::string(r.region);
  const auto mission = executor_.mission();
  for (const std::string& name : mission->spec.inputs) rec.sensors.push_back({name, executor_.value(name)});
  for (std::string_view a : r.actions) rec.actions.emplace_back(a);
  rec.goal = executor_.goal_info();
  rec.resynthesized = r.resynthesized;
  rec.notes = std::move(notes);
  return rec;
}

void Simulation::random_readings(SensorReadings& readings) {
  const auto mission = executor_.mission();
  const GameGraph& g = mission->game();
  const std::set<std::string> triggers = [&] {
    std::set<std::string> s;
    for (const auto& t : triggers_) s.insert(t.first);
    return s;
  }();
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<std::uint64_t> x(g.words_per_state, 0);
  auto pack = [&](const SensorReadings& r) {
    std::fill(x.begin(), x.end(), 0);
    for (VarId v = 0; v < g.num_inputs; ++v) {
      const auto it = r.find(mission->spec.inputs[v]);
      if (it != r.end() && it->second) x[v / 64] |= std::uint64_t{1} << (v % 64);
    }
  };
  // Each sensor not set by the events flips now and then (a group's trigger
  // rises rarely: every rise grows the mission), until the environment's
  // assumptions allow the reading.
  for (int attempt = 0; attempt < 64; ++attempt) {
    SensorReadings candidate = readings;
    for (const std::string& name : mission->spec.inputs) {
      if (readings.count(name)) continue;
      const bool now = executor_.value(name);
      const double flip = triggers.count(name) ? (now ? 0.5 : 1.0 / 32) : 1.0 / 8;
      candidate[name] = unit(rng_) < flip ? !now : now;
    }
    pack(candidate);
    if (executor_.readings_allowed(x)) {
      readings = std::move(candidate);
      return;
    }
  }
  // A uniformly random reading the assumptions allow.
  const BundleId b = g.state_bundle[executor_.state()];
  std::vector<ChoiceId> allowed;
  for (ChoiceId c = g.bundle_choices[b]; c < g.bundle_choices[b + 1]; ++c)
    if (g.choice_edges[c] != g.choice_edges[c + 1]) allowed.push_back(c);
  if (allowed.empty()) return;
  const ChoiceId c = allowed[std::uniform_int_distribution<std::size_t>(0, allowed.size() - 1)(rng_)];
  const Valuation v = g.valuation(g.successors[g.choice_edges[c]]);
  for (VarId i = 0; i < g.num_inputs; ++i) readings[mission->spec.inputs[i]] = value_of(v, i);
}

std::uint64_t Simulation::run() {
  ExecutorCallbacks callbacks;
  callbacks.resynthesis_started = [this](const ResynthesisStart& s) {
    if (observer_.resynthesis_started) observer_.resynthesis_started(s);
  };
  callbacks.resynthesis_finished = [this](const ResynthesisReport& r) {
    reports_.push_back(r);
    if (observer_.resynthesis) observer_.resynthesis(r);
  };
  callbacks.assumption_violated = [this](const AssumptionViolation& v) {
    pending_notes_.push_back(v.message);
    if (observer_.violation) observer_.violation(v);
  };
  callbacks.callback_failed = [this](const CallbackFailure& f) {
    pending_notes_.push_back("callback " + f.callback + " failed: " + f.what);
    if (observer_.callback_failed) observer_.callback_failed(f);
  };
  executor_.set_callbacks(callbacks);
  const Mission* mission = executor_.structured_mission();
  auto take_notes = [&] { return std::exchange(pending_notes_, {}); };
  auto emit = [&](const StepResult& r) {
    records_.push_back(record(r, take_notes()));
    if (observer_.step) observer_.step(records_.back());
  };

  std::size_t next = 0;
  auto entries_at = [&](std::uint64_t t, auto&& f) {
    while (script_ && next < script_->entries.size() && script_->entries[next].step <= t) f(script_->entries[next++]);
  };
  SensorReadings sticky;  // values set by the events so far
  std::deque<const EventScript::Entry*> waiting;
  entries_at(0, [&](const EventScript::Entry& e) {
    for (const auto& [n, v] : e.values) sticky[n] = v;
  });
  emit(executor_.start(sticky, script_ ? script_->start_region : std::string()));

  std::map<std::string, std::size_t> carried;  // letter name → index in letters_
  std::set<std::string> raised;                // trigger sensors raised on the previous step
  std::set<const EventScript::Entry*> told_waiting;
  const auto started = std::chrono::steady_clock::now();
  std::uint64_t t = 1;
  for (; t <= steps_; ++t) {
    if (options_.step_seconds > 0)
      std::this_thread::sleep_until(started + std::chrono::duration<double>(options_.step_seconds * static_cast<double>(t)));
    SensorReadings readings;
    std::set<std::string> set_now;
    entries_at(t, [&](const EventScript::Entry& e) {
      if (e.kind == EventScript::Entry::Kind::Letter) {
        waiting.push_back(&e);
        return;
      }
      for (const auto& [n, v] : e.values) {
        sticky[n] = v;
        readings[n] = v;
        set_now.insert(n);
      }
    });
    // A trigger raised for a letter goes back to its usual value.
    for (const auto& s : raised)
      if (!set_now.count(s)) readings[s] = sticky.count(s) ? sticky[s] : false;
    raised.clear();
    // Deliveries: the robot was in the office with a letter the mission knows.
    const auto mission_now = executor_.mission();
    for (auto it = carried.begin(); it != carried.end();) {
      Letter& l = letters_[it->second];
      const bool known = mission_now->spec.find_var(l.name) >= 0;
      if (options_.auto_deliver && known && !l.office.empty() && executor_.region() == l.office &&
          !set_now.count(l.name)) {
        l.delivered = t - 1;
        l.delivered_in = l.office;
        readings[l.name] = false;
        pending_notes_.push_back("delivered " + l.name + "'s letter to " + l.office + " (step " + std::to_string(t - 1) + ")");
        it = carried.erase(it);
      } else {
        ++it;
      }
    }
    if (!script_) random_readings(readings);
    // Letters: each raises its trigger for one step; a trigger that is still
    // up (or whose add action has not fallen yet) makes the letter wait.
    std::vector<Arrival> arrivals;
    for (auto it = waiting.begin(); it != waiting.end();) {
      const EventScript::Entry& e = **it;
      const std::string sensor = trigger_for(e.via);
      std::string group;
      for (const auto& [s, g] : triggers_)
        if (s == sensor) group = g;
      if (sensor.empty() || mission_now->spec.find_var(sensor) < 0) {
        pending_notes_.push_back("letter for " + e.member + " ignored: " +
                                 (sensor.empty() ? std::string("no sensor of the mission adds to a group")
                                                 : "the mission has no sensor '" + sensor + "'"));
        it = waiting.erase(it);
        continue;
      }
      if (const auto v = mission_now->spec.find_var(e.member); v >= 0 && !mission_now->spec.is_input(static_cast<VarId>(v))) {
        pending_notes_.push_back("letter for " + e.member + " ignored: '" + e.member + "' names a robot proposition");
        it = waiting.erase(it);
        continue;
      }
      const GroupAction* add = mission && !group.empty() ? add_action_of(*mission, group) : nullptr;
      const bool action_up = add && mission_now->spec.find_var(add->output) >= 0 && executor_.value(add->output);
      const bool busy = executor_.value(sensor) || (readings.count(sensor) && readings[sensor]) || action_up;
      if (busy) {
        if (told_waiting.insert(&e).second)
          pending_notes_.push_back("letter for " + e.member + " waits: " + sensor + " must fall first");
        ++it;
        continue;
      }
      readings[sensor] = true;
      readings[e.member] = true;
      raised.insert(sensor);
      Arrival a;
      a.group = group;
      a.member = e.member;
      if (!e.office.empty()) a.partners.push_back({"", e.office});
      a.values.push_back({e.member, true});
      arrivals.push_back(std::move(a));
      Letter l;
      l.name = e.member;
      l.group = group;
      l.office = e.office;
      l.arrived = t;
      l.picked_up_in = std::string(executor_.region());
      if (auto c = carried.find(l.name); c != carried.end()) {
        pending_notes_.push_back("another letter for " + l.name + " arrives (" + l.name + " is carried already)");
      } else {
        carried[l.name] = letters_.size();
        letters_.push_back(l);
        pending_notes_.push_back("a letter for " + l.name + (l.office.empty() ? "" : " (office " + l.office + ")") +
                                 " arrives: " + sensor + " rises");
      }
      it = waiting.erase(it);
    }
    emit(executor_.step(readings, arrivals));
  }
  executor_.wait_idle();
  return t - 1;
}

MapDrawing Simulation::drawing() const {
  MapDrawing d;
  for (const StepRecord& r : records_) d.path.push_back(r.region);
  d.letters = letters_;
  if (const Mission* m = executor_.structured_mission()) {
    for (const auto& g : m->groups) d.group_order.push_back(g.name);
    d.title = m->name;
  }
  d.groups = executor_.mission()->groups;
  return d;
}

// ---------------------------------------------------------------- trace

namespace {

nlohmann::ordered_json goal_json(const GoalInfo& g) {
  nlohmann::ordered_json j = {{"index", g.index}, {"formula", g.formula}, {"sentence", g.origin.text}};
  if (!g.origin.where.str().empty()) j["where"] = g.origin.where.str();
  return j;
}

}  // namespace

std::string trace_line(const StepRecord& r) {
  nlohmann::ordered_json sensors = nlohmann::ordered_json::object();
  for (const auto& [n, v] : r.sensors) sensors[n] = v;
  nlohmann::ordered_json j = {{"type", "step"},
                      {"step", r.step},
                      {"status", to_string(r.status)},
                      {"region", r.region},
                      {"sensors", sensors},
                      {"actions", r.actions},
                      {"goal", goal_json(r.goal)}};
  if (r.resynthesized) j["resynthesized"] = true;
  if (!r.notes.empty()) j["notes"] = r.notes;
  return j.dump();
}

std::string trace_line(const ResynthesisReport& r) {
  nlohmann::ordered_json added = nlohmann::ordered_json::array(), removed = nlohmann::ordered_json::array();
  for (const auto& c : r.changes) {
    nlohmann::ordered_json x = {{"group", c.group}, {"member", c.member}};
    if (!c.partner_of.empty()) x["partner_of"] = c.partner_of;
    (c.added ? added : removed).push_back(x);
  }
  auto goals = [](const std::vector<GoalInfo>& gs) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (const auto& g : gs) a.push_back(goal_json(g));
    return a;
  };
  nlohmann::ordered_json changed = nlohmann::ordered_json::array();
  for (const auto& c : r.goals_changed)
    changed.push_back({{"before", c.before.formula}, {"after", c.after.formula}, {"sentence", c.after.origin.text}});
  nlohmann::ordered_json j = {{"type", "resynthesis"},
                      {"id", r.id},
                      {"step", r.step},
                      {"added", added},
                      {"removed", removed},
                      {"goals_gained", goals(r.goals_gained)},
                      {"goals_changed", changed},
                      {"goals_lost", goals(r.goals_lost)},
                      {"states", r.states},
                      {"game", r.reduced_game ? "reduced" : "full"},
                      {"edges", r.edges},
                      {"winning", r.winning},
                      {"seconds",
                       {{"translate", r.seconds.translate},
                        {"enumerate", r.seconds.enumerate},
                        {"solve", r.seconds.solve},
                        {"ranks", r.seconds.ranks},
                        {"total", r.seconds.total}}},
                      {"realizable", r.realizable},
                      {"applied", r.applied},
                      {"resolve", to_string(r.resolve_stats.path)}};
  if (!r.resolve_stats.fallback.empty()) j["resolve_fallback"] = r.resolve_stats.fallback;
  if (r.resolve_stats.path == ResolvePath::Local || r.resolve_stats.path == ResolvePath::LocalProduct)
    j["resolve_warm_start"] = r.resolve_stats.warm_start;
  if (r.applied) j["applied_at"] = r.applied_at;
  if (!r.realizable && r.error.empty()) {
    j["unmet_goals"] = goals(r.unmet_goals);
    j["safety_unkeepable"] = r.safety_unkeepable;
  }
  if (!r.error.empty()) j["error"] = r.error;
  j["message"] = r.message;
  return j.dump();
}

std::string trace_line(const AssumptionViolation& v) {
  nlohmann::ordered_json broken = nlohmann::ordered_json::array();
  for (const auto& b : v.broken) {
    nlohmann::ordered_json x = {{"formula", b.formula}, {"sentence", b.origin.text}};
    if (!b.origin.where.str().empty()) x["where"] = b.origin.where.str();
    broken.push_back(x);
  }
  return nlohmann::ordered_json({{"type", "violation"},
                         {"step", v.step},
                         {"broken", broken},
                         {"recovered", v.recovered},
                         {"message", v.message}})
      .dump();
}

}  // namespace gr1x
