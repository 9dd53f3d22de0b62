// EnumerationContext: the spec's shape as the enumerator needs it, derived
// once on the calling thread (see enumerate_context.hpp).
#include "enumerate_context.hpp"

#include "enumerate_key_index.hpp"

#include <algorithm>
#include <bit>
#include <string>

namespace gr1x::enumeration {

EnumerationContext::EnumerationContext(const Spec& s, const BuildOptions& options)
    : spec(s),
      store(s.formulas),
      num_vars(s.num_vars()),
      words(std::max<std::size_t>(1, (s.num_vars() + 63) / 64)),
      budget(resolve_memory_budget(options.max_memory)) {
  input_mask.assign(words, 0);
  for (VarId v = 0; v < num_vars; ++v) {
    (spec.is_input(v) ? input_slots : output_slots).push_back(v);
    if (spec.is_input(v)) add_var(input_mask, v);
  }
  validate();
  classify_goals();
  register_edge_goals();
  prepare_transitions();
  choose_state_variables(options.merge_unread_variables);
  choose_label_only_inputs(options.reduce_choices);
  choose_label_only_outputs(options.reduce_outputs);
  for (const Liveness& l : liveness) liveness_support.push_back(support_of(l.formula));
  support_memo_.clear();
}

const Support& EnumerationContext::support_of(FormulaId f) const {
  auto it = support_memo_.find(f);
  if (it == support_memo_.end()) it = support_memo_.emplace(f, support(store, f)).first;
  return it->second;
}

// What the parsers reject, checked again for specs built in code: the move
// searches rely on it (ρe decides only x', θe reads only x).
void EnumerationContext::validate() const {
  auto fail = [&](const char* part, const char* what) {
    throw Error(ErrorKind::Input, std::string(part) + " " + what);
  };
  // First, as the checks below (and the searches) recurse on formulas.
  for (SpecPart part : kSpecParts)
    for (FormulaId f : spec.part(part))
      if (store.depth(f) > FormulaStore::kMaxDepth) throw Error(ErrorKind::Input, "a " + store.depth_error(f));
  for (FormulaId f : spec.env_safety)
    for (VarId v : support_of(f).next)
      if (!spec.is_input(v)) fail("env safety", ("mentions the next value of output " + spec.var_name(v)).c_str());
  for (FormulaId f : spec.env_init) {
    const Support& sup = support_of(f);
    if (!sup.next.empty()) fail("env init", "mentions a next value");
    for (VarId v : sup.current)
      if (!spec.is_input(v)) fail("env init", ("mentions output " + spec.var_name(v)).c_str());
  }
  for (FormulaId f : spec.sys_init)
    if (!support_of(f).next.empty()) fail("sys init", "mentions a next value");
}

// Goals that mix current and next values are edge labels: the current
// variables they read must be the same for every state of a bundle.
void EnumerationContext::classify_goals() {
  key_mask.assign(words, 0);
  for (auto* part : {&spec.env_liveness, &spec.sys_liveness}) {
    for (FormulaId f : *part) {
      const Support& sup = support_of(f);
      if (!sup.current.empty() && !sup.next.empty())
        for (VarId v : sup.current) add_var(key_mask, v);
    }
  }
}

void EnumerationContext::register_edge_goals() {
  for (int side = 0; side < 2; ++side) {
    const auto& part = side == 0 ? spec.env_liveness : spec.sys_liveness;
    for (std::size_t i = 0; i < part.size(); ++i) {
      const Support& sup = support_of(part[i]);
      if (!sup.current.empty() && !sup.next.empty()) edge_goals.push_back({part[i], side == 0, i});
    }
  }
}

std::size_t EnumerationContext::edge_goal_index(bool env, std::size_t index) const {
  for (std::size_t k = 0; k < edge_goals.size(); ++k)
    if (edge_goals[k].env == env && edge_goals[k].index == index) return k;
  throw Error(ErrorKind::Internal, "edge goal not registered");
}

void EnumerationContext::split_conjuncts(const std::vector<FormulaId>& part, std::vector<Conjunct>& out) const {
  std::vector<FormulaId> todo(part.rbegin(), part.rend());
  while (!todo.empty()) {
    FormulaId f = todo.back();
    todo.pop_back();
    if (store.node(f).op == Op::And) {
      auto kids = store.children(f);
      todo.insert(todo.end(), kids.rbegin(), kids.rend());
      continue;
    }
    Conjunct c;
    c.formula = f;
    const Support& sup = support_of(f);
    c.current = sup.current;
    c.reads_next_input = std::any_of(sup.next.begin(), sup.next.end(), [&](VarId v) { return spec.is_input(v); });
    if (store.node(f).op == Op::Or) {
      for (FormulaId k : store.children(f)) {
        const auto& kn = store.node(k);
        const bool negated_var = kn.op == Op::Not && store.node(store.children(k)[0]).op == Op::Var;
        const auto& vn = negated_var ? store.node(store.children(k)[0]) : kn;
        if ((kn.op == Op::Var || negated_var) && !vn.primed) {
          c.has_trigger = true;
          c.trigger_var = vn.var;
          c.trigger_value = negated_var;  // ¬v ∨ … is active only when v holds
          break;
        }
      }
      for (FormulaId k : store.children(f)) {
        if (c.has_trigger || !c.trigger_cube.empty()) break;
        const auto& kn = store.node(k);
        if (kn.op != Op::Not || store.node(store.children(k)[0]).op != Op::And) continue;
        std::vector<std::pair<VarId, bool>> cube;
        bool literals = true;
        for (FormulaId l : store.children(store.children(k)[0])) {
          const auto& ln = store.node(l);
          const bool neg = ln.op == Op::Not && store.node(store.children(l)[0]).op == Op::Var;
          const auto& vn = neg ? store.node(store.children(l)[0]) : ln;
          if ((ln.op != Op::Var && !neg) || vn.primed) {
            literals = false;
            break;
          }
          cube.push_back({vn.var, !neg});
        }
        if (literals && !cube.empty()) c.trigger_cube = std::move(cube);
      }
    }
    out.push_back(std::move(c));
  }
}

// The conjuncts that read no current value are the searches' static pieces
// (the Producer adds them); the others key the bundles.
void EnumerationContext::prepare_transitions() {
  split_conjuncts(spec.env_safety, env_conjuncts);
  split_conjuncts(spec.sys_safety, sys_conjuncts);
  for (auto* list : {&env_conjuncts, &sys_conjuncts})
    for (std::size_t i = 0; i < list->size(); ++i) {
      const Conjunct& c = (*list)[i];
      for (VarId v : c.current) add_var(key_mask, v);
      if (!c.current.empty()) (list == &env_conjuncts ? env_dynamic : sys_dynamic).push_back(i);
    }
  index_dynamic(env_conjuncts, env_dynamic, env_index);
  index_dynamic(sys_conjuncts, sys_dynamic, sys_index);
}

void EnumerationContext::index_dynamic(const std::vector<Conjunct>& list, const std::vector<std::size_t>& dynamic,
                                       DynamicIndex& out) const {
  out.one_mask.assign(words, 0);
  out.on_one.assign(num_vars, {});
  for (std::size_t i : dynamic) {
    const Conjunct& c = list[i];
    if (c.has_trigger && c.trigger_value) {
      out.on_one[c.trigger_var].push_back(i);
      add_var(out.one_mask, c.trigger_var);
    } else if (!c.has_trigger && !c.trigger_cube.empty()) {
      std::vector<Word> mask(words, 0), value(words, 0);
      for (const auto& [v, val] : c.trigger_cube) {
        add_var(mask, v);
        if (val) add_var(value, v);
      }
      auto g = std::find_if(out.cube_groups.begin(), out.cube_groups.end(),
                            [&](const DynamicIndex::CubeGroup& cg) { return cg.mask == mask; });
      if (g == out.cube_groups.end()) g = out.cube_groups.insert(out.cube_groups.end(), {mask, {}});
      g->on_value[hash_key(value.data(), words)].push_back(i);
    } else {
      out.always.push_back(i);
    }
  }
}

void EnumerationContext::choose_state_variables(bool merge) {
  state_mask.assign(words, 0);
  for (VarId v = 0; v < num_vars; ++v)
    if (!merge || has_var(key_mask, v)) add_var(state_mask, v);
  if (merge)
    for (const auto* part : {&spec.env_liveness, &spec.sys_liveness})
      for (FormulaId f : *part) {
        const Support& sup = support_of(f);
        for (const auto* vars : {&sup.current, &sup.next})
          for (VarId v : *vars) add_var(state_mask, v);
      }
  std::size_t kept = 0;
  for (Word w : state_mask) kept += static_cast<std::size_t>(std::popcount(w));
  masking = kept < num_vars;
  // The answers to one choice share x': they can only collide when an output is dropped.
  dedupe = false;
  for (VarId v : output_slots) dedupe = dedupe || !has_var(state_mask, v);
}

void EnumerationContext::choose_label_only_inputs(bool reduce_choices) {
  reduce = reduce_choices;
  label_only_mask.assign(words, 0);
  for (int side = 0; side < 2; ++side) {
    const auto& part = side == 0 ? spec.env_liveness : spec.sys_liveness;
    for (std::size_t i = 0; i < part.size(); ++i) {
      const Support& sup = support_of(part[i]);
      const bool edge = !sup.current.empty() && !sup.next.empty();
      liveness.push_back({part[i], side == 0, edge, edge ? edge_goal_index(side == 0, i) : 0});
    }
  }
  std::vector<Word> in_transitions(words, 0), in_init(words, 0);
  for (const auto* part : {&spec.env_safety, &spec.sys_safety})
    for (FormulaId f : *part) {
      const Support& sup = support_of(f);
      for (const auto* vars : {&sup.current, &sup.next})
        for (VarId v : *vars) add_var(in_transitions, v);
    }
  for (const auto* part : {&spec.env_init, &spec.sys_init})
    for (FormulaId f : *part) {
      const Support& sup = support_of(f);
      for (const auto* vars : {&sup.current, &sup.next})
        for (VarId v : *vars) add_var(in_init, v);
    }
  for (VarId v : input_slots) {
    const bool label = reduce && !has_var(in_transitions, v) && !has_var(key_mask, v);
    if (label) {
      label_only.push_back(v);
      add_var(label_only_mask, v);
    } else {
      env_decision_slots.push_back(v);
    }
    if (!label || has_var(in_init, v)) init_input_slots.push_back(v);
  }
}

void EnumerationContext::choose_label_only_outputs(bool reduce_outputs_option) {
  reduce_outputs = reduce_outputs_option;
  label_only_output_mask.assign(words, 0);
  std::vector<Word> excluded(words, 0), in_sys_init(words, 0);
  for (const auto* part : {&spec.env_safety, &spec.sys_safety})
    for (FormulaId f : *part) {
      const Support& sup = support_of(f);
      for (const auto* vars : {&sup.current, &sup.next})
        for (VarId v : *vars) add_var(excluded, v);
    }
  // A goal that reads a label-only input: the environment's search holds
  // its label open over that input, with every output substituted, so its
  // outputs stay enumerated.
  for (const Liveness& l : liveness) {
    const Support& sup = support_of(l.formula);
    bool reads_label_input = false;
    for (const auto* vars : {&sup.current, &sup.next})
      for (VarId v : *vars) reads_label_input = reads_label_input || has_var(label_only_mask, v);
    if (!reads_label_input) continue;
    for (const auto* vars : {&sup.current, &sup.next})
      for (VarId v : *vars) add_var(excluded, v);
  }
  for (FormulaId f : spec.sys_init) {
    const Support& sup = support_of(f);
    for (VarId v : sup.current) add_var(in_sys_init, v);
  }
  // Only outputs some goal reads: one nothing reads is merged away (or
  // enumerated without merging), and would cost the shared lists here.
  std::vector<Word> goal_read(words, 0);
  for (const Liveness& l : liveness) {
    const Support& sup = support_of(l.formula);
    for (const auto* vars : {&sup.current, &sup.next})
      for (VarId v : *vars) add_var(goal_read, v);
  }
  for (VarId v : output_slots) {
    const bool label =
        reduce_outputs && has_var(goal_read, v) && !has_var(excluded, v) && !has_var(key_mask, v);
    if (label) {
      label_only_outputs.push_back(v);
      add_var(label_only_output_mask, v);
    }
    if (!label || has_var(in_sys_init, v)) init_output_slots.push_back(v);
  }
}

std::size_t EnumerationContext::bundle_support() const {
  std::size_t k = 0;
  for (Word w : key_mask) k += static_cast<std::size_t>(std::popcount(w));
  return k;
}

}  // namespace gr1x::enumeration
