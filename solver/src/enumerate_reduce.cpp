// ChoiceReducer: identical and dominated environment choices, and the search
// over label-only inputs (see enumerate_reduce.hpp for why each is sound).
// Runs on whichever thread holds the Producer.
#include "enumerate_reduce.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <string>

namespace gr1x::enumeration {

namespace {
std::atomic<ListDropMutation> g_list_drop_mutation{ListDropMutation::None};
}  // namespace

void set_list_drop_mutation(ListDropMutation mutation) { g_list_drop_mutation.store(mutation); }

namespace {
// The survivor memo is a cache: dropped past this many bytes.
constexpr std::size_t kMemoBytes = std::size_t{16} << 20;
// Pairwise dominance is quadratic in a group's choices and successors:
// groups (choices with the same successor keys) larger than this keep
// only the identical-choice reduction.
constexpr std::size_t kMaxDominanceGroup = 64;
// The antichain of a search is quadratic too: past this many kept leaves,
// further leaves are kept without comparison (keeping a choice is always
// sound), so a search without leverage costs what the enumeration costs.
constexpr std::size_t kMaxAntichain = 1024;
// state_label_row()'s memo holds about this many successors' labels (checked between bundles).
constexpr std::size_t kMaxStateLabelRows = std::size_t{1} << 14;

bool bit(const Word* w, std::size_t i) { return (w[i / 64] >> (i % 64)) & 1u; }
// Bits [i, i + len) of the `words` words at w, len ≤ 64, as the low bits.
Word bits_at(const Word* w, std::size_t words, std::size_t i, std::size_t len) {
  const std::size_t at = i / 64, shift = i % 64;
  Word v = w[at] >> shift;
  if (shift && at + 1 < words) v |= w[at + 1] << (64 - shift);
  return len == 64 ? v : v & ((Word{1} << len) - 1);
}
}  // namespace

std::size_t ChoiceReducer::WordsHash::operator()(const std::vector<FormulaId>& v) const noexcept {
  std::uint64_t h = v.size();
  for (FormulaId r : v) h = mix(h ^ r);
  return static_cast<std::size_t>(h);
}

ChoiceReducer::ChoiceReducer(const EnumerationContext& ctx, PartialEvaluator& eval)
    : ctx_(ctx), W_(ctx.words), G_(ctx.liveness.size()), eval_(eval) {
  state_cubes_.resize(G_);
  for (std::size_t g = 0; g < G_; ++g) {
    const auto& l = ctx.liveness[g];
    if (l.edge) {
      state_programs_.push_back(nullptr);
      continue;
    }
    // The goal as the programs read it (its residual), as cubes when it is
    // a disjunction of them; a program only for the others.
    const FormulaId r = eval.residual(l.formula, nullptr);
    state_cubes_[g] = cubes_of(eval.residuals(), r);
    state_programs_.push_back(state_cubes_[g].dnf ? nullptr : &eval.program(r));
  }
  std::vector<Word> read(W_, 0);
  state_read_mask_.assign(W_, 0);
  for (std::size_t g = 0; g < G_; ++g) {
    const auto& l = ctx.liveness[g];
    const Support& sup = ctx.liveness_support[g];
    for (const auto* vars : {&sup.current, &sup.next})
      for (VarId v : *vars) {
        add_var(read, v);
        if (!l.edge) add_var(state_read_mask_, v);
      }
    labels_read_key_ = labels_read_key_ || l.edge;
  }
  // A search's labels depend on what goals read besides its own variables
  // (the outputs' search runs while the label-only inputs are still 0).
  for (Side side : {kInputs, kOutputs}) {
    goal_read_mask_[side] = read;
    for (std::size_t w = 0; w < W_; ++w)
      goal_read_mask_[side][w] &= side == kInputs ? ~ctx.label_only_mask[w]
                                                  : ~ctx.label_only_output_mask[w] & ~ctx.label_only_mask[w];
  }
}

// A successor's labels held open over the side's variables (the others, and
// the key's current values, substituted): (residual, is-assumption) pairs,
// constants left out.
// The memos of successor_labels() and of the moves' label sets, dropped
// together (ids would dangle otherwise), between bundles only.
void ChoiceReducer::trim_label_memos() {
  if (label_sets_.size() + label_memo_entries_[0] + label_memo_entries_[1] < (std::size_t{1} << 16)) return;
  for (Side side : {kInputs, kOutputs}) label_memo_[side].clear(), label_memo_entries_[side] = 0;
  label_sets_.clear();
  label_set_index_.clear();
  move_labels_.clear();
}

// Interned, sorted, without repeats: the id of a successor's label set.
std::uint32_t ChoiceReducer::successor_labels(const Word* key, const Word* t, Side side) {
  label_key_.resize(2 * W_);
  for (std::size_t w = 0; w < W_; ++w) {
    label_key_[w] = t[w] & goal_read_mask_[side][w];
    label_key_[W_ + w] = labels_read_key_ ? key[w] & ctx_.key_mask[w] : 0;
  }
  const std::uint64_t h = hash_key(label_key_.data(), 2 * W_);
  auto& bucket = label_memo_[side][h];
  for (const auto& [k, id] : bucket)
    if (k == label_key_) return id;
  labels_scratch_.clear();
  const Word* keep = side == kInputs ? ctx_.label_only_mask.data() : ctx_.label_only_output_mask.data();
  for (std::size_t g = 0; g < G_; ++g) {
    const auto& l = ctx_.liveness[g];
    const FormulaId r = eval_.residual_keeping(l.formula, l.edge ? key : t, t, keep);
    if (r != FormulaStore::kTrue && r != FormulaStore::kFalse) labels_scratch_.push_back({r, l.env ? 1u : 0u});
  }
  std::sort(labels_scratch_.begin(), labels_scratch_.end());
  labels_scratch_.erase(std::unique(labels_scratch_.begin(), labels_scratch_.end()), labels_scratch_.end());
  std::uint64_t set_hash = labels_scratch_.size();
  for (const auto& [r, env] : labels_scratch_) set_hash = mix(set_hash ^ (std::uint64_t(r) << 1 | env));
  auto& candidates = label_set_index_[set_hash];
  std::uint32_t id = ~std::uint32_t{0};
  for (std::uint32_t c : candidates)
    if (label_sets_[c] == labels_scratch_) id = c;
  if (id == ~std::uint32_t{0}) {
    id = static_cast<std::uint32_t>(label_sets_.size());
    label_sets_.push_back(labels_scratch_);
    candidates.push_back(id);
  }
  ++label_memo_entries_[side];
  bucket.push_back({label_key_, id});
  return id;
}

// ------------------------------------------------------------ label-only inputs

void ChoiceReducer::polarity_rec(FormulaId r, bool negated, std::vector<std::uint8_t>& seen_pos,
                                 std::vector<std::uint8_t>& seen_neg, std::vector<LabelVar>& out) {
  const FormulaStore& store = eval_.residuals();
  const auto& n = store.node(r);
  switch (n.op) {
    case Op::False:
    case Op::True: return;
    case Op::Var: {
      auto it = std::find_if(out.begin(), out.end(), [&](const LabelVar& l) { return l.var == n.var; });
      if (it == out.end()) it = out.insert(out.end(), {n.var, 0});
      it->polarity |= negated ? 2 : 1;
      return;
    }
    case Op::Not: polarity_rec(store.children(r)[0], !negated, seen_pos, seen_neg, out); return;
    case Op::And:
    case Op::Or: {
      // A node seen already with this parity adds nothing (the residual is a DAG).
      auto& seen = negated ? seen_neg : seen_pos;
      if (r < seen.size() && seen[r]) return;
      if (r >= seen.size()) seen.resize(r + 1, 0);
      seen[r] = 1;
      for (FormulaId k : store.children(r)) polarity_rec(k, negated, seen_pos, seen_neg, out);
      return;
    }
    case Op::Xor:
      // Not monotone: both polarities.
      for (FormulaId k : store.children(r)) {
        polarity_rec(k, false, seen_pos, seen_neg, out);
        polarity_rec(k, true, seen_pos, seen_neg, out);
      }
      return;
  }
}

const std::vector<ChoiceReducer::LabelVar>& ChoiceReducer::polarity(FormulaId residual) {
  auto it = polarity_.find(residual);
  if (it != polarity_.end()) return it->second;
  std::vector<LabelVar> out;
  std::vector<std::uint8_t> seen_pos, seen_neg;
  polarity_rec(residual, false, seen_pos, seen_neg, out);
  return polarity_.emplace(residual, std::move(out)).first->second;
}

// Leaf label vectors as two bit planes per NW = ⌈n / 64⌉ words: value ≥ 1,
// value 2 (the values are ordered 0 < 1 < 2, and a leaf's are 0 or 1 unless
// a label reads a variable the search does not assign).
bool ChoiceReducer::env_at_least(const Word* a, const Word* b) const {
  const std::size_t nw = label_guarantees_.size();
  for (std::size_t w = 0; w < nw; ++w) {
    // Guarantees: a's ⊆ b's (a ≤ b). Assumptions: a's ⊇ b's (a ≥ b).
    const Word a1 = a[w], a2 = a[nw + w], b1 = b[w], b2 = b[nw + w];
    if ((label_guarantees_[w] & ((a1 & ~b1) | (a2 & ~b2))) | (label_assumptions_[w] & ((b1 & ~a1) | (b2 & ~a2))))
      return false;
  }
  return true;
}

void ChoiceReducer::add_leaf(const std::vector<std::uint8_t>& state, const std::vector<Word>& value) {
  const std::size_t n = state.size(), nw = label_guarantees_.size(), size = 2 * nw;
  ++*count_leaves_;
  if (++search_leaves_ * W_ * sizeof(Word) > ctx_.budget / 4)
    throw_resource_error("one state has more than " + std::to_string(search_leaves_) +
                         " moves, past the memory budget of " + format_bytes(ctx_.budget) + " (--max-memory)");
  Word* planes = leaf_scratch_.data();
  std::fill_n(planes, size, Word{0});
  for (std::size_t i = 0; i < n; ++i) {
    if (state[i] >= 1) planes[i / 64] |= Word{1} << (i % 64);
    if (state[i] == 2) planes[nw + i / 64] |= Word{1} << (i % 64);
  }
  const std::size_t kept = leaf_values_.size() / W_;
  if (kept >= kMaxAntichain) {
    leaf_labels_.insert(leaf_labels_.end(), planes, planes + size);
    for (std::size_t w = 0; w < W_; ++w) leaf_values_.push_back(value[w] & search_mask_[w]);
    return;
  }
  for (std::size_t k = 0; k < kept; ++k)
    if (env_at_least(leaf_labels_.data() + k * size, planes)) {
      ++*count_dropped_;
      return;
    }
  // Remove the leaves the new one beats, then add it.
  std::size_t out = 0;
  for (std::size_t k = 0; k < kept; ++k) {
    if (env_at_least(planes, leaf_labels_.data() + k * size)) {
      ++*count_dropped_;
      continue;
    }
    if (out != k) {
      std::copy_n(leaf_labels_.begin() + std::ptrdiff_t(k * size), size, leaf_labels_.begin() + std::ptrdiff_t(out * size));
      std::copy_n(leaf_values_.begin() + std::ptrdiff_t(k * W_), W_, leaf_values_.begin() + std::ptrdiff_t(out * W_));
    }
    ++out;
  }
  leaf_labels_.resize(out * size);
  leaf_values_.resize(out * W_);
  leaf_labels_.insert(leaf_labels_.end(), planes, planes + size);
  for (std::size_t w = 0; w < W_; ++w) leaf_values_.push_back(value[w] & search_mask_[w]);
}

// Label i's value under the partial assignment (0, 1, 2 unknown): a label
// that is one literal (the mailbot's "letter i is not held" in every
// region but its office) is read off the assignment, others are evaluated.
std::uint8_t ChoiceReducer::evaluate_label(std::size_t i, const Word* assigned, const Word* value) const {
  const LabelLiteral l = label_literals_[i];
  if (l.var == kNoLiteral) {
    if (const std::uint8_t kind = label_clause_[i]; kind != kNotClause) {
      // Kleene's three values on whole words: a literal true under the
      // assignment decides an Or (a false one an And); else it is open
      // while one of its variables is unassigned.
      const Word* pos = clause_masks_.data() + 2 * W_ * i;
      const Word* neg = pos + W_;
      Word decided = 0, open = 0;
      for (std::size_t w = 0; w < W_; ++w) {
        const Word on = kind == kOrClause ? value[w] : ~value[w];
        decided |= assigned[w] & ((on & pos[w]) | (~on & neg[w]));
        open |= (pos[w] | neg[w]) & ~assigned[w];
      }
      if (decided) return kind == kOrClause ? 1 : 0;
      if (open) return 2;
      return kind == kOrClause ? 0 : 1;
    }
    return label_programs_[i]->evaluate3(assigned, value);
  }
  if (!bit(assigned, l.var)) return 2;
  return static_cast<std::uint8_t>(bit(value, l.var) ^ l.negated);
}

// state[i]: label i's value under the partial assignment (0, 1, 2 unknown).
// `changed`: the inputs assigned since the labels were last evaluated
// (empty: evaluate every open label).
void ChoiceReducer::search(std::vector<Word>& assigned, std::vector<Word>& value, std::vector<std::uint8_t>& state,
                           std::vector<VarId>& changed, std::size_t depth) {
  const std::size_t n = state.size();
  for (;;) {
    // Evaluate the open labels that read a changed input.
    if (changed.empty()) {
      for (std::size_t i = 0; i < n; ++i)
        if (state[i] == 2) state[i] = evaluate_label(i, assigned.data(), value.data());
    } else {
      ++stamp_;
      for (VarId v : changed)
        for (std::uint32_t i : labels_of_var_[v])
          if (state[i] == 2 && label_stamp_[i] != stamp_) {
            label_stamp_[i] = stamp_;
            state[i] = evaluate_label(i, assigned.data(), value.data());
          }
      changed.clear();
    }
    // The unassigned inputs that only one value can hurt the system by in
    // every open label that reads them (hurt_masks_): fixed to it, on words.
    {
      Word* const h0 = hurt_scratch_.data();
      Word* const h1 = h0 + W_;
      std::fill_n(h0, 2 * W_, Word{0});
      // The open labels' masks or-ed as one run of 2·W_ words (h0 then h1,
      // as each label's masks lie), the assigned inputs cleared once after.
      const std::size_t size = 2 * W_;
      for (std::size_t i = 0; i < n; ++i) {
        if (state[i] != 2) continue;
        const Word* m = hurt_masks_.data() + size * i;
        for (std::size_t w = 0; w < size; ++w) h0[w] |= m[w];
      }
      for (std::size_t w = 0; w < W_; ++w) h0[w] &= ~assigned[w], h1[w] &= ~assigned[w];
      bool open = false;
      for (std::size_t w = 0; w < W_; ++w) {
        open = open || (h0[w] | h1[w]) != 0;
        for (Word fix = h0[w] ^ h1[w]; fix; fix &= fix - 1) {
          const auto v = static_cast<VarId>(64 * w + static_cast<std::size_t>(std::countr_zero(fix)));
          assigned[w] |= Word{1} << (v % 64);
          if ((h1[w] >> (v % 64)) & 1u) value[w] |= Word{1} << (v % 64);
          changed.push_back(v);
          ++*count_fixed_;
        }
      }
      if (!open) {
        add_leaf(state, value);
        return;
      }
      if (!changed.empty()) continue;
    }
    // Every unassigned input read helps one label and hurts another: branch
    // on the one the open labels read most (the first of them in label order).
    touched_.clear();
    for (std::size_t i = 0; i < n; ++i) {
      if (state[i] != 2) continue;
      for (const LabelVar& l : *label_vars_[i])
        if (!bit(assigned.data(), l.var) && reads_[l.var]++ == 0) touched_.push_back(l.var);
    }
    VarId best = touched_[0];
    for (VarId v : touched_)
      if (reads_[v] > reads_[best]) best = v;
    for (VarId v : touched_) reads_[v] = 0;
    if (frames_.size() <= depth) {
      // A branch may fix every other search variable at once (the mailbot:
      // a letter held settles the patrol goals, and then each other letter).
      frames_.emplace_back().changed.reserve(search_vars_->size());
    }
    SearchFrame& f = frames_[depth];
    for (int b = 0; b < 2; ++b) {
      f.assigned = assigned;
      f.value = value;
      f.state = state;
      f.changed.assign(1, best);
      f.assigned[best / 64] |= Word{1} << (best % 64);
      if (b) f.value[best / 64] |= Word{1} << (best % 64);
      search(f.assigned, f.value, f.state, f.changed, depth + 1);
    }
    return;
  }
}

// labels: per distinct label, its residual and its side for the search's
// order (2 entries each); constants are left out: they are equal on every
// leaf. The search is written for the environment: it fixes a variable to
// the value that can only hurt the system and keeps the leaves no other
// beats for the environment (⊑). The system's search over the label-only
// outputs is the same search with every label's side flipped (a guarantee
// given as an assumption and conversely): it then fixes an output to the
// value that can only help the system, and keeps the leaves no other
// beats for the system. The memo key ends with the side.
const std::vector<Word>& ChoiceReducer::survivors(const std::vector<FormulaId>& labels, Side side) {
  search_vars_ = side == kInputs ? &ctx_.label_only : &ctx_.label_only_outputs;
  search_mask_ = side == kInputs ? ctx_.label_only_mask.data() : ctx_.label_only_output_mask.data();
  count_leaves_ = side == kInputs ? &counts_.leaves : &counts_.output_leaves;
  count_fixed_ = side == kInputs ? &counts_.inputs_fixed : &counts_.outputs_fixed;
  count_dropped_ = side == kInputs ? &counts_.assignments_dropped : &counts_.output_assignments_dropped;
  auto it = survivor_memo_.find(labels);
  if (it != survivor_memo_.end()) return it->second;
  if (memo_bytes_ > kMemoBytes) {
    survivor_memo_.clear();
    memo_bytes_ = 0;
  }
  const std::size_t n = (labels.size() - 1) / 2;
  label_programs_.resize(n);
  label_env_.resize(n);
  label_vars_.resize(n);
  label_stamp_.assign(n, 0);
  stamp_ = 0;
  if (labels_of_var_.size() != ctx_.num_vars) labels_of_var_.resize(ctx_.num_vars);
  for (VarId v : *search_vars_) labels_of_var_[v].clear();
  reads_.assign(ctx_.num_vars, 0);
  label_literals_.assign(n, LabelLiteral{});
  label_clause_.assign(n, kNotClause);
  clause_masks_.assign(2 * W_ * n, 0);
  hurt_masks_.assign(2 * W_ * n, 0);
  hurt_scratch_.assign(2 * W_, 0);
  label_guarantees_.assign((n + 63) / 64, 0);
  label_assumptions_.assign((n + 63) / 64, 0);
  leaf_scratch_.assign(2 * ((n + 63) / 64), 0);
  for (std::size_t i = 0; i < n; ++i) {
    label_env_[i] = labels[2 * i + 1] != 0;
    (label_env_[i] ? label_assumptions_ : label_guarantees_)[i / 64] |= Word{1} << (i % 64);
    {
      const FormulaStore& store = eval_.residuals();
      FormulaId r = labels[2 * i];
      bool negated = false;
      if (store.node(r).op == Op::Not) {
        r = store.children(r)[0];
        negated = true;
      }
      if (store.node(r).op == Op::Var) label_literals_[i] = {store.node(r).var, negated};
    }
    // A literal is read off the assignment (evaluate_label): no program;
    // nor a flat clause, read off on words.
    label_clause_[i] = kNotClause;
    if (label_literals_[i].var == kNoLiteral) {
      const FormulaStore& store = eval_.residuals();
      const auto& node = store.node(labels[2 * i]);
      if (node.op == Op::Or || node.op == Op::And) {
        Word* pos = clause_masks_.data() + 2 * W_ * i;
        Word* neg = pos + W_;
        bool flat = true;
        for (FormulaId c : store.children(labels[2 * i])) {
          bool negated = false;
          if (store.node(c).op == Op::Not) c = store.children(c)[0], negated = true;
          if (store.node(c).op != Op::Var) {
            flat = false;
            break;
          }
          const VarId v = store.node(c).var;
          (negated ? neg : pos)[v / 64] |= Word{1} << (v % 64);
        }
        if (flat) label_clause_[i] = node.op == Op::Or ? kOrClause : kAndClause;
      }
    }
    label_programs_[i] = label_literals_[i].var == kNoLiteral && label_clause_[i] == kNotClause
                             ? &eval_.program(labels[2 * i])
                             : nullptr;
    label_vars_[i] = &polarity(labels[2 * i]);
    for (const LabelVar& l : *label_vars_[i]) {
      labels_of_var_[l.var].push_back(static_cast<std::uint32_t>(i));
      // A guarantee read positively is hurt by 0; an assumption read positively by 1.
      Word* hurt0 = hurt_masks_.data() + 2 * W_ * i;
      Word* hurt1 = hurt0 + W_;
      if (l.polarity & 1) (label_env_[i] ? hurt1 : hurt0)[l.var / 64] |= Word{1} << (l.var % 64);
      if (l.polarity & 2) (label_env_[i] ? hurt0 : hurt1)[l.var / 64] |= Word{1} << (l.var % 64);
    }
  }
  std::vector<std::uint8_t> state(n, 2);
  leaf_labels_.clear();
  leaf_values_.clear();
  search_leaves_ = 0;
  std::vector<Word> assigned(W_, 0), value(W_, 0);
  std::vector<VarId> changed;
  search(assigned, value, state, changed, 0);
  memo_bytes_ += (labels.size() * sizeof(FormulaId) + leaf_values_.size() * sizeof(Word)) * 2 + 64;
  return survivor_memo_.emplace(labels, leaf_values_).first->second;
}

void ChoiceReducer::expand_label_only(const Word* key, BundleMoves& out) {
  if (ctx_.label_only.empty()) return;
  if (!out.lists.empty()) throw Error(ErrorKind::Internal, "enumerator: label-only inputs with shared lists");
  std::vector<Word>& batch = batch_scratch_;
  std::vector<std::uint32_t>& ends = ends_scratch_;
  batch.clear();
  ends.clear();
  std::vector<std::pair<FormulaId, FormulaId>> pairs;
  std::vector<FormulaId> labels;
  std::size_t begin = 0;
  origin_.clear();
  trim_label_memos();
  std::vector<std::uint32_t> ids;
  for (const std::uint32_t& end : out.ends) {
    // A label is a position of the vector ⊑ compares: two with the same
    // residual and side agree on every assignment, and a constant agrees
    // across all of them, so neither changes which assignments survive.
    // The union is memoised on the successors' label-set ids: the mailbot
    // on 1,000 regions has 67 labels per successor and a few dozen sets.
    ids.clear();
    for (std::size_t i = begin; i < end; ++i) ids.push_back(successor_labels(key, out.batch.data() + i * W_, kInputs));
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    std::uint64_t ids_hash = ids.size();
    for (std::uint32_t id : ids) ids_hash = mix(ids_hash ^ id);
    auto& bucket = move_labels_[ids_hash];
    const std::vector<FormulaId>* found = nullptr;
    for (const auto& [k, l] : bucket)
      if (k == ids) found = &l;
    if (!found) {
      pairs.clear();
      for (std::uint32_t id : ids) pairs.insert(pairs.end(), label_sets_[id].begin(), label_sets_[id].end());
      std::sort(pairs.begin(), pairs.end());
      pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
      labels.clear();
      for (const auto& [r, env] : pairs) labels.push_back(r), labels.push_back(env);
      labels.push_back(kInputs);
      bucket.push_back({ids, labels});
      found = &bucket.back().second;
    }
    const std::vector<Word>& assignments = survivors(*found, kInputs);
    const std::size_t count = assignments.size() / W_;
    const std::size_t successors = end - begin;
    if ((batch.size() + count * successors * W_) * sizeof(Word) > ctx_.budget / 4)
      throw_resource_error("one state has more than " + std::to_string(batch.size() / W_ + count * successors) +
                           " successors, past the memory budget of " + format_bytes(ctx_.budget) +
                           " (--max-memory)");
    for (std::size_t a = 0; a < count; ++a) {
      const Word* bits = assignments.data() + a * W_;
      for (std::size_t i = begin; i < end; ++i) {
        const Word* t = out.batch.data() + i * W_;
        for (std::size_t w = 0; w < W_; ++w) batch.push_back(t[w] | bits[w]);
      }
      ends.push_back(static_cast<std::uint32_t>(batch.size() / W_));
      origin_.push_back(static_cast<std::uint32_t>(&end - out.ends.data()));
    }
    begin = end;
  }
  out.batch.swap(batch);
  out.ends.swap(ends);
}

// ------------------------------------------------------------ label-only outputs

void ChoiceReducer::expand_label_only_outputs(const Word* key, BundleMoves& out) {
  if (ctx_.label_only_outputs.empty()) return;
  if (!out.lists.empty()) throw Error(ErrorKind::Internal, "enumerator: label-only outputs with shared lists");
  std::vector<Word>& batch = batch_scratch_;
  std::vector<std::uint32_t>& ends = ends_scratch_;
  batch.clear();
  ends.clear();
  trim_label_memos();
  std::vector<FormulaId> labels;
  std::size_t begin = 0;
  for (const std::uint32_t& end : out.ends) {
    for (std::size_t i = begin; i < end; ++i) {
      const Word* t = out.batch.data() + i * W_;
      // Each successor's own search: its survivors share its other values,
      // so the same key. Sides flipped (see survivors()): the system's order.
      const auto& found = label_sets_[successor_labels(key, t, kOutputs)];
      labels.clear();
      for (const auto& [r, env] : found) labels.push_back(r), labels.push_back(env ^ 1u);
      labels.push_back(kOutputs);
      const std::vector<Word>& assignments = survivors(labels, kOutputs);
      const std::size_t count = assignments.size() / W_;
      if ((batch.size() + count * W_) * sizeof(Word) > ctx_.budget / 4)
        throw_resource_error("one state has more than " + std::to_string(batch.size() / W_ + count) +
                             " successors, past the memory budget of " + format_bytes(ctx_.budget) +
                             " (--max-memory)");
      for (std::size_t a = 0; a < count; ++a) {
        const Word* bits = assignments.data() + a * W_;
        for (std::size_t w = 0; w < W_; ++w) batch.push_back(t[w] | bits[w]);
      }
    }
    ends.push_back(static_cast<std::uint32_t>(batch.size() / W_));
    begin = end;
  }
  out.batch.swap(batch);
  out.ends.swap(ends);
}

// ------------------------------------------------------------ identical and dominated choices

bool ChoiceReducer::env_at_least_goals(const std::uint8_t* a, const std::uint8_t* b) const {
  for (std::size_t g = 0; g < G_; ++g)
    if (ctx_.liveness[g].env ? a[g] < b[g] : a[g] > b[g]) return false;
  return true;
}

// A formula as a disjunction of cubes when it is one: a literal, a cube
// (an And of literals), or an Or of literals and cubes (the mailbot's
// "letter i → at its office" and "no letter → at a patrol room"). Reads a
// variable's value as the program does (primes aside: on the successor).
ChoiceReducer::Cubes ChoiceReducer::cubes_of(const FormulaStore& store, FormulaId r) const {
  Cubes out;
  auto literal = [&](FormulaId f, Word* pos, Word* neg) {
    bool negated = false;
    if (store.node(f).op == Op::Not) f = store.children(f)[0], negated = true;
    if (store.node(f).op != Op::Var) return false;
    const VarId v = store.node(f).var;
    (negated ? neg : pos)[v / 64] |= Word{1} << (v % 64);
    return true;
  };
  auto cube = [&](FormulaId f) {
    const std::size_t at = out.masks.size();
    out.masks.resize(at + 2 * W_, 0);
    Word* pos = out.masks.data() + at;
    Word* neg = pos + W_;
    if (store.node(f).op == Op::True) return true;  // the empty cube
    if (store.node(f).op != Op::And) return literal(f, pos, neg);
    for (FormulaId k : store.children(f))
      if (!literal(k, pos, neg)) return false;
    return true;
  };
  const Op op = store.node(r).op;
  if (op == Op::False) out.dnf = true;  // no cube
  else if (op == Op::Or) {
    out.dnf = true;
    for (FormulaId k : store.children(r)) out.dnf = out.dnf && cube(k);
  } else {
    out.dnf = cube(r);
  }
  if (!out.dnf) out.masks.clear();
  return out;
}

std::uint8_t ChoiceReducer::holds(const Cubes& c, const Word* t) const {
  for (std::size_t at = 0; at < c.masks.size(); at += 2 * W_) {
    const Word* pos = c.masks.data() + at;
    const Word* neg = pos + W_;
    Word miss = 0;
    for (std::size_t w = 0; w < W_; ++w) miss |= (pos[w] & ~t[w]) | (neg[w] & t[w]);
    if (!miss) return 1;
  }
  return 0;
}

std::uint32_t ChoiceReducer::state_label_row(const Word* t) {
  if (G_ == 0) return 0;  // no labels: every successor's (empty) labels are equal
  state_key_scratch_.resize(W_);
  for (std::size_t w = 0; w < W_; ++w) state_key_scratch_[w] = t[w] & state_read_mask_[w];
  const std::uint64_t h = hash_key(state_key_scratch_.data(), W_);
  auto& rows = state_label_index_[h];
  for (std::uint32_t r : rows)
    if (std::equal(state_key_scratch_.begin(), state_key_scratch_.end(), state_label_keys_.begin() + std::ptrdiff_t(r * W_)))
      return r;
  const auto r = static_cast<std::uint32_t>(state_label_rows_.size() / std::max<std::size_t>(G_, 1));
  state_label_keys_.insert(state_label_keys_.end(), state_key_scratch_.begin(), state_key_scratch_.end());
  // The programs read t itself: masked-off bits are ones they do not read.
  for (std::size_t g = 0; g < G_; ++g)
    state_label_rows_.push_back(ctx_.liveness[g].edge        ? 0
                                : state_cubes_[g].dnf       ? holds(state_cubes_[g], t)
                                                            : state_programs_[g]->evaluate(t));
  rows.push_back(r);
  return r;
}

void ChoiceReducer::label_successor(const Word* /*key*/, const BundleMoves& out, std::size_t i,
                                    std::size_t label_words, std::uint8_t* dst) {
  const std::size_t r = state_label_row(out.batch.data() + i * W_);  // may grow the rows: first
  const std::uint8_t* state = state_label_rows_.data() + r * G_;
  for (std::size_t g = 0; g < G_; ++g) {
    const auto& l = ctx_.liveness[g];
    dst[g] = l.edge ? bit(out.edge_labels.data() + l.edge_index * label_words, i) : state[g];
  }
}

// Whether choice c dominates choice d (see the header): successor i's G_
// label values are at labels + row[i] * G_ (equal rows: equal labels).
bool ChoiceReducer::dominates(std::size_t c, std::size_t d, const Word* /*key*/, const BundleMoves& out,
                              const std::uint64_t* key_hashes, const std::uint8_t* labels,
                              const std::vector<std::uint32_t>& row) {
  const std::size_t cb = c ? out.ends[c - 1] : 0, ce = out.ends[c];
  const std::size_t db = d ? out.ends[d - 1] : 0, de = out.ends[d];
  for (std::size_t t = cb; t < ce; ++t) {
    bool answered = false;
    for (std::size_t u = db; u < de && !answered; ++u) {
      if (key_hashes[t] != key_hashes[u]) continue;
      const Word* a = out.batch.data() + t * W_;
      const Word* b = out.batch.data() + u * W_;
      bool same_key = true;
      for (std::size_t w = 0; w < W_ && same_key; ++w) same_key = ((a[w] ^ b[w]) & ctx_.key_mask[w]) == 0;
      answered = same_key && (row[t] == row[u] ||
                              env_at_least_goals(labels + std::size_t{row[t]} * G_, labels + std::size_t{row[u]} * G_));
    }
    if (!answered) return false;
  }
  return true;
}

void ChoiceReducer::drop_choices(const Word* key, BundleMoves& out) {
  const std::size_t num = out.ends.size();
  if (num < 2) return;
  if (!out.lists.empty()) {
    drop_repeated_lists(out);
    return;
  }
  std::vector<char>& keep = keep_scratch_;
  keep.assign(num, 1);
  auto range = [&](std::size_t c) {
    return std::pair<std::size_t, std::size_t>{c ? out.ends[c - 1] : 0, out.ends[c]};
  };
  const std::size_t n = out.batch.size() / W_, label_words = (n + 63) / 64;
  const std::size_t num_edge_goals = ctx_.edge_goals.size();
  // Identical choices: the same successors in the same order, the same
  // edge labels. Choices are sorted by a signature of their successors (a
  // hash of their words, which lie in one run: equal choices have equal
  // signatures, and same() decides), then each is compared with the
  // earlier distinct choices of its signature. The labels stay out of the
  // signature: within a bundle they are a function of the successor
  // (merged states keep every variable an edge goal reads), and gathering
  // their bits per successor was 9 M of networks' 280 M instructions.
  std::vector<std::pair<std::uint64_t, std::uint32_t>>& by_sig = choice_order_;
  by_sig.clear();
  for (std::size_t c = 0; c < num; ++c) {
    const auto [b, e] = range(c);
    std::uint64_t h = 0x9e3779b97f4a7c15ull ^ (e - b);
    for (const Word* w = out.batch.data() + b * W_; w != out.batch.data() + e * W_; ++w)
      h = (h ^ *w) * 0xbf58476d1ce4e5b9ull + (h >> 29);
    by_sig.emplace_back(mix(h), static_cast<std::uint32_t>(c));
  }
  std::sort(by_sig.begin(), by_sig.end());
  // A choice's successors are consecutive in the batch and in each goal's
  // labels: compared as one run of words, and 64 label bits at a time.
  auto same = [&](std::size_t c, std::size_t d) {
    const auto [cb, ce] = range(c);
    const auto [db, de] = range(d);
    if (ce - cb != de - db) return false;
    if (!std::equal(out.batch.data() + cb * W_, out.batch.data() + ce * W_, out.batch.data() + db * W_))
      return false;
    for (std::size_t g = 0; g < num_edge_goals; ++g) {
      const Word* labels = out.edge_labels.data() + g * label_words;
      for (std::size_t k = 0; k < ce - cb; k += 64) {
        const std::size_t len = std::min<std::size_t>(64, ce - cb - k);
        if (bits_at(labels, label_words, cb + k, len) != bits_at(labels, label_words, db + k, len)) return false;
      }
    }
    return true;
  };
  std::size_t distinct = num;
  for (std::size_t i = 0, j = 0; i < num; i = j) {
    while (j < num && by_sig[j].first == by_sig[i].first) ++j;
    // Run [i, j) is in choice order; by_sig[i..o) holds its distinct choices so far.
    std::size_t o = i + 1;
    for (std::size_t k = i + 1; k < j; ++k) {
      const std::uint32_t c = by_sig[k].second;
      bool repeated = false;
      for (std::size_t r = i; r < o && !repeated; ++r) repeated = same(c, by_sig[r].second);
      if (repeated) {
        keep[c] = 0;
        ++counts_.identical;
        --distinct;
      } else {
        by_sig[o++].second = c;
      }
    }
  }
  // Dominance, among the remaining choices with the same set of successor
  // keys: groups are runs of (hash of that set, choice), sorted. Sorting
  // each choice's keys for that hash was a fifth of networks' and
  // error_resilience's drop_choices, for groups that almost never form, so
  // a summary that equal sets share (the least and the greatest key hash,
  // a bit per key's top six bits) is taken first, in one pass: only the
  // choices whose summary another choice shares can be in a group.
  // The kept choices' successor keys are hashed here, in the bundles that
  // get this far, by hash_key's chain without its final mix: a bijection,
  // which separates no more keys, and one multiply for a one-word key.
  std::vector<std::pair<std::uint64_t, std::uint32_t>>& summaries = key_summaries_;
  summaries.clear();
  std::vector<std::uint64_t>& key_of = successor_keys_;
  if (distinct > 1 && key_of.size() < n) key_of.resize(n);  // only grows: resize() zeroes what it adds
  // Local pointers: a store to key_of could change the others' data for all
  // the compiler knows.
  const Word* const batch = out.batch.data();
  const Word* const key_mask = ctx_.key_mask.data();
  std::uint64_t* const key_at = key_of.data();
  for (std::size_t c = 0; c < num && distinct > 1; ++c) {
    if (!keep[c]) continue;
    const auto [b, e] = range(c);
    std::uint64_t lo = ~std::uint64_t{0}, hi = 0, top = 0;
    for (std::size_t i = b; i < e; ++i) {
      const Word* t = batch + i * W_;
      std::uint64_t k = 0;
      if (W_ == 1) {
        k = (t[0] & key_mask[0]) * 0xbf58476d1ce4e5b9ull;  // the chain's one step from 0
      } else {
        for (std::size_t w = 0; w < W_; ++w) k = (k ^ (t[w] & key_mask[w])) * 0xbf58476d1ce4e5b9ull + (k >> 29);
      }
      key_at[i] = k;
      lo = std::min(lo, k);
      hi = std::max(hi, k);
      top |= std::uint64_t{1} << (k >> 58);
    }
    summaries.emplace_back(mix(mix(lo ^ top) ^ hi), static_cast<std::uint32_t>(c));
  }
  std::sort(summaries.begin(), summaries.end());
  std::vector<std::pair<std::uint64_t, std::uint32_t>>& groups = choice_order_;
  groups.clear();
  std::vector<std::uint64_t>& keys = key_hashes_;
  for (std::size_t s = 0; s < summaries.size(); ++s) {
    const bool shared = (s > 0 && summaries[s - 1].first == summaries[s].first) ||
                        (s + 1 < summaries.size() && summaries[s + 1].first == summaries[s].first);
    if (!shared) continue;
    const std::uint32_t c = summaries[s].second;
    const auto [b, e] = range(c);
    keys.assign(key_of.begin() + std::ptrdiff_t(b), key_of.begin() + std::ptrdiff_t(e));
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    std::uint64_t h = mix(keys.size() + 1);
    for (std::uint64_t k : keys) h = mix(h ^ k);
    groups.emplace_back(h, static_cast<std::uint32_t>(c));
  }
  std::sort(groups.begin(), groups.end());
  // Successors' labels: with no edge goals, each successor's row of the
  // state-label memo; else G_ values per successor in `labels`.
  const bool state_rows = ctx_.edge_goals.empty();
  if (state_label_keys_.size() / std::max<std::size_t>(W_, 1) >= kMaxStateLabelRows) {
    state_label_index_.clear();
    state_label_keys_.clear();
    state_label_rows_.clear();
  }
  std::vector<std::uint8_t> labels;
  std::vector<std::uint32_t> row;
  std::vector<char> labelled;
  const bool have_origin = !ctx_.label_only.empty() && origin_.size() == num;
  std::vector<std::size_t> members;
  for (std::size_t first = 0, last = 0; first < groups.size(); first = last) {
    while (last < groups.size() && groups[last].first == groups[first].first) ++last;
    if (last - first < 2 || last - first > kMaxDominanceGroup) continue;
    members.clear();
    for (std::size_t k = first; k < last; ++k) members.push_back(groups[k].second);
    if (have_origin && std::all_of(members.begin(), members.end(),
                                   [&](std::size_t c) { return origin_[c] == origin_[members[0]]; }))
      continue;
    if (labelled.empty()) {
      if (!state_rows) labels.assign(n * G_, 0);
      row.assign(n, 0);
      labelled.assign(num, 0);
    }
    for (std::size_t c : members) {
      if (labelled[c]) continue;
      labelled[c] = 1;
      const auto [b, e] = range(c);
      for (std::size_t i = b; i < e; ++i) {
        if (state_rows) {
          row[i] = state_label_row(out.batch.data() + i * W_);
        } else {
          row[i] = static_cast<std::uint32_t>(i);
          label_successor(key, out, i, label_words, labels.data() + i * G_);
        }
      }
    }
    // The memo's rows stay put from here on: this bundle adds none.
    const std::uint8_t* label_base = state_rows ? state_label_rows_.data() : labels.data();
    std::vector<std::size_t> kept;
    for (std::size_t c : members) {
      bool beaten = false;
      for (std::size_t d : kept)
        if (dominates(d, c, key, out, key_of.data(), label_base, row)) {
          beaten = true;
          break;
        }
      if (beaten) {
        keep[c] = 0;
        ++counts_.dominated;
        continue;
      }
      std::size_t o = 0;
      for (std::size_t d : kept) {
        if (dominates(c, d, key, out, key_of.data(), label_base, row)) {
          keep[d] = 0;
          ++counts_.dominated;
        } else {
          kept[o++] = d;
        }
      }
      kept.resize(o);
      kept.push_back(c);
    }
  }
  compact(out, keep);
}

// Shared lists: the same list id is the same successor states, and with
// lists there are no edge goals, so the same labels. Ids are dense: a stamp
// per id says whether this bundle has it already (a hash map of the ids, a
// node per choice, was an eighth of the `--free` grid's build).
//
// A repeated list is never in `batch`: a list is fresh (its successors in
// `batch`) only the first time the build meets it, and the bundle met it
// before. So dropping it leaves the successors, and every other choice's
// end, where they are: ends and lists are compacted in place as they are
// read (compact(), for the general case, was a third of CleanRooms'
// drop_choices). A repeated choice with successors (none is) would be kept:
// an identical choice may stay.
void ChoiceReducer::drop_repeated_lists(BundleMoves& out) {
  const std::size_t num = out.ends.size();
  if (++list_epoch_ == 0) {
    std::fill(list_stamp_.begin(), list_stamp_.end(), 0);
    list_epoch_ = 1;
  }
  // Whether the bundle had list `list` (not kNoList) already; from now on it has.
  auto seen = [&](std::uint32_t list) {
    const std::uint32_t id = list & ~kFreshList;
    if (id >= list_stamp_.size()) list_stamp_.resize(std::max<std::size_t>(2 * list_stamp_.size(), id + 1024), 0);
    const bool before = list_stamp_[id] == list_epoch_;
    list_stamp_[id] = list_epoch_;
    return before;
  };
  const ListDropMutation mutation = g_list_drop_mutation.load(std::memory_order_relaxed);
  if (mutation == ListDropMutation::ViaCompact) {
    std::vector<char>& keep = keep_scratch_;
    keep.assign(num, 1);
    bool repeated = false;
    for (std::size_t c = 0; c < num; ++c)
      if (out.lists[c] != kNoList && seen(out.lists[c])) {
        keep[c] = 0;
        ++counts_.identical;
        repeated = true;
      }
    if (repeated) compact(out, keep);
    return;
  }
  // Locals: a store to a stamp could change the lists or ends for all the
  // compiler knows (the same type), and reloading them per choice cost more
  // than compact() saved.
  std::uint32_t* const lists = out.lists.data();
  std::uint32_t* const ends = out.ends.data();
  std::uint32_t* stamp = list_stamp_.data();
  std::size_t stamps = list_stamp_.size();
  const std::uint32_t epoch = list_epoch_;
  std::size_t kept = 0, identical = 0;
  std::uint32_t end_before = 0;  // the end of choice c - 1
  for (std::size_t c = 0; c < num; ++c) {
    const std::uint32_t list = lists[c], end = ends[c];
    if (list != kNoList) {
      const std::uint32_t id = list & ~kFreshList;
      if (id >= stamps) {
        list_stamp_.resize(std::max<std::size_t>(2 * stamps, id + 1024), 0);
        stamp = list_stamp_.data();
        stamps = list_stamp_.size();
      }
      if (stamp[id] == epoch && end == end_before && mutation != ListDropMutation::KeepRepeated) {
        ++identical;
        continue;
      }
      stamp[id] = epoch;
    }
    end_before = end;
    if (kept != c) {
      lists[kept] = list;
      ends[kept] = end;
    }
    ++kept;
  }
  counts_.identical += identical;
  out.lists.resize(kept);
  out.ends.resize(kept);
}

// Keeps the choices with keep[c], rewriting every per-choice and
// per-successor array of `out` consistently.
void ChoiceReducer::compact(BundleMoves& out, const std::vector<char>& keep) {
  const std::size_t num = out.ends.size();
  if (std::all_of(keep.begin(), keep.end(), [](char k) { return k != 0; })) return;
  const std::size_t n = out.batch.size() / W_, label_words = (n + 63) / 64;
  const std::size_t goals = ctx_.edge_goals.size();
  // Kept choices and successors keep their order, so each lands at or
  // before where it was: the arrays are compacted in place (seven new
  // arrays per call, and their frees, were 2 % of networks' solve), the
  // labels, whose rows shrink, through a scratch row set.
  std::vector<std::uint32_t>& kept_successors = kept_successors_;
  kept_successors.clear();
  std::size_t begin = 0, at = 0, kept = 0;
  for (std::size_t c = 0; c < num; ++c) {
    const std::size_t end = out.ends[c];
    if (keep[c]) {
      for (std::size_t i = begin; i < end; ++i) kept_successors.push_back(static_cast<std::uint32_t>(i));
      at += end - begin;
      out.ends[kept] = static_cast<std::uint32_t>(at);
      if (!out.lists.empty()) out.lists[kept] = out.lists[c];
      ++kept;
    }
    begin = end;
  }
  out.ends.resize(kept);
  if (!out.lists.empty()) out.lists.resize(kept);
  const std::size_t m = kept_successors.size(), kept_words = (m + 63) / 64;
  std::vector<Word>& labels = kept_labels_;
  labels.assign(goals * kept_words, 0);
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t i = kept_successors[k];
    for (std::size_t g = 0; g < goals; ++g)
      if (bit(out.edge_labels.data() + g * label_words, i)) labels[g * kept_words + k / 64] |= Word{1} << (k % 64);
    if (i == k) continue;
    std::copy_n(out.batch.data() + i * W_, W_, out.batch.data() + k * W_);
  }
  out.batch.resize(m * W_);
  out.edge_labels.swap(labels);
}

}  // namespace gr1x::enumeration
