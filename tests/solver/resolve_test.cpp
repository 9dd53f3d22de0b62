// Local re-solving (gr1x/resolve.hpp): equality is the law. On seeded random
// growth sequences — random specs, then additions of "region/action members"
// (new system goals, same variables), "sensor members" (a new input, a new
// goal, a goal weakened by it), "memory members" (a new output with its
// update), removals of goals, added assumptions and Eq. 4 initial states —
// the local and the global path give, at every step, the same W state by
// state (lifted by valuation), the same verdict, and strategies that pass
// the independent verifier. Deliberately unsound variants of the local path
// (detail::ResolveMutation) must be caught by the same checks.
#include <gtest/gtest.h>
#include <sys/mman.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <string>

#include "gr1x/error.hpp"
#include "gr1x/large_array.hpp"
#include "gr1x/resolve.hpp"
#include "gr1x/strategy.hpp"
#include "gr1x/verify.hpp"
#include "random_spec.hpp"

namespace gr1x {
namespace {

using test::copy_formula;

// ---------------------------------------------------------------- spec surgery

// `spec` with one more input (new_input) and/or output (new_output) at the
// end of its kind; every formula copied over. The translation of a mission
// does the same: a new member is a new proposition, the rest is rebuilt.
Spec with_new_variables(const Spec& spec, const std::string& new_input, const std::string& new_output) {
  Spec out;
  out.name = spec.name;
  std::vector<VarId> map(spec.num_vars());
  for (VarId v = 0; v < spec.num_inputs(); ++v) map[v] = out.add_input(spec.inputs[v]);
  if (!new_input.empty()) out.add_input(new_input);
  for (VarId v = 0; v < spec.num_outputs(); ++v) map[spec.num_inputs() + v] = out.add_output(spec.outputs[v]);
  if (!new_output.empty()) out.add_output(new_output);
  for (SpecPart p : kSpecParts) {
    for (FormulaId f : spec.part(p)) out.part(p).push_back(copy_formula(spec.formulas, f, out.formulas, map));
    out.origins(p) = spec.origins(p);
  }
  return out;
}

// Random growth steps on a spec; each returns the next spec and its kind.
class Grower {
 public:
  explicit Grower(std::uint64_t seed) : rng_(seed) {}
  std::size_t below(std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_); }
  bool chance(double p) { return std::bernoulli_distribution(p)(rng_); }

  FormulaId literal(Spec& s, bool allow_next) {
    const VarId v = static_cast<VarId>(below(s.num_vars()));
    const FormulaId x = s.formulas.var(v, allow_next && chance(0.3));
    return chance(0.5) ? s.formulas.negate(x) : x;
  }
  FormulaId goal(Spec& s) {
    const std::size_t kind = below(10);
    if (kind < 7) return s.formulas.disj(literal(s, false), literal(s, false));  // a state goal (a region member)
    if (kind < 8) return s.formulas.var(static_cast<VarId>(below(s.num_vars())), true);  // over next values
    return s.formulas.disj(literal(s, false), s.formulas.var(static_cast<VarId>(below(s.num_vars())), true));  // mixed
  }

  // A new state goal over the current values (a patrol room).
  Spec add_state_goal(const Spec& spec) {
    Spec s = spec;
    s.sys_liveness.push_back(s.formulas.disj(literal(s, false), literal(s, false)));
    return s;
  }
  // A region or action member: one or two new system goals.
  Spec add_goals(const Spec& spec) {
    Spec s = spec;
    for (std::size_t k = 1 + below(2); k > 0; --k) s.sys_liveness.push_back(goal(s));
    return s;
  }
  // A guarantee that changes (a group in a goal grows by a disjunct).
  Spec weaken_goal(const Spec& spec) {
    Spec s = spec;
    if (s.sys_liveness.empty()) return add_goals(spec);
    FormulaId& g = s.sys_liveness[below(s.sys_liveness.size())];
    g = s.formulas.disj(g, literal(s, false));
    return s;
  }
  Spec remove_goal(const Spec& spec) {
    Spec s = spec;
    if (s.sys_liveness.empty()) return add_goals(spec);
    s.sys_liveness.erase(s.sys_liveness.begin() + static_cast<std::ptrdiff_t>(below(s.sys_liveness.size())));
    return s;
  }
  Spec add_assumption(const Spec& spec) {
    Spec s = spec;
    s.env_liveness.push_back(goal(s));
    return s;
  }
  Spec remove_assumption(const Spec& spec) {
    Spec s = spec;
    if (s.env_liveness.empty()) return add_assumption(spec);
    s.env_liveness.erase(s.env_liveness.begin() + static_cast<std::ptrdiff_t>(below(s.env_liveness.size())));
    return s;
  }
  // A sensor member: a new input l, the goal []<>(l -> some output), and an
  // existing goal weakened to hold also when l is off.
  Spec add_sensor(const Spec& spec) {
    Spec s = with_new_variables(spec, "l" + std::to_string(counter_++), "");
    const FormulaId l = s.formulas.var(static_cast<VarId>(spec.num_inputs()));
    if (!s.sys_liveness.empty()) {
      FormulaId& g = s.sys_liveness[below(s.sys_liveness.size())];
      g = s.formulas.disj(g, s.formulas.negate(l));
    }
    const VarId y = static_cast<VarId>(s.num_inputs() + below(s.num_outputs()));
    s.sys_liveness.push_back(s.formulas.implies(l, s.formulas.var(y)));
    return s;
  }
  // A memory member: a new output m with an update m' <-> u and a goal on
  // it, as the mission language's memories are: "at least once"
  // (m' <-> m | c, []<>m), "after each time" (m' <-> (c | m) & !r,
  // []<>!m), or a flip-flop written m' <-> !u. The literals c, r are over
  // current or (sometimes) next values of the old variables.
  Spec add_memory(const Spec& spec) {
    Spec s = with_new_variables(spec, "", "m" + std::to_string(counter_++));
    const VarId m = static_cast<VarId>(s.num_vars() - 1);
    FormulaStore& f = s.formulas;
    const std::size_t old_vars = s.num_vars() - 1;
    auto old_literal = [&] {
      const FormulaId x = f.var(static_cast<VarId>(below(old_vars)), chance(0.4));
      return chance(0.5) ? f.negate(x) : x;
    };
    const std::size_t kind = below(3);
    FormulaId update;
    if (kind == 0) update = f.disj(f.var(m), old_literal());
    else if (kind == 1) update = f.conj(f.disj(old_literal(), f.var(m)), f.negate(old_literal()));
    else update = f.negate(f.exclusive_or(f.var(m), old_literal()));
    s.sys_safety.push_back(f.iff(f.var(m, true), update));
    if (chance(0.5)) s.sys_init.push_back(f.negate(f.var(m)));
    s.origins(SpecPart::SysInit).resize(s.sys_init.size());
    s.sys_liveness.push_back(kind == 0 ? f.var(m) : f.negate(f.var(m)));
    return s;
  }
  // Eq. 4: the initial condition becomes the cube of one state of `game`.
  Spec initial_state(const Spec& spec, const GameGraph& game) {
    Spec s = spec;
    if (game.num_states() == 0 || game.merges_unread_variables) return s;
    const StateId t = static_cast<StateId>(below(game.num_states()));
    s.env_init.clear();
    s.sys_init.clear();
    for (VarId v = 0; v < s.num_vars(); ++v) {
      const FormulaId x = s.formulas.var(v);
      (s.is_input(v) ? s.env_init : s.sys_init).push_back(game.value(t, v) ? x : s.formulas.negate(x));
    }
    for (SpecPart p : {SpecPart::EnvInit, SpecPart::SysInit}) s.origins(p).assign(s.part(p).size(), Origin{});
    return s;
  }

 private:
  std::mt19937_64 rng_;
  int counter_ = 0;
};

// ---------------------------------------------------------------- the checks

// Per state of `global`, whether the state with its valuation in `local`
// wins there too: the first state where they differ, or "".
std::string compare_winning(const SolveResult& global, const SolveResult& local) {
  const GameGraph& g = global.game;
  const GameGraph& l = local.game;
  if (g.words_per_state != l.words_per_state) return "valuation widths differ";
  std::map<std::vector<std::uint64_t>, StateId> index;
  for (StateId s = 0; s < l.num_states(); ++s) {
    const Valuation v = l.valuation(s);
    index.emplace(std::vector<std::uint64_t>(v.begin(), v.end()), s);
  }
  for (StateId s = 0; s < g.num_states(); ++s) {
    const Valuation v = g.valuation(s);
    const auto it = index.find(std::vector<std::uint64_t>(v.begin(), v.end()));
    if (it == index.end()) return "global state " + std::to_string(s) + " is not a state of the local game";
    if (global.solution.winning.test(s) != local.solution.winning.test(it->second))
      return "global state " + std::to_string(s) + (global.solution.winning.test(s) ? " wins" : " loses") +
             ", its local state " + std::to_string(it->second) + " does not";
    // The state goals too (the local path labels new ones word-wise on the
    // graph's per-variable columns, resolve_labels.cpp), state by state.
    for (int side = 0; side < 2; ++side) {
      const auto& gg = side == 0 ? g.env_goals : g.sys_goals;
      const auto& lg = side == 0 ? l.env_goals : l.sys_goals;
      if (gg.size() != lg.size()) return "the numbers of goals differ";
      for (std::size_t j = 0; j < gg.size(); ++j)
        if (gg[j].kind == Goal::Kind::State && lg[j].kind == Goal::Kind::State &&
            gg[j].states.test(s) != lg[j].states.test(it->second))
          return std::string(side == 0 ? "env" : "sys") + " goal " + std::to_string(j) + " differs at global state " +
                 std::to_string(s);
    }
  }
  return "";
}

// The predecessor index of g as build_indexes() makes it from the
// successors (counting sort: each list in choice order), against g's own:
// the memory product derives its lists from the previous game's.
std::string predecessor_index_mismatch(const GameGraph& g) {
  const std::size_t n = g.num_states();
  std::vector<std::uint32_t> begin(n + 1, 0);
  for (StateId t : g.successors) ++begin[t + 1];
  for (std::size_t s = 0; s < n; ++s) begin[s + 1] += begin[s];
  std::vector<ChoiceId> preds(g.successors.size());
  std::vector<std::uint32_t> cursor(begin.begin(), begin.end() - 1);
  for (ChoiceId c = 0; c < g.num_choices(); ++c)
    for (EdgeId e = g.choice_edges[c]; e < g.choice_edges[c + 1]; ++e) preds[cursor[g.successors[e]]++] = c;
  if (g.pred_begin.size() != n + 1 || g.pred_choices.size() != preds.size()) return "the predecessor index's sizes differ";
  for (std::size_t s = 0; s <= n; ++s)
    if (g.pred_begin[s] != begin[s]) return "the predecessor list of state " + std::to_string(s) + " starts elsewhere";
  for (std::size_t k = 0; k < preds.size(); ++k)
    if (g.pred_choices[k] != preds[k]) return "predecessor entry " + std::to_string(k) + " differs";
  return "";
}

// The bundle → states index of g as a counting sort of state_bundle makes
// it (each list in state order), against g's own.
std::string bundle_index_mismatch(const GameGraph& g) {
  const std::size_t n = g.num_states(), nb = g.num_bundles();
  std::vector<std::uint32_t> begin(nb + 1, 0);
  for (std::size_t s = 0; s < n; ++s) ++begin[g.state_bundle[s] + 1];
  for (std::size_t b = 0; b < nb; ++b) begin[b + 1] += begin[b];
  std::vector<StateId> ids(n);
  std::vector<std::uint32_t> cursor(begin.begin(), begin.end() - 1);
  for (std::size_t s = 0; s < n; ++s) ids[cursor[g.state_bundle[s]]++] = static_cast<StateId>(s);
  if (g.bundle_states.size() != nb + 1 || g.bundle_state_ids.size() != n) return "the bundle index's sizes differ";
  for (std::size_t b = 0; b <= nb; ++b)
    if (g.bundle_states[b] != begin[b]) return "the state list of bundle " + std::to_string(b) + " starts elsewhere";
  for (std::size_t k = 0; k < n; ++k)
    if (g.bundle_state_ids[k] != ids[k]) return "bundle state entry " + std::to_string(k) + " differs";
  return "";
}

struct StepCheck {
  std::string mismatch;  // "" when local and global agree
  ResolveStats stats;
};

StepCheck check_step(const Spec& spec, const SolveRequest& request, const SolveResult& global,
                     const SolveResult& local, const ResolveStats& stats, bool verify) {
  StepCheck c;
  c.stats = stats;
  if (global.verdict.realizable != local.verdict.realizable) c.mismatch = "verdicts differ";
  else c.mismatch = compare_winning(global, local);
  if (!c.mismatch.empty() || !verify || request.merge_unread_variables || !global.verdict.realizable) return c;
  for (const SolveResult* r : {&global, &local}) {
    StrategyOptions options;
    options.spec = &spec;
    const Strategy st = extract_strategy(r->game, r->solution.winning, request.semantics, r->engine, options);
    const VerifyResult v = verify_strategy(spec, st, request.semantics);
    if (!v.valid) c.mismatch = std::string(r == &global ? "global" : "local") + " strategy rejected: " + v.reason;
  }
  return c;
}

struct SequenceSummary {
  std::size_t steps = 0, mismatches = 0, local = 0, warm = 0, warm_shrank = 0, fallback = 0, ranks_reused = 0;
  std::size_t memory_steps = 0, product = 0, product_warm = 0, product_shrank = 0;  // memory members, and those the product took
  std::map<std::string, std::size_t> memory_fallbacks;           // why the others fell back
  std::string first_mismatch;
};

enum class Change {
  Goals, Weaken, RemoveGoal, AddAssumption, RemoveAssumption, Sensor, Memory, InitialState,
  MemoryRemovingGoal,      // a memory member and, in the same step, a previous goal removed
  MemoryAddingAssumption,  // a memory member and a new assumption
};

// One seeded growth sequence of `steps` changes: global and local side by side.
SequenceSummary run_sequence(std::uint64_t seed, std::size_t steps, bool merge, bool verify,
                             const std::vector<Change>& changes) {
  test::RandomSpecOptions spec_options;
  spec_options.max_vars = 6;
  spec_options.max_inputs = 3;
  Spec spec = test::random_spec(seed, spec_options);
  Grower grow(seed * 7919 + 1);
  SolveRequest request;
  request.semantics = grow.chance(0.5) ? Semantics::Standard : Semantics::Robotics;
  request.engine = grow.chance(0.5) ? "parallel" : "sequential";
  request.threads = 2;
  request.merge_unread_variables = merge;
  SequenceSummary out;
  std::shared_ptr<const SolveResult> local;
  std::unique_ptr<SystemRanks> previous_ranks;  // of `local`
  for (std::size_t step = 0; step <= steps; ++step) {
    Change change = Change::Goals;
    if (step > 0) {
      change = changes[grow.below(changes.size())];
      switch (change) {
        case Change::Goals: spec = grow.add_goals(spec); break;
        case Change::Weaken: spec = grow.weaken_goal(spec); break;
        case Change::RemoveGoal: spec = grow.remove_goal(spec); break;
        case Change::AddAssumption: spec = grow.add_assumption(spec); break;
        case Change::RemoveAssumption: spec = grow.remove_assumption(spec); break;
        case Change::Sensor: spec = grow.add_sensor(spec); break;
        case Change::Memory: spec = grow.add_memory(spec); break;
        case Change::InitialState: spec = grow.initial_state(spec, local->game); break;
        case Change::MemoryRemovingGoal: spec = grow.remove_goal(grow.add_memory(spec)); break;
        case Change::MemoryAddingAssumption: spec = grow.add_assumption(grow.add_memory(spec)); break;
      }
      if (spec.num_vars() > 9) break;  // keep the games small
    }
    Resynthesis g = resolve(nullptr, spec, request, ResolveMode::Global);
    Resynthesis l = resolve(local, spec, request, ResolveMode::Local);
    EXPECT_EQ(g.stats.path, ResolvePath::Global);
    StepCheck c = check_step(spec, request, *g.result, *l.result, l.stats, verify);
    ++out.steps;
    if (l.stats.path == ResolvePath::Local) ++out.local;
    if (step > 0 && (change == Change::Memory || change == Change::MemoryRemovingGoal ||
                     change == Change::MemoryAddingAssumption)) {
      ++out.memory_steps;
      if (l.stats.path == ResolvePath::LocalProduct) {
        ++out.product, out.product_warm += l.stats.warm_start, out.product_shrank += l.stats.z_changed;
        // The product holds exactly what the new initial states reach.
        if (l.result->game.num_states() != g.result->game.num_states() ||
            l.result->game.num_edges() != g.result->game.num_edges())
          c.mismatch = c.mismatch.empty() ? "the product's size differs from the enumerated game's: " +
                                                std::to_string(l.result->game.num_states()) + " states, " +
                                                std::to_string(l.result->game.num_edges()) + " edges against " +
                                                std::to_string(g.result->game.num_states()) + ", " +
                                                std::to_string(g.result->game.num_edges())
                                          : c.mismatch;
        if (c.mismatch.empty()) c.mismatch = predecessor_index_mismatch(l.result->game);
        if (c.mismatch.empty()) c.mismatch = bundle_index_mismatch(l.result->game);
      } else {
        ++out.memory_fallbacks[l.stats.fallback.substr(l.stats.fallback.find("no memory product") == std::string::npos
                                                           ? 0
                                                           : l.stats.fallback.find("no memory product"))];
      }
    }
    if (l.stats.path == ResolvePath::LocalFallbackGlobal && step > 0) ++out.fallback;
    if (l.stats.warm_start) ++out.warm, out.warm_shrank += l.stats.z_changed;
    if (!c.mismatch.empty()) {
      ++out.mismatches;
      if (out.first_mismatch.empty())
        out.first_mismatch = "seed " + std::to_string(seed) + " step " + std::to_string(step) + " (" +
                             to_string(l.stats.path) + (l.stats.warm_start ? ", warm" : "") + "): " + c.mismatch;
      // A wrong game (the mutations') is not built on: its arrays need not
      // even be well formed (a block counted short ends before it starts).
      break;
    }
    // Reused ranks (W unchanged) must be the ranks a fresh computation gives.
    if (!merge && !l.ranks_from.empty() && previous_ranks && c.mismatch.empty()) {
      const SystemRanks reused(l.result->game, l.result->solution.winning, *previous_ranks, l.ranks_from);
      const SystemRanks fresh(l.result->game, l.result->solution.winning);
      ++out.ranks_reused;
      bool same = reused.num_goals() == fresh.num_goals();
      for (std::uint32_t j = 0; same && j < fresh.num_goals(); ++j) {
        same = reused.num_ranks(j) == fresh.num_ranks(j);
        for (std::uint32_t r = 0; same && r < fresh.num_ranks(j); ++r) same = reused.waits_on(j, r) == fresh.waits_on(j, r);
        for (StateId t = 0; same && t < l.result->game.num_states(); ++t) same = reused.rank(j, t) == fresh.rank(j, t);
      }
      if (!same) {
        ++out.mismatches;
        if (out.first_mismatch.empty())
          out.first_mismatch = "seed " + std::to_string(seed) + " step " + std::to_string(step) + ": reused ranks differ";
      }
    }
    local = std::move(l.result);
    previous_ranks.reset();
    if (!merge) {
      try {
        previous_ranks = std::make_unique<SystemRanks>(local->game, local->solution.winning);
      } catch (const Error& e) {  // a W that is not a fixpoint (the mutations) is refused here
        ++out.mismatches;
        if (out.first_mismatch.empty()) out.first_mismatch = "seed " + std::to_string(seed) + ": " + e.what();
      }
    }
  }
  return out;
}

const std::vector<Change> kAllChanges = {Change::Goals,         Change::Goals,          Change::Goals,
                                         Change::Weaken,        Change::RemoveGoal,     Change::AddAssumption,
                                         Change::RemoveAssumption, Change::Sensor,      Change::Memory,
                                         Change::InitialState,  Change::InitialState,   Change::MemoryRemovingGoal,
                                         Change::MemoryAddingAssumption};

// ---------------------------------------------------------------- tests

TEST(Resolve, RandomGrowthLocalEqualsGlobal) {
  SequenceSummary total;
  for (std::uint64_t seed = 1; seed <= 120; ++seed) {
    const SequenceSummary s = run_sequence(seed, 8, false, true, kAllChanges);
    total.steps += s.steps;
    total.local += s.local;
    total.warm += s.warm;
    total.warm_shrank += s.warm_shrank;
    total.fallback += s.fallback;
    total.mismatches += s.mismatches;
    total.ranks_reused += s.ranks_reused;
    total.memory_steps += s.memory_steps;
    total.product += s.product;
    total.product_warm += s.product_warm;
    total.product_shrank += s.product_shrank;
    for (const auto& [why, n] : s.memory_fallbacks) total.memory_fallbacks[why] += n;
    EXPECT_EQ(s.mismatches, 0u) << s.first_mismatch;
  }
  EXPECT_GT(total.ranks_reused, 20u);
  std::printf("%zu memory members: %zu by the product (%zu warm-started, %zu of them shrank W)\n", total.memory_steps,
              total.product, total.product_warm, total.product_shrank);
  for (const auto& [why, n] : total.memory_fallbacks) std::printf("  %zu fell back: %s\n", n, why.c_str());
  // Memory members take the product on most steps, warm-started on some.
  EXPECT_GT(total.product, total.memory_steps / 2) << total.product << " of " << total.memory_steps;
  EXPECT_GT(total.product_warm, 10u);
  EXPECT_LT(total.product_warm, total.product);  // a goal removed or an assumption added: no warm start
  EXPECT_GT(total.product_shrank, 0u);           // the new memory goal shrank W: the fixpoint went on
  std::printf("%zu steps: %zu local (%zu warm-started, %zu of them shrank W), %zu fell back to global, %zu reused "
              "ranks\n", total.steps, total.local, total.warm, total.warm_shrank, total.fallback, total.ranks_reused);
  // The sequences exercise every path, not only the fallback.
  EXPECT_GT(total.local, total.steps / 4) << total.local << " of " << total.steps;
  EXPECT_GT(total.warm, 20u);
  EXPECT_GT(total.warm_shrank, 5u);  // a new goal shrank W: the fixpoint went on from the old W
  EXPECT_GT(total.fallback, 20u);
}

TEST(Resolve, RandomGrowthWithMergedStates) {
  std::size_t memory_steps = 0, product = 0;
  std::map<std::string, std::size_t> fallbacks;
  for (std::uint64_t seed = 500; seed < 580; ++seed) {
    const SequenceSummary s = run_sequence(seed, 6, true, false, kAllChanges);
    EXPECT_EQ(s.mismatches, 0u) << s.first_mismatch;
    memory_steps += s.memory_steps;
    product += s.product;
    for (const auto& [why, n] : s.memory_fallbacks) fallbacks[why] += n;
  }
  std::printf("merged states: %zu memory members, %zu by the product\n", memory_steps, product);
  for (const auto& [why, n] : fallbacks) std::printf("  %zu fell back: %s\n", n, why.c_str());
  EXPECT_GT(product, memory_steps / 4) << product << " of " << memory_steps;
}

// The mutation checks: each unsound variant must be caught by the checks above.
// `max_seeds`: sequences tried before giving up (0: no bound, then only
// `max_seconds` bounds the search).
std::size_t mismatches_under(detail::ResolveMutation mutation, const std::vector<Change>& changes,
                             std::uint64_t max_seeds = 3000, double max_seconds = 0) {
  detail::set_resolve_mutation(mutation);
  const auto start = std::chrono::steady_clock::now();
  const auto in_time = [&] {
    return max_seconds <= 0 ||
           std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < max_seconds;
  };
  std::size_t caught = 0;
  for (std::uint64_t seed = 1; (max_seeds == 0 || seed <= max_seeds) && in_time() && caught == 0; ++seed)
    caught += run_sequence(seed, 8, false, false, changes).mismatches;
  detail::set_resolve_mutation(detail::ResolveMutation::None);
  return caught;
}

TEST(Resolve, MutationWarmStartWhenGoalRemovedIsCaught) {
  EXPECT_GT(mismatches_under(detail::ResolveMutation::WarmStartAlways, {Change::Goals, Change::RemoveGoal}), 0u);
}

TEST(Resolve, MutationWarmStartWhenAssumptionAddedIsCaught) {
  EXPECT_GT(mismatches_under(detail::ResolveMutation::WarmStartAlways, {Change::Goals, Change::AddAssumption}), 0u);
}

// The memory product: a warm start after a goal was removed or an
// assumption added (W may grow), a wrong m' on one edge, wrong initial
// memory bits.
TEST(Resolve, MutationProductWarmStartIsCaught) {
  EXPECT_GT(mismatches_under(detail::ResolveMutation::WarmStartAlways,
                             {Change::Goals, Change::MemoryRemovingGoal, Change::MemoryAddingAssumption}),
            0u);
}

TEST(Resolve, MutationProductWrongUpdateIsCaught) {
  EXPECT_GT(mismatches_under(detail::ResolveMutation::ProductWrongUpdate, {Change::Goals, Change::Memory}), 0u);
}

TEST(Resolve, MutationProductWrongInitialMemoryIsCaught) {
  EXPECT_GT(mismatches_under(detail::ResolveMutation::ProductWrongInitial, {Change::Goals, Change::Memory}), 0u);
}

// The product's predecessor lists are read off the previous game's; one
// product bundle per previous bundle would lose the edges of the others.
TEST(Resolve, MutationProductWrongPredecessorsIsCaught) {
  EXPECT_GT(mismatches_under(detail::ResolveMutation::ProductWrongPredecessors, {Change::Goals, Change::Memory}), 0u);
}

// The product's lifted previous goals are moved into their new slots after
// labelling; each goal in another's slot must show in the goal comparison.
TEST(Resolve, MutationProductLiftedGoalInAnotherSlotIsCaught) {
  EXPECT_GT(mismatches_under(detail::ResolveMutation::ProductLiftedGoalInAnotherSlot, {Change::Goals, Change::Memory}),
            0u);
}

// Whether product g's bundles are numbered by key, as the memory product
// numbers them after its reachability sweep (docs/design.md §11): a
// bundle's key is its previous bundle, then its values of the variables
// that key g's bundles and not previous's (the memory, in variable order);
// a bundle that merges previous bundles has its least key. A state's
// previous bundle is that of the previous state with its old values.
bool bundles_in_key_order(const GameGraph& previous, const GameGraph& g) {
  if (previous.bundle_variables.empty() || g.bundle_variables.empty()) return false;
  auto has = [](const std::vector<std::uint64_t>& mask, VarId v) {
    return v / 64 < mask.size() && ((mask[v / 64] >> (v % 64)) & 1u);
  };
  std::vector<VarId> split;
  for (VarId v = 0; v < g.num_vars; ++v)
    if (has(g.bundle_variables, v) && (v >= previous.num_vars || !has(previous.bundle_variables, v))) split.push_back(v);
  const std::size_t w0 = previous.words_per_state, w1 = g.words_per_state;
  std::map<std::vector<std::uint64_t>, StateId> by_valuation;
  for (StateId s = 0; s < previous.num_states(); ++s)
    by_valuation.emplace(std::vector<std::uint64_t>(previous.valuations.data() + std::size_t(s) * w0,
                                           previous.valuations.data() + std::size_t(s + 1) * w0),
                         s);
  std::vector<std::uint64_t> least(g.num_bundles(), ~std::uint64_t{0});
  for (StateId p = 0; p < g.num_states(); ++p) {
    const std::uint64_t* v = g.valuations.data() + std::size_t(p) * w1;
    std::vector<std::uint64_t> old(v, v + w0);
    for (std::size_t x = previous.num_vars; x < w0 * 64; ++x) old[x / 64] &= ~(std::uint64_t{1} << (x % 64));
    const auto it = by_valuation.find(old);
    if (it == by_valuation.end()) return false;
    std::uint64_t key = previous.state_bundle[it->second];
    for (VarId x : split) key = (key << 1) | ((v[x / 64] >> (x % 64)) & 1u);
    std::uint64_t& k = least[g.state_bundle[p]];
    k = std::min(k, key);
  }
  for (std::size_t b = 1; b < least.size(); ++b)
    if (least[b - 1] >= least[b]) return false;
  return true;
}

// Whether g's bundle → states lists are the counting sort of state →
// bundle (each bundle's states in state order), as build_indexes() makes
// them; the memory product reads them off the previous game's lists.
bool bundle_lists_are_the_counting_sort(const GameGraph& g) {
  std::vector<std::vector<StateId>> lists(g.num_bundles());
  for (StateId s = 0; s < g.num_states(); ++s) lists[g.state_bundle[s]].push_back(s);
  if (g.bundle_states.size() != lists.size() + 1 || g.bundle_state_ids.size() != g.num_states()) return false;
  for (std::size_t b = 0; b < lists.size(); ++b) {
    if (g.bundle_states[b + 1] - g.bundle_states[b] != lists[b].size()) return false;
    for (std::size_t i = 0; i < lists[b].size(); ++i)
      if (g.bundle_state_ids[g.bundle_states[b] + i] != lists[b][i]) return false;
  }
  return true;
}

// The memory product, id for id, the same on one thread and on every core
// (its reachability sweep, levels, bundle → states and predecessor passes
// run in parallel), its bundles numbered by key.
TEST(Resolve, ProductIsTheSameOnAnyThreadsAndNumbersBundlesByKey) {
  std::size_t products = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const Spec base = test::random_spec(seed);
    SolveRequest request;
    std::shared_ptr<const SolveResult> first = resolve(nullptr, base, request, ResolveMode::Local).result;
    Grower grow(seed);
    const Spec next = grow.add_memory(base);
    // The product's loops run in the caller's arena.
    tbb::task_arena one(1), all;
    Resynthesis a, b;
    one.execute([&] { a = resolve(first, next, request, ResolveMode::Local); });
    if (a.stats.path != ResolvePath::LocalProduct) continue;
    ++products;
    all.execute([&] { b = resolve(first, next, request, ResolveMode::Local); });
    ASSERT_EQ(b.stats.path, ResolvePath::LocalProduct);
    EXPECT_EQ(content_hash(a.result->game), content_hash(b.result->game)) << "seed " << seed;
    EXPECT_EQ(content_hash(a.result->solution.winning), content_hash(b.result->solution.winning)) << "seed " << seed;
    EXPECT_TRUE(bundles_in_key_order(first->game, a.result->game)) << "seed " << seed;
    EXPECT_TRUE(bundles_in_key_order(first->game, b.result->game)) << "seed " << seed;
    EXPECT_TRUE(bundle_lists_are_the_counting_sort(a.result->game)) << "seed " << seed;
  }
  EXPECT_GT(products, 20u);
}

// The product reads bundle → states off the previous game's lists, the
// pairs of the key's memory bits: every memory value taken must fail the
// counting-sort check (and may show in the growth sequences).
// How many of the first 40 random memory growths, under `mutation`, give
// a product that fails `check` (previous game, product game); stops at
// the first.
std::size_t products_failing(detail::ResolveMutation mutation,
                             const std::function<bool(const GameGraph&, const GameGraph&)>& check) {
  std::size_t failing = 0;
  detail::set_resolve_mutation(mutation);
  for (std::uint64_t seed = 1; seed <= 40 && failing == 0; ++seed) {
    const Spec base = test::random_spec(seed);
    SolveRequest request;
    std::shared_ptr<const SolveResult> first = resolve(nullptr, base, request, ResolveMode::Local).result;
    Grower grow(seed);
    const Resynthesis a = resolve(first, grow.add_memory(base), request, ResolveMode::Local);
    if (a.stats.path == ResolvePath::LocalProduct && !check(first->game, a.result->game)) ++failing;
  }
  detail::set_resolve_mutation(detail::ResolveMutation::None);
  return failing;
}

TEST(Resolve, MutationProductBundleListsAnyMemoryIsCaught) {
  EXPECT_GT(products_failing(detail::ResolveMutation::ProductBundleListsAnyMemory,
                             [](const GameGraph&, const GameGraph& g) { return bundle_lists_are_the_counting_sort(g); }),
            0u);
}

// The product numbers its bundles by key after the sweep; state → bundle
// reading that numbering reversed must show in the random growth
// sequences, and fail the key order.
TEST(Resolve, MutationProductBundleNumbersReversedIsCaught) {
  EXPECT_GT(mismatches_under(detail::ResolveMutation::ProductBundleNumbersReversed, {Change::Goals, Change::Memory}),
            0u);
  EXPECT_GT(products_failing(detail::ResolveMutation::ProductBundleNumbersReversed, bundles_in_key_order), 0u);
}

TEST(Resolve, MutationStaleAttractorIsCaught) {
  EXPECT_GT(mismatches_under(detail::ResolveMutation::StaleAttractor, {Change::Goals}), 0u);
}

// A new state goal's column read off one state per bundle is right only for
// a variable that keys the bundles; for another one it is the first
// state's value for the whole bundle.
TEST(Resolve, MutationBundleColumnOfAnUnkeyedVariableIsCaught) {
  EXPECT_GT(mismatches_under(detail::ResolveMutation::BundleColumnAnyVariable, {Change::Goals}), 0u);
}

// The previous verdict holds only while W is the same: kept after a new
// goal shrank W, it says realizable where the game is not.
TEST(Resolve, MutationStaleVerdictIsCaught) {
  EXPECT_GT(mismatches_under(detail::ResolveMutation::StaleVerdict, {Change::Goals}), 0u);
}

// The smallest case for the stale attractor: one output y, ρs = y → y'
// (a state with y stays there), goal Js_1 = y. Both states win: from ¬y the
// robot moves to y and stays. Adding Js_2 = ¬y shrinks Z to {¬y} (y cannot
// reach ¬y), and then Js_1 has no target left in Z: W = ∅. Keeping Js_1
// settled after Z shrank would answer W = {¬y}, realizable.
TEST(Resolve, AGoalThatShrinksWRecomputesTheOldGoals) {
  Spec before;
  const VarId y = before.add_output("y");
  FormulaStore& f = before.formulas;
  before.sys_init.push_back(f.negate(f.var(y)));
  before.sys_safety.push_back(f.implies(f.var(y), f.var(y, true)));
  before.sys_liveness.push_back(f.var(y));
  Spec after = before;
  after.sys_liveness.push_back(after.formulas.negate(after.formulas.var(y)));
  SolveRequest request;
  request.threads = 1;
  request.semantics = Semantics::Robotics;
  for (const char* engine : {"parallel", "sequential"}) {
    request.engine = engine;
    std::shared_ptr<const SolveResult> first = resolve(nullptr, before, request, ResolveMode::Local).result;
    ASSERT_TRUE(first->verdict.realizable);
    EXPECT_EQ(first->solution.winning.count(), 2u);
    for (auto mutation : {detail::ResolveMutation::None, detail::ResolveMutation::StaleAttractor}) {
      detail::set_resolve_mutation(mutation);
      const Resynthesis r = resolve(first, after, request, ResolveMode::Local);
      detail::set_resolve_mutation(detail::ResolveMutation::None);
      EXPECT_EQ(r.stats.path, ResolvePath::Local);
      EXPECT_TRUE(r.stats.warm_start);
      EXPECT_TRUE(r.stats.z_changed);
      if (mutation == detail::ResolveMutation::None) {
        EXPECT_FALSE(r.result->verdict.realizable) << engine;
        EXPECT_EQ(r.result->solution.winning.count(), 0u) << engine;
        EXPECT_EQ(r.stats.attractors, 2u) << engine;  // Js_2 on W_old, then Js_1 on the smaller Z empties it
      } else {
        EXPECT_TRUE(r.result->verdict.realizable) << "the mutation should have been unsound here";
      }
    }
  }
}

// Which path each kind of change takes.
TEST(Resolve, PathsByKindOfChange) {
  const Spec base = test::random_spec(3);
  SolveRequest request;
  request.threads = 1;
  std::shared_ptr<const SolveResult> first = resolve(nullptr, base, request, ResolveMode::Local).result;
  ASSERT_TRUE(first->spec);
  Grower grow(11);

  const Resynthesis goals = resolve(first, grow.add_state_goal(base), request, ResolveMode::Local);
  EXPECT_EQ(goals.stats.path, ResolvePath::Local);
  EXPECT_EQ(goals.path, ResolveMode::Local);
  EXPECT_TRUE(goals.stats.warm_start);
  EXPECT_EQ(goals.stats.goals_copied, base.sys_liveness.size() + base.env_liveness.size());
  // Views of the previous arrays, kept alive by the new graph.
  EXPECT_TRUE(goals.result->game.successors.borrowed());
  EXPECT_EQ(goals.result->game.storage_owner.get(), static_cast<const void*>(first.get()));

  const Resynthesis removed = resolve(first, grow.remove_goal(base), request, ResolveMode::Local);
  EXPECT_EQ(removed.stats.path, ResolvePath::Local);
  EXPECT_FALSE(removed.stats.warm_start);

  const Resynthesis sensor = resolve(first, grow.add_sensor(base), request, ResolveMode::Local);
  EXPECT_EQ(sensor.stats.path, ResolvePath::LocalFallbackGlobal);
  EXPECT_NE(sensor.stats.fallback.find("sensor member"), std::string::npos) << sensor.stats.fallback;
  const Resynthesis memory = resolve(first, grow.add_memory(base), request, ResolveMode::Local);
  EXPECT_EQ(memory.stats.path, ResolvePath::LocalProduct) << memory.stats.fallback;
  EXPECT_EQ(memory.path, ResolveMode::Local);
  EXPECT_EQ(memory.stats.memory_members, 1u);
  EXPECT_TRUE(memory.stats.warm_start);
  EXPECT_EQ(compare_winning(*resolve(nullptr, memory.result->spec ? *memory.result->spec : base, request,
                                     ResolveMode::Global).result,
                            *memory.result),
            "");
  // A new output that is not a memory update (m' -> y: the system may
  // choose m): the product does not apply.
  Spec free_output = with_new_variables(base, "", "m");
  {
    FormulaStore& f = free_output.formulas;
    const VarId m = static_cast<VarId>(free_output.num_vars() - 1);
    free_output.sys_safety.push_back(f.implies(f.var(m, true), f.var(static_cast<VarId>(base.num_inputs()), true)));
  }
  const Resynthesis not_memory = resolve(first, free_output, request, ResolveMode::Local);
  EXPECT_EQ(not_memory.stats.path, ResolvePath::LocalFallbackGlobal);
  EXPECT_NE(not_memory.stats.fallback.find("memory member"), std::string::npos) << not_memory.stats.fallback;
  EXPECT_NE(not_memory.stats.fallback.find("not a memory update"), std::string::npos) << not_memory.stats.fallback;
  EXPECT_EQ(compare_winning(*resolve(nullptr, free_output, request, ResolveMode::Global).result, *not_memory.result),
            "");

  const Resynthesis asked_global = resolve(first, grow.add_goals(base), request, ResolveMode::Global);
  EXPECT_EQ(asked_global.stats.path, ResolvePath::Global);
  // A plain pointer: the arrays are copied, not borrowed.
  const Resynthesis copied = resolve(first.get(), grow.add_state_goal(base), request, ResolveMode::Local);
  EXPECT_EQ(copied.stats.path, ResolvePath::Local) << copied.stats.fallback;
  EXPECT_FALSE(copied.result->game.successors.borrowed());
  // From solve_spec (no spec kept): nothing to compare against.
  auto bare = std::make_shared<const SolveResult>(solve_spec(base, request));
  const Resynthesis from_bare = resolve(bare, base, request, ResolveMode::Local);
  EXPECT_EQ(from_bare.stats.path, ResolvePath::LocalFallbackGlobal);
}

// Merging is decided by the state masks, not by the request's flag: a graph
// built with merging that merged nothing (every variable is read by ρ or a
// goal) is reused by a merged request and by a full one, while a full graph
// is not reused where merging would drop a variable.
TEST(Resolve, MergingIsComparedByTheStateMasks) {
  SolveRequest merged, full;
  merged.threads = full.threads = 1;
  merged.merge_unread_variables = true;
  std::size_t reused = 0, refused = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const Spec base = test::random_spec(seed);
    Grower grow(seed);
    const Spec next = grow.add_state_goal(base);
    std::shared_ptr<const SolveResult> first = resolve(nullptr, base, merged, ResolveMode::Local).result;
    if (!first->game.merges_unread_variables) {
      for (const SolveRequest* request : {&merged, &full}) {
        const Resynthesis local = resolve(first, next, *request, ResolveMode::Local);
        EXPECT_EQ(local.stats.path, ResolvePath::Local) << "seed " << seed << ": " << local.stats.fallback;
        const Resynthesis global = resolve(nullptr, next, *request, ResolveMode::Global);
        EXPECT_EQ(compare_winning(*global.result, *local.result), "") << "seed " << seed;
        EXPECT_EQ(local.result->game.merges_unread_variables, global.result->game.merges_unread_variables);
        ++reused;
      }
      continue;
    }
    // The full graph under a merged request whose states would keep less.
    std::shared_ptr<const SolveResult> unmerged = resolve(nullptr, base, full, ResolveMode::Local).result;
    const Resynthesis local = resolve(unmerged, next, merged, ResolveMode::Local);
    const Resynthesis global = resolve(nullptr, next, merged, ResolveMode::Global);
    if (!global.result->game.merges_unread_variables) continue;
    EXPECT_EQ(local.stats.path, ResolvePath::LocalFallbackGlobal) << "seed " << seed;
    EXPECT_NE(local.stats.fallback.find("variables a state keeps"), std::string::npos) << local.stats.fallback;
    ++refused;
  }
  EXPECT_GT(reused, 4u);
  EXPECT_GT(refused, 2u);
}

// Many initial states (no θe, no θs): a local re-solve finds each one
// among the previous graph's states by its valuation, group by group, and
// must find the states the global path enumerates.
TEST(Resolve, LocalFindsEveryInitialStateOfTheNewSpec) {
  auto initial_valuations = [](const GameGraph& g) {
    std::vector<std::set<std::vector<std::uint64_t>>> groups;
    for (std::size_t k = 0; k + 1 < g.init_groups.size(); ++k) {
      groups.emplace_back();
      for (std::uint32_t i = g.init_groups[k]; i < g.init_groups[k + 1]; ++i) {
        const auto v = g.valuation(g.init_states[i]);
        groups.back().insert({v.begin(), v.end()});
      }
    }
    return groups;
  };
  SolveRequest request;
  request.threads = 1;
  std::size_t compared = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    Spec base = test::random_spec(seed);
    base.env_init.clear();
    base.sys_init.clear();
    std::shared_ptr<const SolveResult> first = resolve(nullptr, base, request, ResolveMode::Local).result;
    Grower grow(seed);
    // A narrower θ (one input and one output fixed at first), so the initial
    // states are looked up rather than copied; every one of them is a state
    // of the previous graph, which started from all valuations.
    Spec next = grow.add_state_goal(base);
    FormulaStore& f = next.formulas;
    if (next.num_inputs() > 0) next.env_init.push_back(f.negate(f.var(VarId{0})));
    if (next.num_outputs() > 0) next.sys_init.push_back(f.negate(f.var(static_cast<VarId>(next.num_inputs()))));
    const Resynthesis local = resolve(first, next, request, ResolveMode::Local);
    if (local.stats.path != ResolvePath::Local) {
      ADD_FAILURE() << "seed " << seed << ": " << to_string(local.stats.path) << " " << local.stats.fallback;
      continue;
    }
    const Resynthesis global = resolve(nullptr, next, request, ResolveMode::Global);
    const auto want = initial_valuations(global.result->game);
    EXPECT_EQ(initial_valuations(local.result->game), want) << "seed " << seed;
    EXPECT_EQ(local.result->verdict.realizable, global.result->verdict.realizable) << "seed " << seed;
    compared += want.size() > 1 || (!want.empty() && want[0].size() > 1);
  }
  EXPECT_GT(compared, 5u);  // most seeds have more than one initial state
}

// A chain of local re-solves borrows from the first owner, so dropping the
// intermediate solutions frees them and the last graph stays readable.
TEST(Resolve, ChainsBorrowFromTheFirstOwner) {
  const Spec base = test::random_spec(5);
  SolveRequest request;
  request.threads = 1;
  std::shared_ptr<const SolveResult> first = resolve(nullptr, base, request, ResolveMode::Local).result;
  Grower grow(2);
  Spec spec = base;
  std::shared_ptr<const SolveResult> prev = first;
  // Initial states are borrowed only from the owner: after step 2 found its
  // own (a new initial condition), the next steps copy them.
  std::size_t borrowed = 0, copied = 0;
  for (int k = 0; k < 6; ++k) {
    spec = k == 2 ? grow.initial_state(grow.add_state_goal(spec), prev->game) : grow.add_state_goal(spec);
    Resynthesis r = resolve(prev, spec, request, ResolveMode::Local);
    ASSERT_EQ(r.stats.path, ResolvePath::Local) << r.stats.fallback;
    EXPECT_EQ(r.result->game.storage_owner.get(), static_cast<const void*>(first.get()));
    const LargeArray<StateId>& init = r.result->game.init_states;
    if (init.borrowed()) {
      EXPECT_EQ(init.data(), first->game.init_states.data()) << "step " << k;
      ++borrowed;
    } else {
      copied += k > 2;
    }
    prev = std::move(r.result);
  }
  EXPECT_EQ(borrowed, 2u);
  EXPECT_EQ(copied, 3u);
  const std::weak_ptr<const SolveResult> watch = first;
  first.reset();
  EXPECT_FALSE(watch.expired());  // the last graph holds it
  const Resynthesis global = resolve(nullptr, spec, request, ResolveMode::Global);
  EXPECT_EQ(compare_winning(*global.result, *prev), "");
  prev.reset();
  EXPECT_TRUE(watch.expired());
}

TEST(LargeArray, BorrowedViewCopiesOnGrowAndDoesNotFree) {
  LargeArray<std::uint32_t> owner = {1, 2, 3};
  {
    LargeArray<std::uint32_t> view = LargeArray<std::uint32_t>::borrow(owner);
    EXPECT_TRUE(view.borrowed());
    EXPECT_EQ(view.data(), owner.data());
    EXPECT_EQ(view.capacity(), 0u);
    view.push_back(4);  // copies first
    EXPECT_FALSE(view.borrowed());
    EXPECT_NE(view.data(), owner.data());
    EXPECT_EQ(view.size(), 4u);
    EXPECT_EQ(view[2], 3u);
  }
  {
    LargeArray<std::uint32_t> view = LargeArray<std::uint32_t>::borrow(owner);
    view.resize(2);
    view.resize(3, 9);  // would write into the owner's buffer: copies instead
    EXPECT_EQ(view[2], 9u);
    LargeArray<std::uint32_t> copy = view;
    EXPECT_FALSE(copy.borrowed());
  }
  EXPECT_EQ(owner[2], 3u);
  EXPECT_EQ(owner.size(), 3u);
}

// The pool of released big buffers (keep_released_buffers), on and empty
// for a test, its limit restored after.
class PoolOn {
 public:
  explicit PoolOn(std::size_t bytes) : before_(keep_released_buffers(0)) { keep_released_buffers(bytes); }
  ~PoolOn() { keep_released_buffers(before_); }
  PoolOn(const PoolOn&) = delete;
  PoolOn& operator=(const PoolOn&) = delete;

 private:
  std::size_t before_;
};
constexpr std::size_t kMiB = std::size_t{1} << 20;
constexpr std::size_t kWordsPerMiB = kMiB / sizeof(std::uint64_t);

TEST(LargeArray, ReleasedBufferServesTheNextAllocationAndItsGrowth) {
  const PoolOn pool(64 * kMiB);
  const std::size_t n = 8 * kWordsPerMiB;
  const std::uint64_t* at = nullptr;
  {
    const LargeArray<std::uint64_t> a(n, 7);
    at = a.data();
  }
  EXPECT_EQ(detail::LargeBuffer::pooled_bytes(), 8 * kMiB);
  LargeArray<std::uint64_t> b;
  b.resize(n / 2, 3);  // the head of the released range; its tail stays pooled
  EXPECT_EQ(b.data(), at);
  EXPECT_EQ(detail::LargeBuffer::pooled_bytes(), 4 * kMiB);
  b.resize(n, 5);  // grows into the pooled tail, in place
  EXPECT_EQ(b.data(), at);
  EXPECT_EQ(detail::LargeBuffer::pooled_bytes(), 0u);
  EXPECT_EQ(b[0], 3u);
  EXPECT_EQ(b[n / 2 - 1], 3u);
  EXPECT_EQ(b[n / 2], 5u);
  EXPECT_EQ(b[n - 1], 5u);
}

TEST(LargeArray, AdjacentReleasesAreJoinedAndThePoolKeepsToItsLimit) {
  const PoolOn pool(64 * kMiB);
  const std::size_t n = 4 * kWordsPerMiB;
  { const LargeArray<std::uint64_t> whole(2 * n, 1); }
  const std::uint64_t* first = nullptr;
  {
    const LargeArray<std::uint64_t> a(n, 1), b(n, 2);  // the two halves of `whole`
    first = a.data();
    ASSERT_EQ(b.data(), a.data() + n);
  }  // released one by one: one range again
  EXPECT_EQ(detail::LargeBuffer::pooled_ranges(), 1u);
  EXPECT_EQ(detail::LargeBuffer::pooled_bytes(), 8 * kMiB);
  {
    const LargeArray<std::uint64_t> c(2 * n, 4);
    EXPECT_EQ(c.data(), first);
    EXPECT_EQ(detail::LargeBuffer::pooled_bytes(), 0u);
  }
  keep_released_buffers(4 * kMiB);  // lowered: what is above it is unmapped
  EXPECT_EQ(detail::LargeBuffer::pooled_bytes(), 0u);
  { const LargeArray<std::uint64_t> d(n, 1); }
  EXPECT_EQ(detail::LargeBuffer::pooled_bytes(), 4 * kMiB);
  { const LargeArray<std::uint64_t> e(2 * n, 1); }  // takes d's range, grows it, passes the limit: unmapped
  EXPECT_EQ(detail::LargeBuffer::pooled_bytes(), 0u);
}

// Two buffers mapped apart and joined in the pool (adjacent ranges) are two
// mappings, which mremap cannot grow or move as one: growing a buffer that
// spans both must still keep its contents, copied into a pooled range that
// holds it. Two mappings made here by advising half of one buffer
// differently.
TEST(LargeArray, GrowingABufferThatSpansTwoMappingsKeepsItsContents) {
  const PoolOn pool(64 * kMiB);
  const std::size_t n = 4 * kWordsPerMiB;
  for (const bool pooled : {false, true}) {
    LargeArray<std::uint64_t> z;
    z.resize_for_overwrite(2 * n);
    for (std::size_t i = 0; i < z.size(); ++i) z[i] = i * 3;
    ASSERT_EQ(madvise(z.data() + n, 4 * kMiB, MADV_NOHUGEPAGE), 0);
    keep_released_buffers(0);
    keep_released_buffers(64 * kMiB);
    const std::uint64_t* target = nullptr;
    if (pooled) {
      const LargeArray<std::uint64_t> w(6 * n, 1);
      target = w.data();
    }
    z.resize(6 * n, 0);
    for (std::size_t i = 0; i < 2 * n; ++i) ASSERT_EQ(z[i], i * 3) << i;
    EXPECT_EQ(z[6 * n - 1], 0u);
    if (pooled) {
      EXPECT_EQ(z.data(), target);
    }
  }
}

// The VmFlags of the mapping that holds p (/proc/self/smaps): "hg" marks
// memory advised as huge pages.
std::string mapping_flags(const void* p) {
  std::ifstream smaps("/proc/self/smaps");
  const auto at = reinterpret_cast<std::uintptr_t>(p);
  bool inside = false;
  for (std::string line; std::getline(smaps, line);) {
    std::uintptr_t lo = 0, hi = 0;
    if (std::sscanf(line.c_str(), "%lx-%lx ", &lo, &hi) == 2 && line.find(':') > line.find(' ')) inside = lo <= at && at < hi;
    else if (inside && line.rfind("VmFlags:", 0) == 0) return line.substr(8) + " ";
  }
  return "";
}

TEST(LargeArray, HugePagesAreAdvisedOnlyWhenOn) {
  const std::size_t n = 4 * kWordsPerMiB;
  const bool before = advise_huge_pages(false);
  {
    const LargeArray<std::uint64_t> small_pages(n, 1);
    EXPECT_EQ(mapping_flags(small_pages.data()).find(" hg "), std::string::npos) << mapping_flags(small_pages.data());
  }
  advise_huge_pages(true);
  {
    const LargeArray<std::uint64_t> huge_pages(n, 1);
    EXPECT_NE(mapping_flags(huge_pages.data()).find(" hg "), std::string::npos) << mapping_flags(huge_pages.data());
  }
  advise_huge_pages(before);
}

// The product's predecessor scan reads t's next memories from a table (per
// product bundle over an old one and value of the update sets' bits at t):
// the table read at another value must show in the predecessor check.
TEST(Resolve, MutationProductWrongMemoryTableIsCaught) {
  EXPECT_GT(mismatches_under(detail::ResolveMutation::ProductWrongMemoryTable, {Change::Goals, Change::Memory}), 0u);
}

// Where a range of the scan starts is counted by a pre-scan only when
// another thread takes the range (tbb::parallel_scan): a count one short
// there must show, which needs a second core. Whether a thread takes a
// range within these small games' short scans depends on the scheduler
// (unloaded: a few ms of sequences; both cores busy: up to 4 s in
// Release): sequences are tried for up to a minute, not a fixed number.
// The predecessor scan gathers t's entries in one run with their memory
// values, then files each pair's: every entry filed under memory 0 must
// show in the random growth sequences.
TEST(Resolve, MutationProductGatherOneMemoryIsCaught) {
  EXPECT_GT(mismatches_under(detail::ResolveMutation::ProductGatherOneMemory, {Change::Goals, Change::Memory}), 0u);
}

TEST(Resolve, MutationProductPrescanMiscountIsCaught) {
  if (tbb::this_task_arena::max_concurrency() < 2) GTEST_SKIP() << "the pre-scan runs only beside a second thread";
  EXPECT_GT(mismatches_under(detail::ResolveMutation::ProductPrescanMiscount, {Change::Goals, Change::Memory}, 0, 60),
            0u);
}

}  // namespace
}  // namespace gr1x
