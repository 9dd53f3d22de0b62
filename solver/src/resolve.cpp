// resolve(): global and local re-solving (gr1x/resolve.hpp, docs/design.md §11).
#include "gr1x/resolve.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <unordered_map>

#include "gr1x/error.hpp"
#include "resolve_labels.hpp"
#include "resolve_product.hpp"

namespace gr1x {

const char* to_string(ResolveMode mode) {
  switch (mode) {
    case ResolveMode::Global: return "global";
    case ResolveMode::Local: return "local";
  }
  return "global";
}

std::optional<ResolveMode> resolve_mode_from_name(std::string_view name) {
  if (name == "global") return ResolveMode::Global;
  if (name == "local") return ResolveMode::Local;
  return std::nullopt;
}

const char* to_string(ResolvePath path) {
  switch (path) {
    case ResolvePath::Global: return "global";
    case ResolvePath::Local: return "local";
    case ResolvePath::LocalFallbackGlobal: return "local-fallback-global";
    case ResolvePath::LocalProduct: return "local-product";
  }
  return "global";
}

namespace detail {
namespace {
std::atomic<ResolveMutation> g_mutation{ResolveMutation::None};
}
ResolveMutation g_mutation_value();
void set_resolve_mutation(ResolveMutation mutation) { g_mutation = mutation; }
ResolveMutation g_mutation_value() { return g_mutation; }
}  // namespace detail

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Structural equality of formulas of two specs with the same variables
// (ids), memoised on pairs: formulas are DAGs. Within one store, hash-consing
// makes equal formulas one id.
class FormulaMatcher {
 public:
  FormulaMatcher(const FormulaStore& a, const FormulaStore& b) : a_(a), b_(b) {}
  bool same(FormulaId x, FormulaId y) {
    if (&a_ == &b_) return x == y;
    const std::uint64_t key = (std::uint64_t{x} << 32) | y;
    if (const auto it = memo_.find(key); it != memo_.end()) return it->second;
    const FormulaNode& nx = a_.node(x);
    const FormulaNode& ny = b_.node(y);
    bool eq = nx.op == ny.op;
    if (eq && nx.op == Op::Var) eq = nx.var == ny.var && nx.primed == ny.primed;
    if (eq && nx.op != Op::Var && nx.op != Op::True && nx.op != Op::False) {
      const auto kx = a_.children(x), ky = b_.children(y);
      eq = kx.size() == ky.size();
      bool ordered = eq;
      for (std::size_t i = 0; ordered && i < kx.size(); ++i) ordered = same(kx[i], ky[i]);
      // And, Or and Xor keep their children sorted by id, and two stores
      // number the same subformulas differently: compare them as multisets
      // (greedily: structural equality is an equivalence).
      if (eq && !ordered && nx.op != Op::Not) {
        std::vector<bool> used(ky.size(), false);
        for (std::size_t i = 0; eq && i < kx.size(); ++i) {
          bool hit = false;
          for (std::size_t k = 0; !hit && k < ky.size(); ++k)
            if (!used[k] && same(kx[i], ky[k])) used[k] = hit = true;
          eq = hit;
        }
      } else {
        eq = ordered;
      }
    }
    memo_.emplace(key, eq);
    return eq;
  }
  bool same_list(const std::vector<FormulaId>& x, const std::vector<FormulaId>& y) {
    if (x.size() != y.size()) return false;
    for (std::size_t i = 0; i < x.size(); ++i)
      if (!same(x[i], y[i])) return false;
    return true;
  }
  // For each formula of `now`, the index of an equal formula in `before`, or -1.
  std::vector<std::int64_t> match(const std::vector<FormulaId>& before, const std::vector<FormulaId>& now) {
    std::vector<std::int64_t> out(now.size(), -1);
    for (std::size_t i = 0; i < now.size(); ++i)
      for (std::size_t k = 0; k < before.size() && out[i] < 0; ++k)
        if (same(before[k], now[i])) out[i] = static_cast<std::int64_t>(k);
    return out;
  }

 private:
  const FormulaStore& a_;
  const FormulaStore& b_;
  std::unordered_map<std::uint64_t, bool> memo_;
};

// A global solve; the previous solution's compiled pieces are offered to
// the enumerator and this one's kept for the next re-solve.
Resynthesis global(const SolveResult* prev, const Spec& next, const SolveRequest& request, ResolvePath path,
                   std::string why) {
  Resynthesis r;
  SolveRequest with_pieces = request;
  with_pieces.keep_pieces = true;
  if (prev && detail::g_mutation_value() != detail::ResolveMutation::NoPieceReuse)
    with_pieces.reuse_pieces = prev->pieces;
  r.result = std::make_unique<SolveResult>(solve_spec(next, with_pieces));
  r.result->spec = std::make_shared<const Spec>(next);
  r.path = ResolveMode::Global;
  r.stats.path = path;
  r.stats.fallback = std::move(why);
  r.stats.attractors = r.result->solution.stats.goal_attractors;
  r.stats.label_seconds = r.result->seconds.enumerate;
  r.stats.solve_seconds = r.result->seconds.solve;
  return r;
}

// νZ may start from the previous W when the new W lies inside it: the same
// assumptions (as sets) and every previous system goal kept (docs/design.md
// §11). env_from: for each new assumption, the previous one it equals.
bool warm_start_sound(const Spec& old, const Spec& next, const std::vector<std::int64_t>& env_from) {
  bool same_assumptions = true, goals_kept = true;
  for (std::int64_t k : env_from) same_assumptions = same_assumptions && k >= 0;
  // The other direction needs its own matcher: a matcher reads its first
  // argument's ids in the previous store and its second's in the next one.
  FormulaMatcher match_back(next.formulas, old.formulas);
  for (std::int64_t k : match_back.match(next.env_liveness, old.env_liveness))
    same_assumptions = same_assumptions && k >= 0;
  for (std::int64_t k : match_back.match(next.sys_liveness, old.sys_liveness)) goals_kept = goals_kept && k >= 0;
  return same_assumptions && goals_kept;
}

// A warm start from z: the system goals equal to a previous one (sys_from)
// are settled, since z was their fixpoint.
WarmStart warm_start_from(const Bitset& z, std::size_t sys_goals, const std::vector<std::int64_t>& sys_from,
                          detail::ResolveMutation mutation) {
  WarmStart warm;
  warm.z = &z;
  warm.settled.assign(sys_goals, false);
  for (std::size_t j = 0; j < sys_from.size() && j < warm.settled.size(); ++j) warm.settled[j] = sys_from[j] >= 0;
  warm.unsound_keep_settled = mutation == detail::ResolveMutation::StaleAttractor;
  return warm;
}

// Solves r.game (from `warm` when given) and fills r's solution, verdict,
// solve time and spec, and the solve figures of stats. start_z: the W a
// warm start began from, to tell whether Z shrank. same_initial_as: a
// previous result on the same states with the same initial states, or
// null; when W is its W too, its verdict is this one (the verdict reads
// only the initial states and W), which saves a pass over the initial
// states (every state, 1.64 M, in the building missions).
void solve_reused(SolveResult& r, const EngineInfo& engine_entry, const Spec& next, const SolveRequest& request,
                  const char* path, const WarmStart* warm, const Bitset& start_z, ResolveStats& stats,
                  const SolveResult* same_initial_as = nullptr) {
  if (request.phase_started) request.phase_started("solving (" + r.engine + " engine, " + path + ")");
  const auto solve_start = std::chrono::steady_clock::now();
  const auto engine = engine_entry.make();
  SolveOptions options;
  options.threads = r.threads;
  options.progress = request.progress;
  options.warm_start = warm;
  options.max_memory = r.memory_budget;
  r.solution = engine->solve(r.game, options);
  const bool stale_verdict = detail::g_mutation_value() == detail::ResolveMutation::StaleVerdict;
  if (same_initial_as && same_initial_as->verdict.semantics == request.semantics &&
      (stale_verdict || r.solution.winning == same_initial_as->solution.winning))
    r.verdict = same_initial_as->verdict;
  else
    r.verdict = decide(r.game, r.solution.winning, request.semantics);
  r.seconds.solve = seconds_since(solve_start);
  r.spec = std::make_shared<const Spec>(next);
  stats.warm_start = r.solution.stats.warm_started;
  stats.z_changed = stats.warm_start && r.solution.winning != start_z;
  stats.attractors = r.solution.stats.goal_attractors;
  stats.label_seconds = r.seconds.enumerate;
  stats.solve_seconds = r.seconds.solve;
}

std::string count_phrase(std::size_t n, const char* what) {
  return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
}

// Why the previous graph cannot be the new game's, or "" when it can.
std::string reuse_blocker(const SolveResult* prev, const Spec& next, const SolveRequest& request,
                          FormulaMatcher& match) {
  if (!prev) return "no previous solution";
  if (!prev->spec) return "the previous solution does not carry its spec (not from resolve())";
  const Spec& old = *prev->spec;
  // merge_unread_variables is not compared: the state masks are (label_graph
  // and the product compare the graph's own against next's), so a graph
  // built with merging that merged nothing serves a request without, and
  // the other way round.
  if (old.inputs != next.inputs || old.outputs != next.outputs) {
    std::string why = "the variables changed";
    if (next.inputs.size() > old.inputs.size())
      why += " (" + count_phrase(next.inputs.size() - old.inputs.size(), "new input") + ": a sensor member)";
    else if (next.outputs.size() > old.outputs.size())
      why += " (" + count_phrase(next.outputs.size() - old.outputs.size(), "new output") + ": a memory member)";
    else if (next.num_vars() < old.num_vars())
      why += " (a member removed)";
    return why;
  }
  if (!match.same_list(old.env_safety, next.env_safety)) return "the environment's safety (rho_e) changed";
  if (!match.same_list(old.sys_safety, next.sys_safety)) return "the system's safety (rho_s) changed";
  // The masks are compared by label_graph, which builds next's.
  // Which choices dominate which depends on the goals: a reduced graph is
  // not the reduced graph of a spec with other goals.
  if (prev->game.reduces_choices || request.reduce_choices)
    return "the game is reduced (reduce_choices): its dominated choices depend on the goals";
  if (prev->game.reduces_outputs || request.reduce_outputs)
    return "the game is reduced (reduce_outputs): its kept answers depend on the goals";
  return "";
}

// The structure of `old`, borrowed (owner set) or copied, without goals or
// initial states.
GameGraph structure_of(const GameGraph& old, const std::shared_ptr<const void>& owner) {
  GameGraph g;
  g.num_vars = old.num_vars;
  g.num_inputs = old.num_inputs;
  g.words_per_state = old.words_per_state;
  g.state_variables = old.state_variables;
  g.merges_unread_variables = old.merges_unread_variables;
  g.bundle_variables = old.bundle_variables;
  g.bundle_choices = old.bundle_choices;
  g.bundle_states = old.bundle_states;
  auto take = [&](auto& to, const auto& from) {
    using Array = std::remove_reference_t<decltype(to)>;
    to = owner ? Array::borrow(from) : Array(from);
  };
  take(g.valuations, old.valuations);
  take(g.state_bundle, old.state_bundle);
  take(g.bundle_state_ids, old.bundle_state_ids);
  take(g.choice_edges, old.choice_edges);
  take(g.successors, old.successors);
  take(g.choice_bundle, old.choice_bundle);
  take(g.pred_begin, old.pred_begin);
  take(g.pred_choices, old.pred_choices);
  if (owner) g.storage_owner = old.storage_owner ? old.storage_owner : owner;
  return g;
}

// Whether f (of `store`) is a memory member's update, m' <-> u or
// m' <-> !u with m a variable ≥ first_new: then (m, u, negated).
std::optional<enumeration::MemoryUpdate> memory_update(const FormulaStore& store, FormulaId f, std::size_t first_new) {
  bool negated = true;  // Xor(m', u) alone says m' = !u
  const FormulaNode* n = &store.node(f);
  if (n->op == Op::Not) {
    negated = false;
    f = store.children(f)[0];
    n = &store.node(f);
  }
  if (n->op != Op::Xor || store.children(f).size() != 2) return std::nullopt;
  for (int side = 0; side < 2; ++side) {
    const FormulaId m = store.children(f)[side], u = store.children(f)[1 - side];
    const FormulaNode& mn = store.node(m);
    if (mn.op == Op::Var && mn.primed && mn.var >= first_new) return enumeration::MemoryUpdate{mn.var, u, negated};
  }
  return std::nullopt;
}

// The memory product (resolve.hpp, docs/design.md §11): `next` adds only
// outputs to `prev`'s spec. Returns the re-solve, or nothing with `why`.
std::optional<Resynthesis> resolve_product(const SolveResult* prev, const Spec& next, const SolveRequest& request,
                                           const EngineInfo& engine_entry, FormulaMatcher& match, std::string& why) {
  const Spec& old = *prev->spec;
  const std::size_t first_new = old.num_vars();
  if (prev->game.reduces_choices || request.reduce_choices || prev->game.reduces_outputs || request.reduce_outputs) {
    why = "the game is reduced: its dominated choices and kept answers depend on the goals";
    return std::nullopt;
  }
  if (!match.same_list(old.env_safety, next.env_safety)) {
    why = "the environment's safety (rho_e) changed";
    return std::nullopt;
  }
  // ρs: every previous conjunct, and one update per new output.
  FormulaMatcher match_back(next.formulas, old.formulas);
  for (std::int64_t k : match_back.match(next.sys_safety, old.sys_safety))
    if (k < 0) {
      why = "a conjunct of the system's safety (rho_s) changed or was removed";
      return std::nullopt;
    }
  std::vector<std::optional<enumeration::MemoryUpdate>> by_var(next.num_vars() - first_new);
  const std::vector<std::int64_t> safety_from = match.match(old.sys_safety, next.sys_safety);
  for (std::size_t i = 0; i < next.sys_safety.size(); ++i) {
    if (safety_from[i] >= 0) continue;
    const auto u = memory_update(next.formulas, next.sys_safety[i], first_new);
    if (!u) {
      why = "a new conjunct of the system's safety (rho_s) is not a memory update m' <-> u";
      return std::nullopt;
    }
    if (by_var[u->var - first_new]) {
      why = "a memory member has two updates";
      return std::nullopt;
    }
    by_var[u->var - first_new] = u;
  }
  std::vector<enumeration::MemoryUpdate> updates;
  for (const auto& u : by_var) {
    if (!u) {
      why = "a new output has no update m' <-> u";
      return std::nullopt;
    }
    updates.push_back(*u);
  }

  const auto start = std::chrono::steady_clock::now();
  if (request.phase_started) request.phase_started("extending the previous game by its memory members");
  auto r = std::make_unique<SolveResult>();
  r->engine = engine_entry.name;
  r->threads = resolve_threads(request.threads);
  r->memory_budget = resolve_memory_budget(request.max_memory);
  BuildOptions build;
  build.max_memory = r->memory_budget;
  build.merge_unread_variables = request.merge_unread_variables;
  const enumeration::SpecMasks old_masks = prev->resolve_cache
                                               ? prev->resolve_cache->masks
                                               : enumeration::spec_masks(old, request.merge_unread_variables);
  const std::vector<std::uint64_t>& old_key =
      prev->game.bundle_variables.empty() ? old_masks.key_mask : prev->game.bundle_variables;
  const detail::ResolveMutation mutation = detail::g_mutation_value();
  const auto product_mutation = mutation == detail::ResolveMutation::ProductWrongUpdate
                                    ? enumeration::ProductMutation::WrongUpdateOnOneEdge
                                : mutation == detail::ResolveMutation::ProductWrongInitial
                                    ? enumeration::ProductMutation::WrongInitialMemory
                                : mutation == detail::ResolveMutation::ProductWrongPredecessors
                                    ? enumeration::ProductMutation::WrongPredecessors
                                : mutation == detail::ResolveMutation::ProductWrongMemoryTable
                                    ? enumeration::ProductMutation::WrongMemoryTable
                                : mutation == detail::ResolveMutation::ProductPrescanMiscount
                                    ? enumeration::ProductMutation::PrescanMiscount
                                : mutation == detail::ResolveMutation::ProductBundleNumbersReversed
                                    ? enumeration::ProductMutation::BundleNumbersReversed
                                : mutation == detail::ResolveMutation::ProductBundleListsAnyMemory
                                    ? enumeration::ProductMutation::BundleListsAnyMemory
                                : mutation == detail::ResolveMutation::ProductGatherOneMemory
                                    ? enumeration::ProductMutation::GatherOneMemory
                                    : enumeration::ProductMutation::None;
  // θe unchanged and θs the previous one plus conjuncts over the memory
  // alone: the initial states are the previous ones with their memory.
  std::vector<FormulaId> memory_init;
  bool init_from_previous = match.same_list(old.env_init, next.env_init);
  for (std::int64_t k : match_back.match(next.sys_init, old.sys_init)) init_from_previous = init_from_previous && k >= 0;
  {
    const std::vector<std::int64_t> init_from = match.match(old.sys_init, next.sys_init);
    for (std::size_t i = 0; init_from_previous && i < next.sys_init.size(); ++i) {
      if (init_from[i] >= 0) continue;
      const Support sup = support(next.formulas, next.sys_init[i]);
      for (VarId v : sup.current) init_from_previous = init_from_previous && v >= first_new;
      init_from_previous = init_from_previous && sup.next.empty();
      memory_init.push_back(next.sys_init[i]);
    }
  }
  enumeration::ProductGame product;
  auto cache = std::make_shared<ResolveCache>();
  cache->columns = std::make_shared<StateColumns>();
  // The previous graph's columns: shared with the previous result (a
  // chain of results on that graph keeps them), or for this call only.
  const std::shared_ptr<StateColumns> previous_columns =
      prev->resolve_cache ? prev->resolve_cache->columns : std::make_shared<StateColumns>();
  if (!enumeration::build_memory_product(next, build, prev->game, first_new, old_key, updates,
                                         init_from_previous ? &memory_init : nullptr, *previous_columns, product,
                                         cache->masks, why, product_mutation))
    return std::nullopt;
  const double product_seconds = seconds_since(start);
  // Goals: the previous goals whose formula is unchanged, lifted (they do
  // not read the memory); the others labelled on the product's states
  // (their columns are kept for the next re-solve). The initial states
  // are the product's.
  const std::vector<std::int64_t> env_from = match.match(old.env_liveness, next.env_liveness);
  const std::vector<std::int64_t> sys_from = match.match(old.sys_liveness, next.sys_liveness);
  // A state goal is lifted a word of pairs at a time (lift_states), which
  // costs less than a transpose pass over the product's valuations for its
  // columns; an edge goal edge by edge.
  // They are moved into the new game after labelling: label_graph copies
  // a reused goal from the graph it labels, and a copy is memory touched
  // for the first time (0.5 MiB per state goal at 4.18 M states), so the
  // product's goals are left empty for it.
  std::vector<std::int64_t> env_lift = env_from, sys_lift = sys_from;
  std::array<std::vector<Goal>, 2> lifted_goals;  // per side, by previous goal
  for (int side = 0; side < 2; ++side) {
    auto& from = side == 0 ? env_lift : sys_lift;
    const auto& old_goals = side == 0 ? prev->game.env_goals : prev->game.sys_goals;
    auto& lifted = lifted_goals[std::size_t(side)];
    lifted.assign(old_goals.size(), Goal{});
    (side == 0 ? product.game.env_goals : product.game.sys_goals).assign(old_goals.size(), Goal{});
    std::vector<bool> done(old_goals.size(), false);
    for (std::int64_t k : from) {
      if (k < 0 || done[std::size_t(k)]) continue;
      lifted[std::size_t(k)] = enumeration::lift_goal(old_goals[std::size_t(k)], prev->game, product);
      done[std::size_t(k)] = true;
    }
  }
  // The columns the new goals read: a memory member's from the pairs, an
  // old variable's lifted from the previous game's when it has one, both
  // in place of a transpose pass over the product's valuations.
  cache->columns->derive = [&](VarId v) -> std::shared_ptr<const Bitset> {
    if (v >= first_new) return std::make_shared<const Bitset>(enumeration::memory_column(product, v - first_new));
    const std::lock_guard<std::mutex> lock(previous_columns->mutex);
    if (v >= previous_columns->of_var.size() || !previous_columns->of_var[v]) return nullptr;
    return std::make_shared<const Bitset>(enumeration::lift_states(*previous_columns->of_var[v], product));
  };
  GameGraph labelled;
  enumeration::SpecMasks masks;
  const bool labelled_ok = enumeration::label_graph(next, build, product.game, env_lift, sys_lift, true, cache->masks,
                                                    masks, labelled, why, cache->columns.get());
  cache->columns->derive = nullptr;
  if (!labelled_ok) return std::nullopt;
  r->game = std::move(product.game);
  r->game.env_goals = std::move(labelled.env_goals);
  r->game.sys_goals = std::move(labelled.sys_goals);
  for (int side = 0; side < 2; ++side) {
    const auto& from = side == 0 ? env_lift : sys_lift;
    auto& goals = side == 0 ? r->game.env_goals : r->game.sys_goals;
    auto& lifted = lifted_goals[std::size_t(side)];
    // The slots that take a lifted goal; the mutation rotates the goals
    // among them.
    std::vector<std::size_t> slots;
    for (std::size_t i = 0; i < from.size() && i < goals.size(); ++i)
      if (from[i] >= 0) slots.push_back(i);
    const bool rotate = mutation == detail::ResolveMutation::ProductLiftedGoalInAnotherSlot && slots.size() > 1;
    std::vector<std::int64_t> first_slot(lifted.size(), -1);  // a previous goal twice: the second a copy
    for (std::size_t n = 0; n < slots.size(); ++n) {
      const std::size_t i = slots[n], k = std::size_t(from[rotate ? slots[(n + 1) % slots.size()] : i]);
      if (first_slot[k] < 0) {
        goals[i] = std::move(lifted[k]);
        first_slot[k] = std::int64_t(i);
      } else {
        goals[i] = goals[std::size_t(first_slot[k])];
      }
    }
  }
  r->resolve_cache = std::move(cache);

  Resynthesis out;
  out.path = ResolveMode::Local;
  ResolveStats& stats = out.stats;
  stats.path = ResolvePath::LocalProduct;
  stats.memory_members = updates.size();
  stats.product_seconds = product_seconds;
  for (const auto* from : {&env_lift, &sys_lift})
    for (std::int64_t k : *from) (k >= 0 ? stats.goals_copied : stats.goals_labelled)++;

  // Warm start from the previous W lifted, when W_new projects into W_old:
  // the same assumptions (as sets) and every previous system goal kept. A
  // play of the product projects to a play of the previous game with the
  // same values of every previous formula, so a state (s, m) that wins
  // here has s winning there. The previous goals are settled: the
  // projection is a bisimulation for every formula that does not read the
  // memory, so μY_j over the lifted Z is the lift of the previous one, which
  // contained W_old.
  const bool use_warm =
      warm_start_sound(old, next, env_from) || mutation == detail::ResolveMutation::WarmStartAlways;
  WarmStart warm;
  Bitset lifted;
  if (use_warm) {
    lifted = enumeration::lift_states(prev->solution.winning, product);
    warm = warm_start_from(lifted, r->game.sys_goals.size(), sys_from, mutation);
  }
  product.pairs = Bitset();
  r->build.seconds = r->seconds.enumerate = seconds_since(start);
  solve_reused(*r, engine_entry, next, request, "memory product", use_warm ? &warm : nullptr, lifted, stats);
  out.result = std::move(r);
  return out;
}

Resynthesis resolve_impl(const SolveResult* prev, const std::shared_ptr<const void>& owner, const Spec& next,
                         const SolveRequest& request, ResolveMode mode) {
  const EngineInfo& engine_entry = engine_info(request.engine);  // unknown names fail before any work
  if (mode == ResolveMode::Global) return global(prev, next, request, ResolvePath::Global, "");
  static const FormulaStore no_store;
  FormulaMatcher match(prev && prev->spec ? prev->spec->formulas : no_store, next.formulas);
  std::string why = reuse_blocker(prev, next, request, match);
  // Only new outputs, after the previous ones: memory members, for the product.
  // (Merging is compared by the state masks there.)
  if (!why.empty() && prev && prev->spec &&
      prev->spec->inputs == next.inputs && next.outputs.size() > prev->spec->outputs.size() &&
      std::equal(prev->spec->outputs.begin(), prev->spec->outputs.end(), next.outputs.begin())) {
    std::string product_why;
    if (auto done = resolve_product(prev, next, request, engine_entry, match, product_why)) return std::move(*done);
    why += "; no memory product: " + product_why;
  }
  if (!why.empty()) return global(prev, next, request, ResolvePath::LocalFallbackGlobal, std::move(why));

  const Spec& old = *prev->spec;
  const auto start = std::chrono::steady_clock::now();
  if (request.phase_started) request.phase_started("labelling the previous game");
  auto r = std::make_unique<SolveResult>();
  r->engine = engine_entry.name;
  r->threads = resolve_threads(request.threads);
  r->memory_budget = resolve_memory_budget(request.max_memory);
  const std::vector<std::int64_t> env_from = match.match(old.env_liveness, next.env_liveness);
  const std::vector<std::int64_t> sys_from = match.match(old.sys_liveness, next.sys_liveness);
  GameGraph labelled;
  BuildOptions build;
  build.max_memory = r->memory_budget;
  build.merge_unread_variables = request.merge_unread_variables;
  const bool same_initial = match.same_list(old.env_init, next.env_init) && match.same_list(old.sys_init, next.sys_init);
  // The columns belong to the graph's states: the new result starts with
  // the previous result's (the bitsets are shared, not copied) and adds
  // what its goals need, so the previous result's stay as they were.
  auto cache = std::make_shared<ResolveCache>();
  cache->columns = std::make_shared<StateColumns>();
  if (prev->resolve_cache) cache->columns->of_var = prev->resolve_cache->columns->of_var;
  // The masks of the graph itself (what its states keep, what keys its
  // bundles), not of the previous spec under this request: a graph built
  // without merging keeps every variable whatever the request says.
  const enumeration::SpecMasks old_masks =
      !prev->game.state_variables.empty() && !prev->game.bundle_variables.empty()
          ? enumeration::SpecMasks{prev->game.bundle_variables, prev->game.state_variables}
      : prev->resolve_cache ? prev->resolve_cache->masks
                            : enumeration::spec_masks(old, request.merge_unread_variables);
  if (!enumeration::label_graph(next, build, prev->game, env_from, sys_from, same_initial, old_masks, cache->masks,
                                labelled, why, cache->columns.get()))
    return global(prev, next, request, ResolvePath::LocalFallbackGlobal, std::move(why));
  r->resolve_cache = std::move(cache);
  r->pieces = prev->pieces;
  r->game = structure_of(prev->game, owner);
  r->game.init_groups = std::move(labelled.init_groups);
  // With the same initial states, a view of the previous ones (every state,
  // 6.5 MB, in the building missions) when they live in the storage owner,
  // as the arrays above: the previous graph owns its arrays, or borrowed
  // its initial states from its owner in turn. Else a copy.
  if (labelled.init_states.borrowed() &&
      !(owner && (!prev->game.storage_owner || prev->game.init_states.borrowed())))
    r->game.init_states = LargeArray<StateId>(labelled.init_states);
  else
    r->game.init_states = std::move(labelled.init_states);
  r->game.init_inputs = std::move(labelled.init_inputs);
  r->game.env_goals = std::move(labelled.env_goals);
  r->game.sys_goals = std::move(labelled.sys_goals);

  Resynthesis out;
  out.path = ResolveMode::Local;
  ResolveStats& stats = out.stats;
  stats.path = ResolvePath::Local;
  for (const auto* from : {&env_from, &sys_from})
    for (std::int64_t k : *from) (k >= 0 ? stats.goals_copied : stats.goals_labelled)++;

  const detail::ResolveMutation mutation = detail::g_mutation_value();
  const bool use_warm =
      warm_start_sound(old, next, env_from) || mutation == detail::ResolveMutation::WarmStartAlways;
  WarmStart warm;
  if (use_warm) warm = warm_start_from(prev->solution.winning, r->game.sys_goals.size(), sys_from, mutation);
  r->build.seconds = r->seconds.enumerate = seconds_since(start);
  solve_reused(*r, engine_entry, next, request, "local", use_warm ? &warm : nullptr, prev->solution.winning, stats,
               same_initial ? prev : nullptr);
  bool same_order = env_from.size() == old.env_liveness.size();
  for (std::size_t i = 0; i < env_from.size(); ++i) same_order = same_order && env_from[i] == std::int64_t(i);
  if (same_order && !sys_from.empty() && r->solution.winning == prev->solution.winning) out.ranks_from = sys_from;
  out.result = std::move(r);
  return out;
}

}  // namespace

Resynthesis resolve(std::shared_ptr<const SolveResult> previous, const Spec& next, const SolveRequest& request,
                    ResolveMode mode) {
  const SolveResult* prev = previous.get();
  return resolve_impl(prev, std::shared_ptr<const void>(std::move(previous)), next, request, mode);
}

Resynthesis resolve(const SolveResult* previous, const Spec& next, const SolveRequest& request, ResolveMode mode) {
  return resolve_impl(previous, nullptr, next, request, mode);
}

}  // namespace gr1x
