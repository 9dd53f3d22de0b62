#include "random_spec.hpp"

#include "brute_force_game.hpp"

#include <algorithm>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace gr1x::test {

namespace {

struct Literal {
  VarId var;
  bool primed;
};

class Generator {
 public:
  Generator(std::uint64_t seed, Spec& spec) : rng_(seed), spec_(spec) {}

  std::size_t below(std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_); }
  bool chance(double p) { return std::bernoulli_distribution(p)(rng_); }

  FormulaId literal(const std::vector<Literal>& pool) {
    const Literal l = pool[below(pool.size())];
    const FormulaId v = spec_.formulas.var(l.var, l.primed);
    return chance(0.5) ? spec_.formulas.negate(v) : v;
  }

  // A disjunction of 1..3 literals, one of them from `must` when it is not empty.
  FormulaId clause(const std::vector<Literal>& pool, const std::vector<Literal>& must) {
    std::vector<FormulaId> lits;
    const std::size_t width = 1 + below(3);
    if (!must.empty()) lits.push_back(literal(must));
    while (lits.size() < width) lits.push_back(literal(pool));
    return spec_.formulas.disj(lits);
  }

  FormulaId formula(const std::vector<Literal>& pool, int depth) {
    if (depth == 0 || chance(0.4)) return literal(pool);
    FormulaStore& f = spec_.formulas;
    const std::size_t op = below(20);
    if (op < 3) return f.negate(formula(pool, depth - 1));
    if (op < 5) return f.exclusive_or(formula(pool, depth - 1), formula(pool, depth - 1));
    std::vector<FormulaId> kids;
    const std::size_t arity = 2 + below(2);
    for (std::size_t k = 0; k < arity; ++k) kids.push_back(formula(pool, depth - 1));
    return op < 12 ? f.conj(kids) : f.disj(kids);
  }

  // A liveness line: mostly over the current state, sometimes over the next
  // one only, sometimes mixing both (an Edge goal).
  FormulaId liveness(const std::vector<Literal>& current, const std::vector<Literal>& next) {
    const std::size_t kind = below(10);
    if (kind < 6) return formula(current, 2);
    if (kind < 8) return formula(next, 2);
    FormulaStore& f = spec_.formulas;
    return f.disj(literal(current), literal(next));  // mixed
  }

 private:
  std::mt19937_64 rng_;
  Spec& spec_;
};

}  // namespace

Spec random_spec(std::uint64_t seed, const RandomSpecOptions& options) {
  Spec spec;
  spec.name = "random-" + std::to_string(seed);
  Generator gen(seed, spec);
  const std::size_t max_vars = std::max<std::size_t>(options.max_vars, 2);
  const std::size_t nv = 2 + gen.below(max_vars - 1);
  const std::size_t ni = gen.below(std::min(options.max_inputs, nv - 1) + 1);
  for (std::size_t i = 0; i < ni; ++i) spec.add_input("x" + std::to_string(i));
  for (std::size_t i = ni; i < nv; ++i) spec.add_output("y" + std::to_string(i - ni));

  std::vector<Literal> x, y, x_next, y_next;
  for (VarId v = 0; v < nv; ++v) {
    (v < ni ? x : y).push_back({v, false});
    (v < ni ? x_next : y_next).push_back({v, true});
  }
  auto join = [](std::initializer_list<const std::vector<Literal>*> parts) {
    std::vector<Literal> out;
    for (const auto* p : parts) out.insert(out.end(), p->begin(), p->end());
    return out;
  };
  const std::vector<Literal> state = join({&x, &y}), next = join({&x_next, &y_next});
  const std::vector<Literal> env_step = join({&x, &y, &x_next}), sys_step = join({&x, &y, &x_next, &y_next});
  FormulaStore& f = spec.formulas;
  const std::vector<Literal> none;

  if (!x.empty() && gen.chance(0.4)) spec.env_init.push_back(gen.clause(x, none));
  if (gen.chance(0.5)) spec.sys_init.push_back(gen.clause(state, none));
  if (gen.chance(0.03)) spec.sys_init.push_back(f.constant(false));

  // ρe: clauses that constrain x' (with no inputs, they can only be about
  // the current state, which makes the environment stuck in some states).
  for (std::size_t k = gen.below(3); k > 0; --k)
    spec.env_safety.push_back(x.empty() ? gen.clause(state, none) : gen.clause(env_step, x_next));
  if (gen.chance(0.03)) spec.env_safety.push_back(f.constant(false));

  // ρs: mostly clauses about y'; now and then one the system cannot
  // influence (no y'), which leaves it stuck after some inputs; rarely a
  // formula of larger shape.
  for (std::size_t k = gen.below(5); k > 0; --k) {
    const std::size_t kind = gen.below(10);
    if (kind < 7) spec.sys_safety.push_back(gen.clause(sys_step, y_next));
    else if (kind < 8) spec.sys_safety.push_back(gen.clause(env_step, none));
    else spec.sys_safety.push_back(gen.formula(sys_step, 2));
  }
  if (gen.chance(0.03)) spec.sys_safety.push_back(f.conj(f.var(VarId(ni), true), f.negate(f.var(VarId(ni), true))));

  for (std::size_t k = gen.below(3); k > 0; --k) spec.env_liveness.push_back(gen.liveness(state, next));
  for (std::size_t k = gen.below(4); k > 0; --k) spec.sys_liveness.push_back(gen.liveness(state, next));
  return spec;
}

GameGraph random_game(std::uint64_t seed, const RandomGameOptions& options) {
  std::mt19937_64 rng(seed);
  auto below = [&](std::uint64_t n) { return std::uniform_int_distribution<std::uint64_t>(0, n - 1)(rng); };
  auto chance = [&](double p) { return std::bernoulli_distribution(p)(rng); };
  const std::uint32_t n = std::max<std::uint32_t>(options.states, 1);

  std::vector<BundleId> state_bundle(n);
  std::vector<std::vector<std::vector<StateId>>> moves;
  for (StateId s = 0; s < n;) {
    const auto size = static_cast<StateId>(std::min<std::uint64_t>(1 + below(options.max_states_per_bundle), n - s));
    const auto b = static_cast<BundleId>(moves.size());
    for (StateId k = 0; k < size; ++k) state_bundle[s + k] = b;
    auto& choices = moves.emplace_back();
    // Bundles where the environment has the say (several inputs, one answer
    // each) mixed with bundles where the system has (few inputs, several
    // answers): uniform degrees give W almost empty or almost full.
    const bool env_heavy = chance(options.env_heavy);
    const std::uint64_t num_choices =
        chance(0.003) ? 0 : env_heavy ? 2 + below(std::max(options.max_choices, 2u) - 1) : 1 + below(2);
    for (std::uint64_t c = 0; c < num_choices; ++c) {
      auto& succ = choices.emplace_back();
      const std::uint64_t num_succ = chance(0.003) ? 0 : env_heavy ? 1 : 1 + below(options.max_successors);
      for (std::uint64_t k = 0; k < num_succ; ++k) {
        StateId t;
        if (options.window == 0 || chance(0.02)) {
          t = static_cast<StateId>(below(n));
        } else {
          const std::int64_t lo = std::max<std::int64_t>(0, std::int64_t(s) - options.window);
          const std::int64_t hi = std::min<std::int64_t>(n - 1, std::int64_t(s) + options.window);
          t = static_cast<StateId>(lo + std::int64_t(below(std::uint64_t(hi - lo + 1))));
        }
        if (std::find(succ.begin(), succ.end(), t) == succ.end()) succ.push_back(t);
      }
    }
    s += size;
  }
  GameGraph g = make_game(state_bundle, moves);
  auto random_goal = [&](double density) {
    Goal goal;
    if (chance(0.3)) {
      goal.kind = Goal::Kind::Edge;
      goal.edges = Bitset(g.num_edges());
      for (EdgeId e = 0; e < g.num_edges(); ++e) goal.edges.assign(e, chance(density));
    } else {
      goal.states = Bitset(g.num_states());
      for (StateId t = 0; t < g.num_states(); ++t) goal.states.assign(t, chance(density));
    }
    return goal;
  };
  g.sys_goals.clear();
  g.env_goals.clear();
  for (std::uint64_t k = 1 + below(2); k > 0; --k) g.sys_goals.push_back(random_goal(0.05));
  for (std::uint64_t k = 1 + below(2); k > 0; --k) g.env_goals.push_back(random_goal(0.6));
  return g;
}

FormulaId substitute(FormulaStore& f, FormulaId id, const std::vector<int>& fixed, std::map<FormulaId, FormulaId>& memo,
                     bool current_only) {
  if (auto it = memo.find(id); it != memo.end()) return it->second;
  const FormulaNode n = f.node(id);
  const std::vector<FormulaId> children(f.children(id).begin(), f.children(id).end());
  std::vector<FormulaId> kids;
  for (FormulaId k : children) kids.push_back(substitute(f, k, fixed, memo, current_only));
  FormulaId r = id;
  switch (n.op) {
    case Op::False:
    case Op::True: break;
    case Op::Var:
      if (fixed[n.var] >= 0 && !(current_only && n.primed)) r = f.constant(fixed[n.var] == 1);
      break;
    case Op::Not: r = f.negate(kids[0]); break;
    case Op::And: r = f.conj(kids); break;
    case Op::Or: r = f.disj(kids); break;
    case Op::Xor: {
      r = kids[0];
      for (std::size_t i = 1; i < kids.size(); ++i) r = f.exclusive_or(r, kids[i]);
      break;
    }
  }
  memo[id] = r;
  return r;
}

Spec random_spec_with_label_only_inputs(std::uint64_t seed) {
  RandomSpecOptions options;
  options.max_vars = 9;
  options.max_inputs = 5;
  Spec spec = random_spec(seed, options);
  std::mt19937_64 rng(seed * 104729 + 7);
  auto below = [&](std::size_t n) { return static_cast<std::size_t>(rng() % n); };
  std::vector<int> fixed(spec.num_vars(), -1);
  std::vector<VarId> goal_only;
  for (VarId v = 0; v < spec.num_inputs(); ++v)
    if (below(3) < 2) {
      fixed[v] = static_cast<int>(below(2));
      goal_only.push_back(v);
    }
  for (auto* part : {&spec.env_safety, &spec.sys_safety}) {
    std::map<FormulaId, FormulaId> memo;
    for (FormulaId& f : *part) f = substitute(spec.formulas, f, fixed, memo);
  }
  FormulaStore& f = spec.formulas;
  auto literal = [&](VarId v) {
    const FormulaId x = f.var(v, below(2) == 1);
    return below(2) ? f.negate(x) : x;
  };
  auto output_literal = [&]() {
    const VarId y = VarId(spec.num_inputs() + below(spec.num_outputs()));
    const FormulaId x = f.var(y, false);
    return below(2) ? f.negate(x) : x;
  };
  for (VarId v : goal_only) {
    for (std::size_t uses = 1 + below(2); uses > 0; --uses) {
      const bool env = below(3) == 0;
      auto& part = env ? spec.env_liveness : spec.sys_liveness;
      const FormulaId lit = literal(v);
      const std::size_t kind = below(7);
      if (part.empty() || kind == 0) {
        part.push_back(f.disj(lit, output_literal()));  // []<>(l -> office): help or hurt alone
        continue;
      }
      FormulaId& goal = part[below(part.size())];
      if (kind == 1) goal = f.disj(goal, lit);
      else if (kind == 2) goal = f.conj(goal, lit);
      else if (kind == 3) goal = f.exclusive_or(goal, lit);
      else if (kind == 4 && goal_only.size() > 1) {
        // A duplicate: another goal-only input used the same way.
        const VarId w = goal_only[below(goal_only.size())];
        goal = f.disj(goal, f.disj(lit, f.var(w, below(2) == 1)));
      } else if (kind == 5) {
        // The patrol goal: ¬(any of them) → p.
        std::vector<FormulaId> any;
        for (VarId w : goal_only) any.push_back(f.var(w, false));
        goal = f.disj(f.disj(any), goal);
      } else {
        goal = f.implies(lit, goal);
      }
    }
  }
  // Now and then θe reads one of them.
  if (!goal_only.empty() && below(4) == 0) {
    const FormulaId x = f.var(goal_only[0]);
    spec.env_init.push_back(below(2) ? f.negate(x) : x);
  }
  return spec;
}

FormulaId copy_formula(const FormulaStore& from, FormulaId f, FormulaStore& to, const std::vector<VarId>& var_map) {
  const FormulaNode& n = from.node(f);
  switch (n.op) {
    case Op::False: return to.constant(false);
    case Op::True: return to.constant(true);
    case Op::Var: return to.var(var_map[n.var], n.primed);
    case Op::Not: return to.negate(copy_formula(from, from.children(f)[0], to, var_map));
    default: break;
  }
  std::vector<FormulaId> kids;
  for (FormulaId k : from.children(f)) kids.push_back(copy_formula(from, k, to, var_map));
  if (n.op == Op::And) return to.conj(kids);
  if (n.op == Op::Or) return to.disj(kids);
  FormulaId x = kids[0];
  for (std::size_t i = 1; i < kids.size(); ++i) x = to.exclusive_or(x, kids[i]);
  return x;
}

}  // namespace gr1x::test
