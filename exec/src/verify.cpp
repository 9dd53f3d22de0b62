// The independent strategy verifier: formulas of the Spec, nodes and edges of
// the strategy, nothing else (no game graph, no fixpoint code).
#include "gr1x/verify.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <optional>
#include <set>

#include "gr1x/error.hpp"
#include "model_counter.hpp"

namespace gr1x {

namespace {

using NodeId = Strategy::NodeId;
constexpr std::size_t kMaxEnumerated = 24;

class Verifier {
 public:
  Verifier(const Spec& spec, const Strategy& st, Semantics semantics)
      : spec_(spec), local_(spec), st_(st), semantics_(semantics), words_(st.words_per_node) {
    FormulaStore& f = local_.formulas;
    theta_e_ = f.conj(spec.env_init);
    theta_ = f.conj(theta_e_, f.conj(spec.sys_init));
    rho_e_ = f.conj(spec.env_safety);
    rho_s_ = f.conj(spec.sys_safety);
    env_goals_ = spec.env_liveness;
    sys_goals_ = spec.sys_liveness;
    if (env_goals_.empty()) env_goals_.push_back(FormulaStore::kTrue);
    if (sys_goals_.empty()) sys_goals_.push_back(FormulaStore::kTrue);
    counter_.emplace(local_.formulas);  // after the conjunctions above: it sizes its memo by the store
  }

  VerifyResult run() {
    VerifyResult r;
    r.nodes = st_.num_nodes();
    r.edges = st_.num_edges();
    try {
      check_shape();
      if (st_.player == Player::System) {
        check_initial_system();
        for (NodeId n = 0; n < st_.num_nodes(); ++n) check_moves_system(n);
        check_liveness_system();
      } else {
        check_initial_environment();
        for (NodeId n = 0; n < st_.num_nodes(); ++n) check_moves_environment(n);
        check_liveness_environment();
      }
      r.valid = true;
    } catch (const Invalid& bad) {
      r.valid = false;
      r.node = bad.node;
      r.reason = bad.reason;
    }
    r.evaluations = evaluations_;
    return r;
  }

 private:
  struct Invalid {
    std::uint32_t node;
    std::string reason;
  };
  [[noreturn]] void invalid(std::uint32_t node, std::string reason) const { throw Invalid{node, std::move(reason)}; }

  bool eval(FormulaId f, Valuation cur, Valuation next) const {
    ++evaluations_;
    return evaluate(local_.formulas, f, cur, next);
  }
  Valuation val(NodeId n) const { return st_.valuation(n); }

  std::string bits_of(Valuation v, std::size_t first, std::size_t count) const {
    std::string s;
    for (std::size_t k = first; k < first + count; ++k) {
      if (!s.empty()) s += ", ";
      s += spec_.var_name(static_cast<VarId>(k)) + "=" + (value_of(v, static_cast<VarId>(k)) ? "1" : "0");
    }
    return s.empty() ? "(no variables)" : s;
  }
  std::string inputs_of(Valuation v) const { return bits_of(v, 0, spec_.num_inputs()); }
  std::string state_of(Valuation v) const { return bits_of(v, 0, spec_.num_vars()); }

  // The first conjunct of `parts` that fails, for messages.
  std::string failing(const std::vector<FormulaId>& parts, Valuation cur, Valuation next) const {
    for (FormulaId f : parts)
      if (!eval(f, cur, next)) return to_infix(spec_, f);
    return "?";
  }

  void check_shape() const {
    if (st_.inputs != spec_.inputs || st_.outputs != spec_.outputs)
      throw Error(ErrorKind::Input, "the strategy's variables do not match the spec's (inputs, then outputs)");
    const std::size_t goals = st_.player == Player::System ? sys_goals_.size() : env_goals_.size();
    for (NodeId n = 0; n < st_.num_nodes(); ++n)
      if (st_.goal[n] >= goals)
        invalid(n, "goal counter " + std::to_string(st_.goal[n]) + " but the spec has " + std::to_string(goals) +
                       (st_.player == Player::System ? " system goals" : " environment assumptions"));
  }

  // Nodes that may start a play, after checking that marked ones satisfy θ.
  std::vector<NodeId> initial_candidates() const {
    std::vector<NodeId> out;
    for (NodeId n = 0; n < st_.num_nodes(); ++n) {
      if (st_.is_deadlock(n)) continue;
      const bool sat = eval(theta_, val(n), val(n));
      if (st_.marks_initial && st_.is_initial(n)) {
        if (!sat) invalid(n, "initial node violates the initial conditions: " +
                                 failing(spec_.env_init, val(n), val(n)) + " / " +
                                 failing(spec_.sys_init, val(n), val(n)));
        out.push_back(n);
      } else if (!st_.marks_initial && sat) {
        out.push_back(n);
      }
    }
    return out;
  }

  // Enumerates every assignment of `vars` (others 0), calling f(valuation).
  template <class F>
  void enumerate(const std::vector<VarId>& vars, std::vector<std::uint64_t> base, F&& f, const char* what) const {
    if (vars.size() > kMaxEnumerated)
      throw_resource_error(std::string(what) + " reads " + std::to_string(vars.size()) +
                           " variables; the verifier enumerates at most " + std::to_string(kMaxEnumerated));
    for (std::uint64_t a = 0; a < (std::uint64_t{1} << vars.size()); ++a) {
      for (std::size_t k = 0; k < vars.size(); ++k) {
        const VarId v = vars[k];
        const std::uint64_t bit = std::uint64_t{1} << (v % 64);
        if ((a >> k) & 1u) base[v / 64] |= bit;
        else base[v / 64] &= ~bit;
      }
      if (!f(Valuation(base))) return;
    }
  }

  // Models of f over `vars` (see ModelCounter), with the enumeration limit
  // enumerate() has.
  std::uint64_t count_models(FormulaId f, Valuation cur, Valuation next, const std::vector<VarId>& vars, bool primed,
                             const char* what, std::uint64_t enough = ~0ull,
                             std::vector<std::uint64_t>* model = nullptr) const {
    if (vars.size() > kMaxEnumerated)
      throw_resource_error(std::string(what) + " reads " + std::to_string(vars.size()) +
                           " variables; the verifier enumerates at most " + std::to_string(kMaxEnumerated));
    std::vector<std::uint64_t> c(cur.begin(), cur.end()), n(next.begin(), next.end());
    const std::uint64_t found = counter_->count(f, c, n, vars, primed, enough);
    evaluations_ += counter_->evaluations();
    if (model) *model = primed ? n : c;
    return found;
  }

  std::vector<std::uint64_t> key_of(Valuation v, const std::vector<VarId>& vars) const {
    std::vector<std::uint64_t> key((vars.size() + 63) / 64, 0);
    for (std::size_t k = 0; k < vars.size(); ++k)
      if (value_of(v, vars[k])) key[k / 64] |= std::uint64_t{1} << (k % 64);
    return key;
  }

  // Every assignment of `over` that satisfies `f` (read on the current
  // state) must be the projection of some candidate. Returns a missing
  // assignment, or nullopt.
  std::optional<std::vector<std::uint64_t>> uncovered(FormulaId f, const std::vector<VarId>& over,
                                                      const std::vector<NodeId>& candidates) const {
    Support sup = support(local_.formulas, f);
    std::vector<VarId> s = sup.current;  // θ reads current values only
    std::vector<VarId> free;
    for (VarId v : over)
      if (!std::binary_search(s.begin(), s.end(), v)) free.push_back(v);
    std::map<std::vector<std::uint64_t>, std::vector<std::vector<std::uint64_t>>> seen;  // S-key → distinct free-keys
    for (NodeId n : candidates) seen[key_of(val(n), s)].push_back(key_of(val(n), free));
    for (auto& [k, list] : seen) {
      std::sort(list.begin(), list.end());
      list.erase(std::unique(list.begin(), list.end()), list.end());
    }
    std::optional<std::vector<std::uint64_t>> missing;
    enumerate(s, std::vector<std::uint64_t>(words_, 0), [&](Valuation a) {
      if (!eval(f, a, a)) return true;
      auto it = seen.find(key_of(a, s));
      const std::size_t have = it == seen.end() ? 0 : it->second.size();
      if (free.size() < 64 && have == (std::size_t{1} << free.size())) return true;
      // Find a completion that no candidate has.
      std::vector<std::uint64_t> base(a.begin(), a.end());
      enumerate(free, base, [&](Valuation full) {
        if (it == seen.end() || !std::binary_search(it->second.begin(), it->second.end(), key_of(full, free))) {
          missing = std::vector<std::uint64_t>(full.begin(), full.end());
          return false;
        }
        return true;
      }, "the unconstrained part of the initial state");
      return !missing;
    }, "the initial condition");
    return missing;
  }

  std::vector<VarId> input_vars() const {
    std::vector<VarId> v;
    for (VarId k = 0; k < spec_.num_inputs(); ++k) v.push_back(k);
    return v;
  }
  std::vector<VarId> all_vars() const {
    std::vector<VarId> v;
    for (VarId k = 0; k < spec_.num_vars(); ++k) v.push_back(k);
    return v;
  }

  void check_initial_system() const {
    const auto cand = initial_candidates();
    if (semantics_ == Semantics::Robotics) {
      if (auto m = uncovered(theta_, all_vars(), cand))
        invalid(VerifyResult::kNoNode, "robotics semantics: initial state (" + state_of(*m) +
                                           ") satisfies the initial conditions but starts no strategy node");
    } else {
      if (auto m = uncovered(theta_e_, input_vars(), cand))
        invalid(VerifyResult::kNoNode, "standard semantics: initial input (" + inputs_of(*m) +
                                           ") satisfies the environment's initial condition but no initial node "
                                           "answers it");
    }
  }

  // Primed input variables that ρe reads.
  const std::vector<VarId>& rho_e_next_inputs() {
    if (!rho_e_inputs_) {
      Support sup = support(local_.formulas, rho_e_);
      rho_e_inputs_.emplace();
      for (VarId v : sup.next)
        if (spec_.is_input(v)) rho_e_inputs_->push_back(v);
    }
    return *rho_e_inputs_;
  }
  const std::vector<VarId>& rho_s_next_outputs() {
    if (!rho_s_outputs_) {
      Support sup = support(local_.formulas, rho_s_);
      rho_s_outputs_.emplace();
      for (VarId v : sup.next)
        if (!spec_.is_input(v)) rho_s_outputs_->push_back(v);
    }
    return *rho_s_outputs_;
  }

  void check_moves_system(NodeId n) {
    if (st_.is_deadlock(n)) invalid(n, "a system strategy has no deadlock nodes");
    const Valuation cur = val(n);
    std::vector<VarId> ins = input_vars();
    std::vector<std::vector<std::uint64_t>> seen;
    for (NodeId m : st_.successors(n)) {
      const Valuation next = val(m);
      if (!eval(rho_e_, cur, next))
        invalid(n, "successor " + std::to_string(m) + " answers input (" + inputs_of(next) +
                       "), which the environment may not give here: " + failing(spec_.env_safety, cur, next));
      if (!eval(rho_s_, cur, next))
        invalid(n, "edge to node " + std::to_string(m) + " violates the safety guarantee " +
                       failing(spec_.sys_safety, cur, next));
      seen.push_back(key_of(next, ins));
    }
    std::sort(seen.begin(), seen.end());
    if (std::adjacent_find(seen.begin(), seen.end()) != seen.end())
      invalid(n, "two successors answer the same input");
    // Every admissible x' must be answered: count them over ρe's support.
    const std::vector<VarId>& p = rho_e_next_inputs();
    const std::size_t free = spec_.num_inputs() - p.size();
    std::vector<std::uint64_t> base(cur.begin(), cur.end());
    const std::uint64_t admissible =
        count_models(rho_e_, cur, base, p, true, "the environment safety assumption (next inputs)");
    if (free < 64 && seen.size() == admissible * (std::size_t{1} << free)) return;
    // Name an unanswered input.
    std::string missing;
    enumerate(p, base, [&](Valuation next) {
      if (!eval(rho_e_, cur, next)) return true;
      std::vector<VarId> rest;
      for (VarId v : ins)
        if (!std::binary_search(p.begin(), p.end(), v)) rest.push_back(v);
      enumerate(rest, std::vector<std::uint64_t>(next.begin(), next.end()), [&](Valuation full) {
        if (!std::binary_search(seen.begin(), seen.end(), key_of(full, ins))) {
          missing = inputs_of(full);
          return false;
        }
        return true;
      }, "the unconstrained next inputs");
      return missing.empty();
    }, "the environment safety assumption (next inputs)");
    invalid(n, "no successor for the admissible input (" + missing + ")");
  }

  // Tarjan's SCCs over the strategy's edges with keep[k] (k = index in succ),
  // iteratively. Calls f(members) for every component with an internal edge.
  template <class F>
  void for_each_cyclic_scc(const std::vector<std::uint8_t>& keep, F&& f) const {
    const std::size_t n = st_.num_nodes();
    constexpr std::uint32_t kUnvisited = 0xffffffffu;
    std::vector<std::uint32_t> index(n, kUnvisited), low(n, 0);
    std::vector<std::uint8_t> on_stack(n, 0);
    std::vector<NodeId> stack;
    std::vector<std::pair<NodeId, std::uint32_t>> call;  // node, next successor index
    std::uint32_t counter = 0;
    for (NodeId root = 0; root < n; ++root) {
      if (index[root] != kUnvisited) continue;
      call.push_back({root, st_.succ_begin[root]});
      index[root] = low[root] = counter++;
      stack.push_back(root);
      on_stack[root] = 1;
      while (!call.empty()) {
        auto& [v, k] = call.back();
        if (k < st_.succ_begin[v + 1]) {
          const std::uint32_t e = k++;
          if (!keep[e]) continue;
          const NodeId w = st_.succ[e];
          if (index[w] == kUnvisited) {
            index[w] = low[w] = counter++;
            stack.push_back(w);
            on_stack[w] = 1;
            call.push_back({w, st_.succ_begin[w]});
          } else if (on_stack[w]) {
            low[v] = std::min(low[v], index[w]);
          }
          continue;
        }
        const NodeId done = v;
        call.pop_back();
        if (!call.empty()) low[call.back().first] = std::min(low[call.back().first], low[done]);
        if (low[done] != index[done]) continue;
        std::vector<NodeId> members;
        NodeId w;
        do {
          w = stack.back();
          stack.pop_back();
          on_stack[w] = 0;
          members.push_back(w);
        } while (w != done);
        f(members);
      }
    }
  }

  // Edge labels: label[g][k] = goal g holds on edge k.
  std::vector<std::vector<std::uint8_t>> edge_labels(const std::vector<FormulaId>& goals) const {
    std::vector<std::vector<std::uint8_t>> out(goals.size(), std::vector<std::uint8_t>(st_.num_edges()));
    for (NodeId n = 0; n < st_.num_nodes(); ++n)
      for (std::uint32_t k = st_.succ_begin[n]; k < st_.succ_begin[n + 1]; ++k)
        for (std::size_t g = 0; g < goals.size(); ++g)
          out[g][k] = goals[g] == FormulaStore::kTrue || eval(goals[g], val(n), val(st_.succ[k]));
    return out;
  }

  // Does the component have an internal edge (with keep) for each label?
  bool meets_all(const std::vector<NodeId>& members, const std::vector<std::uint8_t>& keep,
                 const std::vector<std::vector<std::uint8_t>>& labels, std::vector<std::uint8_t>& in_scc,
                 bool* has_internal = nullptr) const {
    for (NodeId m : members) in_scc[m] = 1;
    std::vector<std::uint8_t> met(labels.size(), 0);
    bool internal = false;
    for (NodeId v : members)
      for (std::uint32_t k = st_.succ_begin[v]; k < st_.succ_begin[v + 1]; ++k) {
        if (!keep[k] || !in_scc[st_.succ[k]]) continue;
        internal = true;
        for (std::size_t g = 0; g < labels.size(); ++g) met[g] |= labels[g][k];
      }
    for (NodeId m : members) in_scc[m] = 0;
    if (has_internal) *has_internal = internal;
    return internal && std::all_of(met.begin(), met.end(), [](std::uint8_t b) { return b != 0; });
  }

  void check_liveness_system() const {
    const auto env = edge_labels(env_goals_);
    const auto sys = edge_labels(sys_goals_);
    std::vector<std::uint8_t> in_scc(st_.num_nodes(), 0);
    for (std::size_t j = 0; j < sys_goals_.size(); ++j) {
      if (sys_goals_[j] == FormulaStore::kTrue) continue;
      std::vector<std::uint8_t> keep(st_.num_edges());
      for (std::size_t k = 0; k < keep.size(); ++k) keep[k] = !sys[j][k];
      for_each_cyclic_scc(keep, [&](const std::vector<NodeId>& members) {
        if (meets_all(members, keep, env, in_scc))
          invalid(*std::min_element(members.begin(), members.end()),
                  "a cycle through this node (in a component of " + std::to_string(members.size()) +
                      " nodes) satisfies every environment assumption infinitely often but never system goal " +
                      std::to_string(j) + ": " + to_infix(spec_, sys_goals_[j]));
      });
    }
  }

  // --- environment (counter-)strategies -----------------------------------

  void check_initial_environment() const {
    std::vector<NodeId> cand = initial_candidates();
    if (semantics_ == Semantics::Standard && some_input_without_initial_output()) return;  // env wins at once
    if (cand.empty()) invalid(VerifyResult::kNoNode, "the counter-strategy has no initial node");
    if (semantics_ == Semantics::Robotics) return;  // one losing initial state suffices
    // Standard: some initial input whose every initial output is covered.
    std::vector<VarId> outs;
    for (VarId v = static_cast<VarId>(spec_.num_inputs()); v < spec_.num_vars(); ++v) outs.push_back(v);
    std::map<std::vector<std::uint64_t>, std::vector<NodeId>> by_input;
    for (NodeId n : cand) by_input[key_of(val(n), input_vars())].push_back(n);
    // The candidates satisfy θ, so their outputs cover every θ-allowed one
    // exactly when there are as many; θ never reads next values (front
    // ends refuse them in initial conditions; otherwise enumerate).
    const bool current_only = support(local_.formulas, theta_).next.empty();
    for (const auto& [key, nodes] : by_input) {
      std::vector<std::uint64_t> base(val(nodes.front()).begin(), val(nodes.front()).end());
      std::set<std::vector<std::uint64_t>> covered;
      for (NodeId n : nodes) covered.insert(key_of(val(n), outs));
      bool all = true;
      if (current_only) {
        all = count_models(theta_, base, base, outs, false, "the system's initial outputs") == covered.size();
      } else {
        enumerate(outs, base, [&](Valuation full) {
          if (eval(theta_, full, full) && !covered.count(key_of(full, outs))) all = false;
          return all;
        }, "the system's initial outputs");
      }
      if (all) return;
    }
    invalid(VerifyResult::kNoNode,
            "standard semantics: for every initial input some initial output is not covered by the counter-strategy");
  }

  // Standard semantics: an x with θe for which no y satisfies θs loses for
  // the system before the first move.
  bool some_input_without_initial_output() const {
    const FormulaId both[2] = {theta_e_, theta_};
    const std::vector<VarId> s = support(local_.formulas, std::span<const FormulaId>(both, 2)).current;
    std::vector<VarId> ins;
    for (VarId v : s)
      if (spec_.is_input(v)) ins.push_back(v);
    std::set<std::vector<std::uint64_t>> allowed, answered;
    enumerate(s, std::vector<std::uint64_t>(words_, 0), [&](Valuation a) {
      if (eval(theta_e_, a, a)) allowed.insert(key_of(a, ins));
      if (eval(theta_, a, a)) answered.insert(key_of(a, ins));
      return true;
    }, "the initial condition");
    return allowed.size() > answered.size();
  }

  void check_moves_environment(NodeId n) {
    if (st_.is_deadlock(n)) {
      if (!st_.successors(n).empty()) invalid(n, "a deadlock node has successors");
      return;
    }
    const Valuation cur = val(n);
    const auto succ = st_.successors(n);
    if (succ.empty()) invalid(n, "the environment makes no move from this node");
    std::vector<VarId> ins = input_vars();
    const auto x = key_of(val(succ[0]), ins);
    std::vector<VarId> outs;
    for (VarId v = static_cast<VarId>(spec_.num_inputs()); v < spec_.num_vars(); ++v) outs.push_back(v);
    std::vector<std::vector<std::uint64_t>> answers;
    for (NodeId m : succ) {
      const Valuation next = val(m);
      if (key_of(next, ins) != x) invalid(n, "successors pick different inputs");
      if (!eval(rho_e_, cur, next))
        invalid(n, "input of node " + std::to_string(m) + " violates the safety assumption " +
                       failing(spec_.env_safety, cur, next));
      if (st_.is_deadlock(m)) {
        if (succ.size() != 1) invalid(n, "a deadlock successor must be the only one");
        std::vector<std::uint64_t> answer;
        if (count_models(rho_s_, cur, next, rho_s_next_outputs(), true, "the system safety guarantee (next outputs)", 1,
                         &answer) > 0)
          invalid(n, "deadlock node " + std::to_string(m) + ": the system can answer (" + state_of(answer) + ")");
        return;
      }
      if (!eval(rho_s_, cur, next))
        invalid(n, "edge to node " + std::to_string(m) + " is no legal system answer: " +
                       failing(spec_.sys_safety, cur, next));
      answers.push_back(key_of(next, outs));
    }
    std::sort(answers.begin(), answers.end());
    if (std::adjacent_find(answers.begin(), answers.end()) != answers.end())
      invalid(n, "two successors for the same system answer");
    const std::vector<VarId>& q = rho_s_next_outputs();
    const std::size_t free = spec_.num_outputs() - q.size();
    const std::uint64_t legal =
        count_models(rho_s_, cur, val(succ[0]), q, true, "the system safety guarantee (next outputs)");
    if (!(free < 64 && answers.size() == legal * (std::size_t{1} << free)))
      invalid(n, "some legal system answer to the chosen input has no successor (" + std::to_string(answers.size()) +
                     " successors, " + std::to_string(legal) + "×2^" + std::to_string(free) + " answers)");
  }

  void check_liveness_environment() const {
    const auto env = edge_labels(env_goals_);
    const auto sys = edge_labels(sys_goals_);
    std::vector<std::uint8_t> in_scc(st_.num_nodes(), 0);
    std::vector<std::uint8_t> all(st_.num_edges(), 1);
    for (std::size_t i = 0; i < env_goals_.size(); ++i) {
      std::vector<std::uint8_t> keep(st_.num_edges());
      for (std::size_t k = 0; k < keep.size(); ++k) keep[k] = !env[i][k];
      for_each_cyclic_scc(keep, [&](const std::vector<NodeId>& members) {
        bool internal = false;
        meets_all(members, keep, {}, in_scc, &internal);
        if (internal)
          invalid(*std::min_element(members.begin(), members.end()),
                  "a cycle through this node never satisfies environment assumption " + std::to_string(i) + ": " +
                      to_infix(spec_, env_goals_[i]));
      });
    }
    for_each_cyclic_scc(all, [&](const std::vector<NodeId>& members) {
      if (meets_all(members, all, sys, in_scc))
        invalid(*std::min_element(members.begin(), members.end()),
                "a cycle through this node satisfies every system goal: the system wins there");
    });
  }

  const Spec& spec_;
  Spec local_;  // a copy whose store holds the conjunctions below
  const Strategy& st_;
  Semantics semantics_;
  std::size_t words_;
  FormulaId theta_e_ = 0, theta_ = 0, rho_e_ = 0, rho_s_ = 0;
  std::vector<FormulaId> env_goals_, sys_goals_;
  std::optional<std::vector<VarId>> rho_e_inputs_, rho_s_outputs_;
  mutable std::optional<detail::ModelCounter> counter_;
  mutable std::uint64_t evaluations_ = 0;
};

}  // namespace

VerifyResult verify_strategy(const Spec& spec, const Strategy& strategy, Semantics semantics, std::size_t max_memory) {
  const auto start = std::chrono::steady_clock::now();
  if (strategy.num_vars() != spec.num_vars() || strategy.words_per_node * 64 < spec.num_vars())
    throw Error(ErrorKind::Input, "the strategy has " + std::to_string(strategy.num_vars()) + " variables, the spec " +
                                      std::to_string(spec.num_vars()));
  // A byte per edge and goal for the labels and one for the kept edges; the
  // SCC search's index, low link, stack and call stack per node.
  const std::size_t goals = std::max<std::size_t>(1, spec.env_liveness.size()) +
                            std::max<std::size_t>(1, spec.sys_liveness.size());
  const std::size_t need = strategy.memory_bytes() + strategy.num_edges() * (goals + 1) + strategy.num_nodes() * 26;
  if (max_memory && need > max_memory)
    throw_resource_error("verifying the strategy (" + std::to_string(strategy.num_nodes()) + " nodes, " +
                         std::to_string(strategy.num_edges()) + " edges, " + std::to_string(goals) +
                         " goals) needs about " + format_bytes(need) + ", past the memory budget of " +
                         format_bytes(max_memory) + " (--max-memory)");
  VerifyResult r = Verifier(spec, strategy, semantics).run();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace gr1x
