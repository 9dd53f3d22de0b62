// PartialEvaluator: residuals of formulas on known current values (see
// enumerate_partial_eval.hpp). Runs on whichever thread holds the Producer.
#include "enumerate_partial_eval.hpp"

#include <algorithm>
#if defined(__BMI2__)
#include <immintrin.h>
#endif
#include <bit>
#include <span>
#include <utility>

#include "enumerate_key_index.hpp"

namespace gr1x::enumeration {

namespace {
// Conjuncts reading at most this many current variables have their residuals memoised.
constexpr std::size_t kMemoSupport = 12;

// The bits of v under mask, packed in mask's order.
inline std::size_t gather(Word v, Word mask) {
#if defined(__BMI2__)
  return static_cast<std::size_t>(_pext_u64(v, mask));
#else
  return gather_portable(v, mask);
#endif
}
}  // namespace

PartialEvaluator::PartialEvaluator(const EnumerationContext& ctx, const PieceCache* reuse)
    : ctx_(ctx), compiler_(residuals_, ctx.num_vars) {
  if (reuse) {
    reuse_ = std::make_unique<PieceReuse>(*reuse, ctx.spec, residuals_);
    if (reuse_->usable()) compiler_.set_source(reuse_.get());
  }
  memo_stamp_.assign(ctx.store.size(), 0);
  memo_value_.assign(ctx.store.size(), 0);
  next_only_residual_.assign(ctx.store.size(), kNotCached);
  reads_current_.assign(ctx.store.size(), 0);
  reads_next_.assign(ctx.store.size(), 0);
  supports_.assign(ctx.store.size(), NodeSupport{});
  for (auto [index, always] : {std::pair{&ctx.env_index, &env_always_}, std::pair{&ctx.sys_index, &sys_always_}}) {
    always->bits.assign((std::max(ctx.env_conjuncts.size(), ctx.sys_conjuncts.size()) + 63) / 64, 0);
    for (std::size_t i : index->always) {
      if (!always->bits[i / 64]) always->words.push_back(i / 64);
      always->bits[i / 64] |= Word{1} << (i % 64);
    }
  }
  active_.assign(env_always_.bits.size(), 0);
  conjunct_tables_.resize(ctx.env_conjuncts.size() + ctx.sys_conjuncts.size());
  make_runs(ctx.env_conjuncts, ctx.env_index, env_always_, env_runs_);
  make_runs(ctx.sys_conjuncts, ctx.sys_index, sys_always_, sys_runs_);
}

void PartialEvaluator::make_runs(const std::vector<Conjunct>& list, const DynamicIndex& index,
                                 const AlwaysBits& always, ListRuns& out) {
  auto next_dynamic = [&](std::size_t i) {
    while (i < list.size() && list[i].current.empty()) ++i;
    return i;
  };
  for (std::size_t i = next_dynamic(0); i < list.size();) {
    const std::uint32_t word = list[i].current.front() / 64;
    Word mask = 0;
    std::size_t end = i, size = 0;
    for (; end < list.size(); end = next_dynamic(end + 1), ++size) {
      Word grown = mask;
      bool one_word = true;
      for (VarId v : list[end].current) {
        one_word = one_word && v / 64 == word;
        grown |= Word{1} << (v % 64);
      }
      if (!one_word || std::size_t(std::popcount(grown)) > kRunVars) break;
      mask = grown;
    }
    if (size < 2) {
      i = size == 0 ? next_dynamic(i + 1) : end;
      continue;
    }
    if (run_entries_.size() + (std::size_t{1} << std::popcount(mask)) > kRunEntries) break;
    if (out.runs.empty()) {
      out.runs.reserve((list.size() - i) / 2 + 1);
      out.run_at.assign(list.size(), kNoRun);
      out.always.bits = always.bits;
    }
    ConjunctRun run;
    run.by_trigger = true;
    for (std::size_t k = i; k < end; k = next_dynamic(k + 1))
      run.by_trigger = run.by_trigger && list[k].has_trigger && list[k].trigger_value;
    run.word = word;
    run.mask = mask;
    run.first = static_cast<std::uint32_t>(i);
    run.end = static_cast<std::uint32_t>(end);
    run.entries = static_cast<std::uint32_t>(run_entries_.size());
    run_entries_.resize(run_entries_.size() + (std::size_t{1} << std::popcount(mask)));
    for (std::size_t k = i; k < end; k = next_dynamic(k + 1)) {
      out.run_at[k] = static_cast<std::uint32_t>(out.runs.size());
      out.always.bits[k / 64] &= ~(Word{1} << (k % 64));
    }
    if (!run.by_trigger) out.always.bits[i / 64] |= Word{1} << (i % 64);
    out.runs.push_back(run);
    i = end;
  }
  if (out.runs.empty()) return;
  // The conjuncts outside runs, and with `heads` the heads of the runs
  // activated by triggers for their members in `conjuncts` (a run's
  // members are consecutive in the increasing list).
  auto rest = [&](const std::vector<std::size_t>& conjuncts, bool heads) {
    constexpr std::size_t kNone = ~std::size_t{0};
    auto entry = [&](std::size_t i) {
      if (out.run_at[i] == kNoRun) return i;
      const ConjunctRun& run = out.runs[out.run_at[i]];
      return heads && run.by_trigger ? std::size_t{run.first} : kNone;
    };
    std::vector<std::size_t> kept;
    std::size_t n = 0;
    for (std::size_t i : conjuncts) n += entry(i) != kNone;
    if (n == 0) return kept;
    kept.reserve(n);
    for (std::size_t i : conjuncts)
      if (const std::size_t e = entry(i); e != kNone && (kept.empty() || kept.back() != e)) kept.push_back(e);
    return kept;
  };
  out.rest.one_mask.assign(index.one_mask.size(), 0);
  out.rest.on_one.resize(index.on_one.size());
  for (std::size_t v = 0; v < index.on_one.size(); ++v) {
    out.rest.on_one[v] = rest(index.on_one[v], true);
    if (!out.rest.on_one[v].empty()) out.rest.one_mask[v / 64] |= Word{1} << (v % 64);
  }
  out.rest.cube_groups.reserve(index.cube_groups.size());
  for (const auto& group : index.cube_groups) {
    DynamicIndex::CubeGroup kept{group.mask, {}};
    kept.on_value.reserve(group.on_value.size());
    for (const auto& [hash, conjuncts] : group.on_value)
      if (auto left = rest(conjuncts, false); !left.empty()) kept.on_value.emplace(hash, std::move(left));
    if (!kept.on_value.empty()) out.rest.cube_groups.push_back(std::move(kept));
  }
  out.always.words.reserve(out.always.bits.size());
  for (std::size_t w = 0; w < out.always.bits.size(); ++w)
    if (out.always.bits[w]) out.always.words.push_back(w);
}

bool PartialEvaluator::reads_current(FormulaId f) {
  if (reads_current_[f] == 0) {
    const auto& n = ctx_.store.node(f);
    bool reads = n.op == Op::Var && !n.primed;
    if (n.op != Op::Var)
      for (FormulaId k : ctx_.store.children(f)) reads = reads_current(k) || reads;
    reads_current_[f] = reads ? 2 : 1;
  }
  return reads_current_[f] == 2;
}

// The one-word case of node_support(), recursing into itself alone: a
// small frame, so that formulas kMaxDepth deep fit the stack also in the
// sanitizer builds, where node_support()'s frame is several KiB.
const PartialEvaluator::NodeSupport& PartialEvaluator::one_word_support(FormulaId f) {
  if (supports_[f].known) return supports_[f];
  const auto& n = ctx_.store.node(f);
  NodeSupport s;
  s.known = true;
  s.split = supports_[f].split;
  s.plan = supports_[f].plan;
  // The support is the Or of the kids' masks, its variables the mask's
  // bits in order, not a search per variable and a sort per node
  // (water_reservoir's adders: 69 k instructions).
  Word mask = 0;
  if (n.op == Op::Var) {
    if (!n.primed) mask = Word{1} << n.var;
  } else {
    for (FormulaId k : ctx_.store.children(f)) {
      const NodeSupport& ks = one_word_support(k);
      if ((s.wide = ks.wide)) break;
      mask |= ks.mask;
    }
  }
  s.wide = s.wide || std::size_t(std::popcount(mask)) > kSupportMemoVars;
  if (!s.wide) {
    s.first = static_cast<std::uint32_t>(support_vars_.size());
    s.size = static_cast<std::uint8_t>(std::popcount(mask));
    for (Word m = mask; m; m &= m - 1) support_vars_.push_back(static_cast<VarId>(std::countr_zero(m)));
    if (mask) {
      s.word = 0;
      s.mask = mask;
    }
  }
  supports_[f] = s;
  return supports_[f];
}

const PartialEvaluator::NodeSupport& PartialEvaluator::node_support(FormulaId f) {
  if (supports_[f].known) return supports_[f];
  if (ctx_.words == 1) return one_word_support(f);
  const auto& n = ctx_.store.node(f);
  NodeSupport s;
  s.known = true;
  s.split = supports_[f].split;
  s.plan = supports_[f].plan;
  std::array<VarId, kSupportMemoVars> vars{};
  std::size_t count = 0;
  auto add = [&](VarId v) {
    if (std::find(vars.begin(), vars.begin() + std::ptrdiff_t(count), v) != vars.begin() + std::ptrdiff_t(count)) return;
    if (count == kSupportMemoVars) s.wide = true;
    else vars[count++] = v;
  };
  if (n.op == Op::Var) {
    if (!n.primed) add(n.var);
  } else {
    for (FormulaId k : ctx_.store.children(f)) {
      const NodeSupport& ks = node_support(k);
      s.wide = s.wide || ks.wide;
      for (std::size_t i = 0; i < ks.size && !s.wide; ++i) add(support_vars_[ks.first + i]);
      if (s.wide) break;
    }
  }
  if (!s.wide) {
    s.first = static_cast<std::uint32_t>(support_vars_.size());
    s.size = static_cast<std::uint8_t>(count);
    support_vars_.insert(support_vars_.end(), vars.begin(), vars.begin() + std::ptrdiff_t(count));
    const auto sorted = support_vars_.begin() + std::ptrdiff_t(s.first);
    std::sort(sorted, support_vars_.end());
    if (count > 0 && sorted[0] / 64 == support_vars_.back() / 64) {
      s.word = sorted[0] / 64;
      for (std::size_t i = 0; i < count; ++i) s.mask |= Word{1} << (sorted[std::ptrdiff_t(i)] % 64);
    }
  }
  supports_[f] = s;
  return supports_[f];
}

inline std::size_t PartialEvaluator::support_slot(FormulaId f, const Word* current) {
  const NodeSupport& s = supports_[f];
  if (s.table < kNeverTable && s.word != kManyWords) return s.table + gather(current[s.word], s.mask);
  return support_slot_rest(f, current);
}

std::size_t PartialEvaluator::support_slot_rest(FormulaId f, const Word* current) {
  NodeSupport& s = supports_[f];
  // Made on the second visit: a node seen once (a region rule of the
  // 1,000-region mailbot, one bundle each) costs no support and no table.
  if (s.table == kNoTable) {
    s.table = kSeenOnce;
    return kNoSlot;
  }
  if (s.table == kSeenOnce) {
    s.table = kNeverTable;
    const Op op = ctx_.store.node(f).op;
    // Not too: negating is a lookup in the store, dearer than the table.
    if (op != Op::And && op != Op::Or && op != Op::Xor && op != Op::Not) return kNoSlot;
    node_support(f);
    if (s.wide || s.size == 0) return kNoSlot;
    const std::size_t entries = std::size_t{1} << s.size;
    if (support_memo_.size() + entries > kSupportMemoEntries) return kNoSlot;
    s.table = static_cast<std::uint32_t>(support_memo_.size());
    support_memo_.resize(support_memo_.size() + entries, kNotCached);
    if (!reads_next(f)) fill_constant_table(f);
  }
  if (s.table == kNeverTable) return kNoSlot;
  if (s.word != kManyWords) return s.table + gather(current[s.word], s.mask);
  std::size_t bits = 0;
  const VarId* vars = support_vars_.data() + s.first;
  for (std::size_t i = 0; i < s.size; ++i) bits |= std::size_t((current[vars[i] / 64] >> (vars[i] % 64)) & 1u) << i;
  return s.table + bits;
}

bool PartialEvaluator::reads_next(FormulaId f) {
  if (reads_next_[f] == 0) {
    const auto& n = ctx_.store.node(f);
    bool reads = n.op == Op::Var && n.primed;
    if (n.op != Op::Var)
      for (FormulaId k : ctx_.store.children(f)) reads = reads_next(k) || reads;
    reads_next_[f] = reads ? 2 : 1;
  }
  return reads_next_[f] == 2;
}

// A node that reads no next value has a constant residual: its value. Its
// table is filled whole, the node evaluated on all its support's values at
// once (entry j's bit i is the value of its i-th variable, so variable i is
// the word pattern of bit i of the entry index): otherwise each new value
// of a wide adder bit (water_reservoir's level) is a miss that walks down
// its carry chain, node by node, through the store.
void PartialEvaluator::fill_constant_table(FormulaId f) {
  if (fill_stamp_.empty()) {
    fill_stamp_.assign(ctx_.store.size(), 0);
    fill_value_.resize(ctx_.store.size());
  }
  if (++fill_epoch_ == 0) {
    std::fill(fill_stamp_.begin(), fill_stamp_.end(), 0);
    fill_epoch_ = 1;
  }
  ++tables_filled_;
  const NodeSupport& s = supports_[f];
  const TableBits bits = fill_rec(f, support_vars_.data() + s.first, s.size);
  const std::size_t entries = std::size_t{1} << s.size;
  for (std::size_t j = 0; j < entries; ++j)
    support_memo_[s.table + j] = residuals_.constant((bits[j / 64] >> (j % 64)) & 1u);
}

PartialEvaluator::TableBits PartialEvaluator::fill_rec(FormulaId f, const VarId* vars, std::size_t size) {
  if (fill_stamp_[f] == fill_epoch_) return fill_value_[f];
  static constexpr Word kLow[6] = {0xAAAAAAAAAAAAAAAAull, 0xCCCCCCCCCCCCCCCCull, 0xF0F0F0F0F0F0F0F0ull,
                                   0xFF00FF00FF00FF00ull, 0xFFFF0000FFFF0000ull, 0xFFFFFFFF00000000ull};
  const FormulaStore& store = ctx_.store;
  const auto& n = store.node(f);
  TableBits r{};
  switch (n.op) {
    case Op::False: break;
    case Op::True: r.fill(~Word{0}); break;
    case Op::Var: {
      const std::size_t i = static_cast<std::size_t>(std::find(vars, vars + size, n.var) - vars);
      const std::size_t bit = fill_mutation_ && i < 2 ? 1 - i : i;
      for (std::size_t w = 0; w < r.size(); ++w)
        r[w] = bit < 6 ? kLow[bit] : ((w >> (bit - 6)) & 1u) ? ~Word{0} : 0;
      break;
    }
    case Op::Not:
      r = fill_rec(store.children(f)[0], vars, size);
      for (Word& w : r) w = ~w;
      break;
    case Op::And:
    case Op::Or:
    case Op::Xor: {
      if (n.op == Op::And) r.fill(~Word{0});
      for (FormulaId k : store.children(f)) {
        const TableBits b = fill_rec(k, vars, size);
        for (std::size_t w = 0; w < r.size(); ++w)
          r[w] = n.op == Op::And ? r[w] & b[w] : n.op == Op::Or ? r[w] | b[w] : r[w] ^ b[w];
      }
      break;
    }
  }
  fill_stamp_[f] = fill_epoch_;
  fill_value_[f] = r;
  return r;
}

std::uint32_t PartialEvaluator::find_split(FormulaId f) {
  const FormulaStore& store = ctx_.store;
  const auto& n = store.node(f);
  ResidualSplit s;
  if (n.op == Op::Not) {
    const FormulaId g = store.children(f)[0];
    if (supports_[g].split < kFirstSplit) supports_[g].split = find_split(g);
    if (supports_[g].split < kFirstSplit || supports_[g].split == kNotSplit) return supports_[g].split;
    const ResidualSplit& gs = splits_[supports_[g].split - kFirstSplit];
    s.word = gs.word;
    s.mask = gs.mask;
    s.vars = gs.vars;
    s.size = gs.size;
    s.bits = gs.bits;
  } else if ((n.op == Op::And || n.op == Op::Or || n.op == Op::Xor) && reads_next(f)) {
    std::vector<FormulaId>& constants = split_constants_;
    constants.clear();
    bool after_next = false, constant_after_next = false;
    for (FormulaId k : store.children(f)) {
      if (!reads_current(k)) {
        after_next = true;
      } else {
        if (reads_next(k)) return kNotSplit;
        constants.push_back(k);
        constant_after_next = constant_after_next || after_next;
      }
    }
    if (constants.empty() || (n.op == Op::Xor && constants.size() > 1 && constant_after_next)) return kNotSplit;
    // One constant kid with a table (filled whole, its support the same
    // variables in the same order): the selector is read off the table.
    // Until the kid's table is made or refused (its second visit), asked
    // again at the next miss.
    const NodeSupport* single = nullptr;
    if (constants.size() == 1) {
      if (supports_[constants[0]].table == kNoTable || supports_[constants[0]].table == kSeenOnce) return kSplitSeenOnce;
      const NodeSupport& ks = node_support(constants[0]);
      if (!ks.wide && ks.table < kNeverTable) single = &ks;
    }
    // The kids' own supports, when none is wide (no walk of their formulas).
    std::vector<VarId> vars;
    bool wide = false;
    for (FormulaId k : constants) {
      const NodeSupport& ks = node_support(k);
      wide = wide || ks.wide;
      if (!wide) vars.insert(vars.end(), support_vars_.begin() + ks.first, support_vars_.begin() + ks.first + ks.size);
    }
    if (wide) {
      vars = support(store, constants).current;
    } else {
      std::sort(vars.begin(), vars.end());
      vars.erase(std::unique(vars.begin(), vars.end()), vars.end());
    }
    const std::size_t words = std::max<std::size_t>(1, (std::size_t{1} << std::min(vars.size(), kSplitVars)) / 64);
    if (vars.size() > kSplitVars || split_bits_.size() + words > kSplitWords) return kNotSplit;
    s.bits = static_cast<std::uint32_t>(split_bits_.size());
    split_bits_.resize(split_bits_.size() + words, n.op == Op::And ? ~Word{0} : 0);
    if (single) {
      for (std::size_t j = 0; j < (std::size_t{1} << vars.size()); ++j)
        if (support_memo_[single->table + j] == FormulaStore::kTrue) split_bits_[s.bits + j / 64] |= Word{1} << (j % 64);
        else split_bits_[s.bits + j / 64] &= ~(Word{1} << (j % 64));
    } else {
      if (split_stamp_.empty()) {
        split_stamp_.assign(store.size(), 0);
        split_offset_.assign(store.size(), 0);
      }
      if (++split_epoch_ == 0) {
        std::fill(split_stamp_.begin(), split_stamp_.end(), 0);
        split_epoch_ = 1;
      }
      split_arena_.clear();
      for (FormulaId k : constants) {
        const std::size_t at = selector_rec(k, vars, words);
        for (std::size_t w = 0; w < words; ++w) {
          Word& acc = split_bits_[s.bits + w];
          const Word b = split_arena_[at + w];
          acc = n.op == Op::And ? acc & b : n.op == Op::Or ? acc | b : acc ^ b;
        }
      }
    }
    s.vars = static_cast<std::uint32_t>(split_vars_.size());
    s.size = static_cast<std::uint32_t>(vars.size());
    split_vars_.insert(split_vars_.end(), vars.begin(), vars.end());
    if (vars.front() / 64 == vars.back() / 64) {
      s.word = vars.front() / 64;
      for (VarId v : vars) s.mask |= Word{1} << (v % 64);
    }
  } else {
    return kNotSplit;
  }
  splits_.push_back(s);
  return static_cast<std::uint32_t>(splits_.size() - 1) + kFirstSplit;
}

std::size_t PartialEvaluator::selector_rec(FormulaId f, const std::vector<VarId>& vars, std::size_t words) {
  if (split_stamp_[f] == split_epoch_) return split_offset_[f];
  static constexpr Word kLow[6] = {0xAAAAAAAAAAAAAAAAull, 0xCCCCCCCCCCCCCCCCull, 0xF0F0F0F0F0F0F0F0ull,
                                   0xFF00FF00FF00FF00ull, 0xFFFF0000FFFF0000ull, 0xFFFFFFFF00000000ull};
  const FormulaStore& store = ctx_.store;
  const auto& n = store.node(f);
  if (cube_selectors_on_ && (n.op == Op::And || n.op == Op::Or || n.op == Op::Not)) {
    const bool negated = n.op == Op::Not;
    const FormulaId body = negated ? store.children(f)[0] : f;
    const Op body_op = store.node(body).op;
    const std::size_t at = body_op == Op::And || body_op == Op::Or ? cube_selector(body, negated, vars, words) : kNoSlot;
    if (at != kNoSlot) {
      split_stamp_[f] = split_epoch_;
      split_offset_[f] = at;
      return at;
    }
  }
  // Kids first: each appends its block, which moves the arena.
  std::size_t first_kid = 0;
  for (FormulaId k : store.children(f)) {
    const std::size_t at = selector_rec(k, vars, words);
    if (k == store.children(f)[0]) first_kid = at;
  }
  const std::size_t at = split_arena_.size();
  split_arena_.resize(at + words, 0);
  Word* r = split_arena_.data() + at;
  // One loop per operator, without a test per word (13 variables: 128 words).
  switch (n.op) {
    case Op::False: break;
    case Op::True: std::fill(r, r + words, ~Word{0}); break;
    case Op::Var: {
      const std::size_t i = static_cast<std::size_t>(std::lower_bound(vars.begin(), vars.end(), n.var) - vars.begin());
      if (i < 6) std::fill(r, r + words, kLow[i]);
      else
        for (std::size_t w = 0; w < words; ++w) r[w] = Word{0} - ((w >> (i - 6)) & 1u);
      break;
    }
    case Op::Not: {
      const Word* b = split_arena_.data() + first_kid;
      for (std::size_t w = 0; w < words; ++w) r[w] = ~b[w];
      break;
    }
    case Op::And:
      std::copy_n(split_arena_.data() + first_kid, words, r);
      for (FormulaId k : store.children(f).subspan(1)) {
        const Word* b = split_arena_.data() + split_offset_[k];
        for (std::size_t w = 0; w < words; ++w) r[w] &= b[w];
      }
      break;
    case Op::Or:
      for (FormulaId k : store.children(f)) {
        const Word* b = split_arena_.data() + split_offset_[k];
        for (std::size_t w = 0; w < words; ++w) r[w] |= b[w];
      }
      break;
    case Op::Xor:
      for (FormulaId k : store.children(f)) {
        const Word* b = split_arena_.data() + split_offset_[k];
        for (std::size_t w = 0; w < words; ++w) r[w] ^= b[w];
      }
      break;
  }
  split_stamp_[f] = split_epoch_;
  split_offset_[f] = at;
  return at;
}

// selector_rec() of an And (Or) of literals, a cube (clause), or with
// `negated` of its Not: a guard over 13 current variables (CleanRooms'
// modes) is then one pass over its 128 words, not a block per literal, per
// negation and per And. Word w holds the valuations whose variables from
// the seventh on are w's bits, so the cube's literals on those pick the
// words it can be true in, and the ones on the first six are one mask
// within them. kNoSlot when a kid is no literal.
std::size_t PartialEvaluator::cube_selector(FormulaId f, bool negated, const std::vector<VarId>& vars,
                                            std::size_t words) {
  static constexpr Word kLow[6] = {0xAAAAAAAAAAAAAAAAull, 0xCCCCCCCCCCCCCCCCull, 0xF0F0F0F0F0F0F0F0ull,
                                   0xFF00FF00FF00FF00ull, 0xFFFF0000FFFF0000ull, 0xFFFFFFFF00000000ull};
  const FormulaStore& store = ctx_.store;
  const bool is_or = store.node(f).op == Op::Or;  // the complement of the cube of the negated literals
  Word low = ~Word{0};
  std::size_t high_mask = 0, high_value = 0;
  bool empty = false;
  const auto kids = store.children(f);
  for (FormulaId k : kids.first(kids.size() - (cube_selector_mutation_ ? 1 : 0))) {
    bool positive = true;
    if (store.node(k).op == Op::Not) {
      k = store.children(k)[0];
      positive = false;
    }
    const auto& kn = store.node(k);
    if (kn.op != Op::Var) return kNoSlot;
    positive = positive != is_or;
    const std::size_t i = static_cast<std::size_t>(std::lower_bound(vars.begin(), vars.end(), kn.var) - vars.begin());
    if (i < 6) {
      low &= positive ? kLow[i] : ~kLow[i];
    } else {
      const std::size_t bit = std::size_t{1} << (i - 6);
      if ((high_mask & bit) && ((high_value & bit) != 0) != positive) empty = true;
      high_mask |= bit;
      if (positive) high_value |= bit;
    }
  }
  if (empty) low = 0;
  const bool complement = is_or != negated;
  const Word in = complement ? ~low : low, out = complement ? ~Word{0} : 0;
  const std::size_t at = split_arena_.size();
  split_arena_.resize(at + words, 0);
  Word* r = split_arena_.data() + at;
  for (std::size_t w = 0; w < words; ++w) r[w] = (w & high_mask) == high_value ? in : out;
  ++cube_selectors_;
  return at;
}

bool PartialEvaluator::split_ready(FormulaId f) {
  const std::uint32_t index = supports_[f].split - kFirstSplit;
  if (splits_[index].ready) return true;
  const FormulaStore& store = ctx_.store;
  bool ready = true;
  if (store.node(f).op == Op::Not) {
    ready = split_ready(store.children(f)[0]);
  } else {
    for (FormulaId k : store.children(f))
      if (!reads_current(k) && next_only_residual_[k] == kNotCached) ready = false;
  }
  splits_[index].ready = ready;
  return ready;
}

inline unsigned PartialEvaluator::split_selector(const ResidualSplit& s, const Word* current) const {
  std::size_t index = 0;
  if (s.word != kManyWords) {
    index = gather(current[s.word], s.mask);
  } else {
    const VarId* vars = split_vars_.data() + s.vars;
    for (std::size_t i = 0; i < s.size; ++i) index |= std::size_t((current[vars[i] / 64] >> (vars[i] % 64)) & 1u) << i;
  }
  return static_cast<unsigned>((split_bits_[s.bits + index / 64] >> (index % 64)) & 1u);
}

inline FormulaId PartialEvaluator::split_value(const ResidualSplit& s, unsigned selector) const {
  if (split_mutation_ && s.value[selector ^ 1u] != kNotCached) return s.value[selector ^ 1u];
  return s.value[selector];
}

FormulaId PartialEvaluator::negation(FormulaId r) {
  if (r >= negation_.size()) negation_.resize(residuals_.size() + 1024, kNotCached);
  if (negation_[r] == kNotCached) {
    const FormulaId n = residuals_.negate(r);
    negation_[r] = n;
  }
  return negation_[r];
}

FormulaId PartialEvaluator::residual(FormulaId f, const Word* current) {
  ++epoch_;
  if (epoch_ == 0) {
    std::fill(memo_stamp_.begin(), memo_stamp_.end(), 0);
    epoch_ = 1;
  }
  return residual_rec(f, current);
}

FormulaId PartialEvaluator::residual_rec(FormulaId f, const Word* current) {
  if (memo_stamp_[f] == epoch_) return memo_value_[f];
  if (next_only_residual_[f] != kNotCached) return next_only_residual_[f];
  const std::size_t slot = current ? support_slot(f, current) : kNoSlot;
  if (slot != kNoSlot && support_memo_[slot] != kNotCached) {
    ++support_memo_hits_;
    if (support_memo_mutation_) {
      const std::size_t table = supports_[f].table;
      const FormulaId other = support_memo_[table + ((slot - table) ^ 1u)];
      if (other != kNotCached) return other;
    }
    return support_memo_[slot];
  }
  const FormulaStore& store = ctx_.store;
  const auto& n = store.node(f);
  std::uint32_t split = kNotSplit;
  unsigned selector = 0;
  if (current && n.op >= Op::Not && splits_on_) {
    std::uint32_t& state = supports_[f].split;
    if (state == kSplitSeenOnce) {
      state = find_split(f);
      if (state != kSplitSeenOnce && !pending_plan_kids_.empty()) settle_plan_kids(f);
    } else if (state == kSplitUnseen) {
      state = kSplitSeenOnce;
    }
    if (state >= kFirstSplit && state != kNotSplit) {
      split = state - kFirstSplit;
      const ResidualSplit& s = splits_[split];
      selector = split_selector(s, current);
      if (const FormulaId known = split_value(s, selector); known != kNotCached) {
        ++split_hits_;
        memo_stamp_[f] = epoch_;
        memo_value_[f] = known;
        if (slot != kNoSlot) support_memo_[slot] = known;
        return known;
      }
    }
  }
  FormulaId r = 0;
  const bool planned = split == kNotSplit && current && (n.op == Op::And || n.op == Op::Or) &&
                       supports_[f].plan != kNoPlan && plans_on_ && !support_memo_mutation_ &&
                       planned_residual(f, current, r);
  if (!planned) switch (n.op) {
    case Op::False: r = FormulaStore::kFalse; break;
    case Op::True: r = FormulaStore::kTrue; break;
    case Op::Var:
      if (n.primed || !current) r = residuals_.var(n.var);
      else r = residuals_.constant((current[n.var / 64] >> (n.var % 64)) & 1u);
      break;
    case Op::Not: r = negation(residual_rec(store.children(f)[0], current)); break;
    case Op::And:
    case Op::Or: {
      // Kids on a shared stack (no allocation per node); the unit dropped
      // and a single kid returned as nary() would (a guarded conjunct whose
      // guard holds: water_reservoir's, in every bundle).
      const bool is_and = n.op == Op::And;
      const FormulaId absorbing = is_and ? FormulaStore::kFalse : FormulaStore::kTrue;
      const FormulaId unit = is_and ? FormulaStore::kTrue : FormulaStore::kFalse;
      const std::size_t base = residual_kids_.size();
      r = FormulaId(-1);
      for (FormulaId k : store.children(f)) {
        FormulaId rk = residual_rec(k, current);
        if (rk == absorbing) {
          r = absorbing;
          break;
        }
        if (rk != unit) residual_kids_.push_back(rk);
      }
      if (r == FormulaId(-1)) {
        const std::span<const FormulaId> kids(residual_kids_.data() + base, residual_kids_.size() - base);
        if (kids.empty()) r = unit;
        else if (kids.size() == 1) r = kids[0];
        else r = is_and ? residuals_.conj(kids) : residuals_.disj(kids);
      }
      residual_kids_.resize(base);
      break;
    }
    case Op::Xor: {
      r = FormulaStore::kFalse;
      for (FormulaId k : store.children(f)) r = residuals_.exclusive_or(r, residual_rec(k, current));
      break;
    }
  }
  memo_stamp_[f] = epoch_;
  memo_value_[f] = r;
  // Without current values read, r is what every later call would build
  // again (the same kids, so the store's existing node): kept.
  if (const std::uint8_t known = reads_current_[f]; known == 1 || (known == 0 && !reads_current(f)))
    next_only_residual_[f] = r;
  if (slot != kNoSlot) support_memo_[slot] = r;
  if (split != kNotSplit && split_ready(f)) splits_[split].value[selector] = r;
  return r;
}

// f's split state was just settled (find_split()): the plan kids that
// wait on it (make_plan()) answer from the split from now on when their
// table misses, or stop waiting (the mutation makes such a kid the
// constant false instead).
void PartialEvaluator::settle_plan_kids(FormulaId f) {
  const std::uint32_t state = supports_[f].split;
  for (std::size_t j = 0; j < pending_plan_kids_.size();) {
    if (pending_plan_kids_[j].first != f) {
      ++j;
      continue;
    }
    KidPlan& e = plan_kids_[pending_plan_kids_[j].second];
    if (state >= kFirstSplit && state != kNotSplit && e.kind == KidPlan::kTable) {
      e.kind = plan_upgrade_mutation_ ? KidPlan::kFixed : KidPlan::kTableSplit;
      e.value = plan_upgrade_mutation_ ? FormulaStore::kFalse : state - kFirstSplit;
      ++plan_upgrades_done_;
    }
    pending_plan_kids_[j] = pending_plan_kids_.back();
    pending_plan_kids_.pop_back();
  }
}

// The And/Or f's plan (see KidPlan), at its kPlanWalks-th walk or later:
// kPlanWait while some kid's cache is not settled yet (its table or split
// is made at its second visit), kNoPlan when some kid will never have one.
std::uint32_t PartialEvaluator::make_plan(FormulaId f) {
  const FormulaStore& store = ctx_.store;
  Plan plan{static_cast<std::uint32_t>(plan_kids_.size()), 0};
  bool wait = false;
  const std::size_t pending_before = pending_plan_kids_.size();
  for (FormulaId k : store.children(f)) {
    KidPlan e;
    bool pending = false;
    const auto& kn = store.node(k);
    if (!reads_current(k)) {
      e.kind = KidPlan::kFixed;
      e.value = next_only_residual_[k];
      wait = wait || e.value == kNotCached;
    } else if (kn.op == Op::Var) {
      e.kind = KidPlan::kCurrentVar;
      e.word = kn.var / 64;
      e.mask = Word{1} << (kn.var % 64);
    } else {
      const NodeSupport& ks = supports_[k];
      if (ks.table < kNeverTable && ks.word != kManyWords) {
        e.kind = KidPlan::kTable;
        e.table = ks.table;
        e.word = ks.word;
        e.mask = ks.mask;
        // Its split not settled yet (it waits on its constant kid's table,
        // settled at that kid's second visit, and the plan's own walks were
        // its first two: water_reservoir's level bits): noted, so that the
        // split is taken once found (residual_rec()); as a table kid alone
        // it would be walked at every miss (a new level, in every bundle).
        if (ks.split == kSplitSeenOnce && splits_on_ && plan_upgrades_ && reads_next(k)) pending = true;
      }
      if (ks.split >= kFirstSplit && ks.split != kNotSplit) {
        e.kind = e.kind == KidPlan::kTable ? KidPlan::kTableSplit : KidPlan::kSplit;
        e.value = ks.split - kFirstSplit;
      }
      if (e.kind == KidPlan::kNone) {
        const bool unsettled = ks.table == kNoTable || ks.table == kSeenOnce || ks.split < kFirstSplit;
        if (!unsettled) {
          plan_kids_.resize(plan.first);
          pending_plan_kids_.resize(pending_before);
          return kNoPlan;
        }
        wait = true;
      }
    }
    plan_kids_.push_back(e);
    if (pending) pending_plan_kids_.emplace_back(k, static_cast<std::uint32_t>(plan_kids_.size() - 1));
  }
  if (wait) {
    plan_kids_.resize(plan.first);
    pending_plan_kids_.resize(pending_before);
    return kPlanWait;
  }
  plan.size = static_cast<std::uint32_t>(plan_kids_.size()) - plan.first;
  plans_.push_back(plan);
  return static_cast<std::uint32_t>(plans_.size() - 1) + kFirstPlan;
}

// The walk of the And/Or f over its kids' caches, when f has a plan: r is
// then what the walk gives (the same kids in the same order, so the same
// conj()/disj() call), and the store grows as the walk would make it grow.
// False (r untouched) when f has no plan.
bool PartialEvaluator::planned_residual(FormulaId f, const Word* current, FormulaId& r) {
  std::uint32_t& state = supports_[f].plan;  // walks so far until a plan is made
  if (state == kNoPlan) return false;
  if (state < kFirstPlan) {
    if (++state < kPlanWalks) return false;
    const std::uint32_t made = make_plan(f);
    if (made == kPlanWait) {
      if (state == kFirstPlan) state = kNoPlan;
      return false;
    }
    state = made;
    if (state == kNoPlan) return false;
  }
  // By value: a kid's walk below may make plans of its own (plans_ and
  // plan_kids_ grow).
  const Plan plan = plans_[state - kFirstPlan];
  const bool is_and = ctx_.store.node(f).op == Op::And;
  const FormulaId absorbing = is_and ? FormulaStore::kFalse : FormulaStore::kTrue;
  const FormulaId unit = is_and ? FormulaStore::kTrue : FormulaStore::kFalse;
  const std::size_t base = residual_kids_.size();
  FormulaId result = kNotCached;
  const KidPlan* planned = plan_kids_.data() + plan.first;  // again after a kid's walk
  for (std::size_t i = 0; i < plan.size; ++i) {
    const KidPlan& kid = planned[i];
    FormulaId rk = kNotCached;
    switch (kid.kind) {
      case KidPlan::kFixed: rk = kid.value; break;
      case KidPlan::kCurrentVar: rk = residuals_.constant((current[kid.word] & kid.mask) != 0); break;
      case KidPlan::kTable:
      case KidPlan::kTableSplit:
        rk = support_memo_[kid.table + gather(current[kid.word], kid.mask)];
        if (rk != kNotCached || kid.kind == KidPlan::kTable) break;
        [[fallthrough]];
      case KidPlan::kSplit: {
        const ResidualSplit& s = splits_[kid.value];
        rk = split_value(s, split_selector(s, current));
        break;
      }
      case KidPlan::kNone: break;
    }
    // A kid whose cache misses is walked where the walk of f would walk
    // it, after the same kids: the store grows as it would, and the other
    // kids still answer from their caches (water_reservoir's level sums,
    // each kid's table missing at a level it has not seen).
    if (rk == kNotCached) {
      ++plan_kid_walks_;
      rk = residual_rec(ctx_.store.children(f)[i], current);
      planned = plan_kids_.data() + plan.first;
      if (plan_walk_mutation_) rk = unit;
    }
    if (rk == absorbing) {
      result = absorbing;
      break;
    }
    if (rk != unit && !(plan_mutation_ && i + 1 == plan.size)) residual_kids_.push_back(rk);
  }
  if (result == kNotCached) {
    const std::span<const FormulaId> kids(residual_kids_.data() + base, residual_kids_.size() - base);
    if (kids.empty()) result = unit;
    else if (kids.size() == 1) result = kids[0];
    else result = is_and ? residuals_.conj(kids) : residuals_.disj(kids);
  }
  residual_kids_.resize(base);
  ++plan_hits_;
  r = result;
  return true;
}

FormulaId PartialEvaluator::residual_keeping(FormulaId f, const Word* current, const Word* next, const Word* keep) {
  KeepMemo* memo = nullptr;
  for (auto& m : keep_memos_)
    if (m.mask == keep) memo = &m;
  if (!memo && keep_memos_.size() < 4) {
    const std::size_t n = ctx_.store.size();
    keep_memos_.push_back({keep, std::vector<FormulaId>(n, kNotCached), std::vector<std::uint8_t>(n, kUnknown),
                           std::vector<std::uint32_t>(n, 0), {}});
    memo = &keep_memos_.back();
  }
  // A goal whose whole residual is cached, or a split with its rest: no
  // walk, so no epoch either (one goal per region and goal: 67 k calls).
  if (memo) {
    if (memo->kept_only[f] != kNotCached) return memo->kept_only[f];
    if (const std::uint32_t i = memo->split[f]; i != 0 && i != kNoSplit && memo->splits[i - 1].rest != kNotCached) {
      const Split& s = memo->splits[i - 1];
      const bool is_and = ctx_.store.node(f).op == Op::And;
      for (std::uint32_t test : s.value_kids)
        if (test_value(test, current, next) != is_and) return is_and ? FormulaStore::kFalse : FormulaStore::kTrue;
      return s.rest;
    }
  }
  ++epoch_;
  if (epoch_ == 0) {
    std::fill(memo_stamp_.begin(), memo_stamp_.end(), 0);
    epoch_ = 1;
  }
  if (memo_read_.size() != memo_stamp_.size()) memo_read_.assign(memo_stamp_.size(), 0);
  read_value_ = false;
  kids_stack_.clear();
  return keeping_rec(f, current, next, keep, memo);
}

// Which of the kept variables and the others f's support has (flags, with
// kConstantNode set so that a known entry is never kUnknown).
std::uint8_t PartialEvaluator::reads(KeepMemo& m, FormulaId f) {
  if (m.reads[f] != kUnknown) return m.reads[f];
  const FormulaStore& store = ctx_.store;
  const auto& n = store.node(f);
  std::uint8_t r = kConstantNode;
  if (n.op == Op::Var)
    r |= ((m.mask[n.var / 64] >> (n.var % 64)) & 1u) ? kReadsKept : kReadsValue;
  else
    for (FormulaId k : store.children(f)) r |= reads(m, k);
  m.reads[f] = r;
  return r;
}

std::uint32_t PartialEvaluator::literal_test(FormulaId f) {
  if (literal_test_of_.size() != ctx_.store.size()) literal_test_of_.assign(ctx_.store.size(), 0);
  if (literal_test_of_[f] != 0) return literal_test_of_[f] == kNoSplit ? 0 : literal_test_of_[f];
  const FormulaStore& store = ctx_.store;
  LiteralTest t;
  FormulaId body = f;
  if (store.node(f).op == Op::Not && store.node(store.children(f)[0]).op != Op::Var) {
    t.negate = true;
    body = store.children(f)[0];
  }
  // A literal: (var, negated), or none.
  auto literal = [&](FormulaId g, VarId& var, bool& primed, bool& negated) {
    negated = store.node(g).op == Op::Not;
    if (negated) g = store.children(g)[0];
    const auto& n = store.node(g);
    if (n.op != Op::Var) return false;
    var = n.var;
    primed = n.primed;
    return true;
  };
  auto add = [&](VarId var, bool primed, bool negated) {
    const std::size_t w = var / 64;
    auto it = std::find_if(t.words.begin(), t.words.end(), [&](const auto& e) { return e[0] == w; });
    if (it == t.words.end()) it = t.words.insert(t.words.end(), {Word(w), 0, 0, 0, 0});
    (*it)[1 + (primed ? 2 : 0) + (negated ? 1 : 0)] |= Word{1} << (var % 64);
  };
  const auto& n = store.node(body);
  VarId var = 0;
  bool primed = false, negated = false;
  bool ok = true;
  if (literal(body, var, primed, negated)) {
    add(var, primed, negated);
  } else if (n.op == Op::And || n.op == Op::Or) {
    t.is_or = n.op == Op::Or;
    for (FormulaId k : store.children(body)) {
      if (!(ok = literal(k, var, primed, negated))) break;
      add(var, primed, negated);
    }
  } else {
    ok = false;
  }
  if (!ok) {
    literal_test_of_[f] = kNoSplit;
    return 0;
  }
  literal_tests_.push_back(std::move(t));
  literal_test_of_[f] = static_cast<std::uint32_t>(literal_tests_.size());
  return literal_test_of_[f];
}

// The value of literal test `test` (literal_test()'s index + 1): unprimed
// variables read from `current`, primed ones from `next`.
bool PartialEvaluator::test_value(std::uint32_t test, const Word* current, const Word* next) const {
  const LiteralTest& t = literal_tests_[test - 1];
  bool value = !t.is_or;
  for (const auto& e : t.words) {
    const Word c = current[e[0]], x = next[e[0]];
    if (t.is_or) {
      if ((c & e[1]) | (~c & e[2]) | (x & e[3]) | (~x & e[4])) {
        value = true;
        break;
      }
    } else if ((c & e[1]) != e[1] || (c & e[2]) || (x & e[3]) != e[3] || (x & e[4])) {
      value = false;
      break;
    }
  }
  return value != t.negate;
}

// f's split (see KeepMemo), index + 1 into m.splits, or 0.
std::uint32_t PartialEvaluator::split(KeepMemo& m, FormulaId f) {
  if (m.split[f] != 0) return m.split[f] == kNoSplit ? 0 : m.split[f];
  const FormulaStore& store = ctx_.store;
  Split s;
  bool ok = (store.node(f).op == Op::And || store.node(f).op == Op::Or) &&
            reads(m, f) == (kConstantNode | kReadsKept | kReadsValue);
  if (ok)
    for (FormulaId k : store.children(f)) {
      const std::uint8_t r = reads(m, k);
      if (!(r & kReadsValue)) continue;  // reads no value: cached once computed
      const std::uint32_t test = (r & kReadsKept) ? 0 : literal_test(k);
      if (!(ok = test != 0)) break;
      s.value_kids.push_back(test);
    }
  if (!ok) {
    m.split[f] = kNoSplit;
    return 0;
  }
  m.splits.push_back(std::move(s));
  m.split[f] = static_cast<std::uint32_t>(m.splits.size());
  return m.split[f];
}

// Sets read_value_ when the result depends on `current` or `next`. With a
// memo (keep masks past the fourth have none) the shortcuts above; each
// returns what the full walk returns and leaves the residual store as the
// full walk would (a literal test builds nothing; a split's shortcut is
// taken only once the walk has built its `rest`).
FormulaId PartialEvaluator::keeping_rec(FormulaId f, const Word* current, const Word* next, const Word* keep,
                                        KeepMemo* memo) {
  if (memo && memo->kept_only[f] != kNotCached) return memo->kept_only[f];
  if (memo_stamp_[f] == epoch_) {
    read_value_ = read_value_ || memo_read_[f];
    return memo_value_[f];
  }
  const FormulaStore& store = ctx_.store;
  const auto& n = store.node(f);
  std::uint32_t split_index = 0;
  if (memo) {
    const std::uint8_t r = reads(*memo, f);
    if (r == (kConstantNode | kReadsValue)) {
      if (const std::uint32_t test = literal_test(f)) {
        read_value_ = true;
        return residuals_.constant(test_value(test, current, next));
      }
    } else if (r == (kConstantNode | kReadsKept | kReadsValue) && (split_index = split(*memo, f)) != 0) {
      const Split& s = memo->splits[split_index - 1];
      if (s.rest != kNotCached) {
        const bool is_and = n.op == Op::And;
        read_value_ = true;
        for (std::uint32_t test : s.value_kids)
          if (test_value(test, current, next) != is_and) return is_and ? FormulaStore::kFalse : FormulaStore::kTrue;
        return s.rest;
      }
    }
  }
  const bool outer_read = read_value_;
  read_value_ = false;
  auto bit = [](const Word* w, VarId v) { return ((w[v / 64] >> (v % 64)) & 1u) != 0; };
  FormulaId r = 0;
  switch (n.op) {
    case Op::False: r = FormulaStore::kFalse; break;
    case Op::True: r = FormulaStore::kTrue; break;
    case Op::Var:
      if (bit(keep, n.var)) {
        r = residuals_.var(n.var);
      } else {
        r = residuals_.constant(bit(n.primed ? next : current, n.var));
        read_value_ = true;
      }
      break;
    case Op::Not: r = residuals_.negate(keeping_rec(store.children(f)[0], current, next, keep, memo)); break;
    case Op::And:
    case Op::Or: {
      // Kids on a shared stack (no allocation per node); the unit dropped
      // and a single kid returned as nary() would.
      const bool is_and = n.op == Op::And;
      const FormulaId absorbing = is_and ? FormulaStore::kFalse : FormulaStore::kTrue;
      const FormulaId unit = is_and ? FormulaStore::kTrue : FormulaStore::kFalse;
      const std::size_t base = kids_stack_.size();
      r = FormulaId(-1);
      bool values_at_unit = true;  // every kid that reads a value came out as the unit
      for (FormulaId k : store.children(f)) {
        const bool kid_read = read_value_;
        read_value_ = false;
        const FormulaId rk = keeping_rec(k, current, next, keep, memo);
        if (read_value_ && rk != unit) values_at_unit = false;
        read_value_ = read_value_ || kid_read;
        if (rk == absorbing) {
          r = absorbing;
          break;
        }
        if (rk != unit) kids_stack_.push_back(rk);
      }
      if (r == FormulaId(-1)) {
        const std::size_t count = kids_stack_.size() - base;
        if (count == 0) r = unit;
        else if (count == 1) r = kids_stack_[base];
        else r = is_and ? residuals_.conj({kids_stack_.data() + base, count})
                        : residuals_.disj({kids_stack_.data() + base, count});
      }
      kids_stack_.resize(base);
      // A split node whose value kids were all at the unit: r is its rest.
      if (split_index != 0 && values_at_unit) memo->splits[split_index - 1].rest = r;
      break;
    }
    case Op::Xor: {
      r = FormulaStore::kFalse;
      for (FormulaId k : store.children(f))
        r = residuals_.exclusive_or(r, keeping_rec(k, current, next, keep, memo));
      break;
    }
  }
  memo_stamp_[f] = epoch_;
  memo_value_[f] = r;
  memo_read_[f] = read_value_;
  if (memo && !read_value_) memo->kept_only[f] = r;
  read_value_ = read_value_ || outer_read;
  return r;
}

// Residual of a conjunct in the bundle with key `key`, memoised on the
// conjunct's own current support when that has few values: with a wide
// support (a 20-bit counter's carry) nearly every bundle projects
// differently and the memo would only grow. A support of at most
// kSupportMemoVars variables residual() memoises itself, by indexing.
FormulaId PartialEvaluator::conjunct_residual(std::size_t index, const Conjunct& c, const Word* key) {
  if (c.current.size() <= kSupportMemoVars) {
    ConjunctTable& t = conjunct_tables_[index];
    if (t.table != kNoTable) {
      const std::size_t bits = gather(key[t.word], t.mask);
      if (const FormulaId r = support_memo_[t.table + bits]; r != kNotCached) {
        ++support_memo_hits_;
        if (support_memo_mutation_)
          if (const FormulaId other = support_memo_[t.table + (bits ^ 1u)]; other != kNotCached) return other;
        return r;
      }
      return residual(c.formula, key);
    }
    const std::size_t slot = support_slot(c.formula, key);
    if (slot != kNoSlot) {
      const NodeSupport& s = supports_[c.formula];
      if (s.word != kManyWords) t = {s.table, s.word, s.mask};
      if (support_memo_[slot] != kNotCached && !support_memo_mutation_) {
        ++support_memo_hits_;
        return support_memo_[slot];
      }
    }
    return residual(c.formula, key);
  }
  // A split conjunct answers before the memo's key is even made.
  if (const std::uint32_t state = supports_[c.formula].split;
      state >= kFirstSplit && state != kNotSplit && splits_on_) {
    const ResidualSplit& s = splits_[state - kFirstSplit];
    if (s.word != kManyWords) conjunct_tables_[index] = {kSplitTag + (state - kFirstSplit), s.word, s.mask};
    if (const FormulaId r = split_value(s, split_selector(s, key)); r != kNotCached) {
      ++split_hits_;
      return r;
    }
  }
  if (c.current.size() > kMemoSupport) return residual(c.formula, key);
  // A conjunct whose memo has only missed, kMemoTrials times, sees a new
  // key in (nearly) every bundle: its key, hash and probes are then spared
  // (example_outermost's 12-bit guarded moves, water_reservoir's levels).
  if (memo_misses_.empty()) memo_misses_.assign(conjunct_tables_.size(), 0);
  std::uint16_t& misses = memo_misses_[index];
  if (misses == kMemoTrials && memo_give_up_) return residual(c.formula, key);
  std::uint64_t bits = 0;
  for (std::size_t i = 0; i < c.current.size(); ++i)
    bits |= std::uint64_t((key[c.current[i] / 64] >> (c.current[i] % 64)) & 1u) << i;
  const std::uint64_t memo_key = mix(bits ^ mix(index + 1));
  if (!residual_memo_.empty())
    if (const MemoEntry& e = memo_slot(memo_key, index, bits); e.residual != kNotCached) {
      misses = kMemoKept;
      return e.residual;
    }
  if (misses < kMemoTrials) ++misses;
  const FormulaId r = residual(c.formula, key);
  // Grown (keys at most 3/4 of the slots) before the slot is taken.
  if ((residual_memo_count_ + 1) * 4 > residual_memo_.size() * 3) {
    std::vector<MemoEntry> old(std::max<std::size_t>(1024, residual_memo_.size() * 2));
    old.swap(residual_memo_);
    for (const MemoEntry& e : old)
      if (e.residual != kNotCached) memo_slot(mix(e.bits ^ mix(e.index + 1)), e.index, e.bits) = e;
  }
  memo_slot(memo_key, index, bits) = {index, bits, r};
  ++residual_memo_count_;
  return r;
}

// The slot of (index, bits) in residual_memo_ (which has slots), or the
// empty one where it would go.
PartialEvaluator::MemoEntry& PartialEvaluator::memo_slot(std::uint64_t hash, std::size_t index, std::uint64_t bits) {
  const std::size_t mask = residual_memo_.size() - 1;
  for (std::size_t i = hash & mask;; i = (i + 1) & mask) {
    MemoEntry& e = residual_memo_[i];
    if (e.residual == kNotCached || (e.index == index && e.bits == bits)) return e;
  }
}

void PartialEvaluator::collect(const Word* key, BundleResiduals& out) {
  out.env.clear();
  out.core.clear();
  out.dep.clear();
  collect(ctx_.env_conjuncts, ctx_.env_index, true, key, out);
  collect(ctx_.sys_conjuncts, ctx_.sys_index, false, key, out);
}

void PartialEvaluator::collect(const std::vector<Conjunct>& list, const DynamicIndex& index, bool env,
                               const Word* key, BundleResiduals& out) {
  // The active conjuncts as a bitmap over `list`, read in conjunct order
  // (the lists key the memos): only its nonzero words are sorted, few even
  // where the conjuncts are many (a grid's region rules), and cleared.
  const ListRuns& runs = env ? env_runs_ : sys_runs_;
  const bool use_runs = runs_on_ && !runs.runs.empty();
  const AlwaysBits& always = use_runs ? runs.always : env ? env_always_ : sys_always_;
  const DynamicIndex& active_index = use_runs ? runs.rest : index;
  active_words_ = always.words;
  for (std::size_t aw : always.words) active_[aw] = always.bits[aw];
  auto mark = [&](const std::vector<std::size_t>& conjuncts) {
    for (std::size_t i : conjuncts) {
      if (!active_[i / 64]) active_words_.push_back(i / 64);
      active_[i / 64] |= Word{1} << (i % 64);
    }
  };
  for (std::size_t w = 0; w < ctx_.words; ++w)
    for (Word bits = key[w] & active_index.one_mask[w]; bits; bits &= bits - 1)
      mark(active_index.on_one[w * 64 + static_cast<std::size_t>(std::countr_zero(bits))]);
  for (const auto& group : active_index.cube_groups) {
    cube_key_.resize(ctx_.words);
    for (std::size_t w = 0; w < ctx_.words; ++w) cube_key_[w] = key[w] & group.mask[w];
    auto it = group.on_value.find(hash_key(cube_key_.data(), ctx_.words));
    if (it != group.on_value.end()) mark(it->second);
  }
  // Cleared before any residual is made, which could throw.
  std::sort(active_words_.begin(), active_words_.end());
  active_taken_.clear();
  for (std::size_t aw : active_words_) active_taken_.push_back(std::exchange(active_[aw], 0));
  for (std::size_t k = 0; k < active_words_.size(); ++k) {
    const std::size_t aw = active_words_[k];
    for (Word bits = active_taken_[k]; bits; bits &= bits - 1) {
      const std::size_t i = aw * 64 + static_cast<std::size_t>(std::countr_zero(bits));
      if (use_runs && runs.run_at[i] != kNoRun) {  // a head: the others are never marked
        collect_run(runs.runs[runs.run_at[i]], list, env, key, out);
        continue;
      }
      const Conjunct& c = list[i];
      if (!ctx_.triggered(c, key)) continue;  // also a cube whose hash collided
      // Memo keys number ρe's conjuncts first, then ρs's.
      const FormulaId r = active_residual(i + (env ? 0 : ctx_.env_conjuncts.size()), c, key);
      if (r == FormulaStore::kTrue) continue;
      (env ? out.env : c.reads_next_input ? out.dep : out.core).push_back(r);
    }
  }
}

// A hit in the conjunct's own table, or its split's value, without the
// call (most lookups).
inline FormulaId PartialEvaluator::active_residual(std::size_t memo_index, const Conjunct& c, const Word* key) {
  const ConjunctTable& t = conjunct_tables_[memo_index];
  FormulaId r = kNotCached;
  if (t.table != kNoTable) {
    const std::size_t bits = gather(key[t.word], t.mask);
    if (t.table < kSplitTag) {
      if (!support_memo_mutation_ && (r = support_memo_[t.table + bits]) != kNotCached) ++support_memo_hits_;
    } else if (splits_on_ && !split_mutation_) {
      const ResidualSplit& s = splits_[t.table - kSplitTag];
      if ((r = s.value[(split_bits_[s.bits + bits / 64] >> (bits % 64)) & 1u]) != kNotCached) ++split_hits_;
    }
  }
  if (r == kNotCached) r = conjunct_residual(memo_index, c, key);
  return r;
}

// The run's triggered conjuncts' residuals but the true ones, in conjunct
// order: computed once per value of the run's variables, as the conjuncts
// one by one would (the same residuals, the store unchanged on a repeat).
void PartialEvaluator::collect_run(const ConjunctRun& run, const std::vector<Conjunct>& list, bool env,
                                   const Word* key, BundleResiduals& out) {
  const std::size_t bits = gather(key[run.word], run.mask);
  std::size_t at = run.entries + bits;
  if (run_mutation_ && run_entries_[run.entries + (bits ^ 1u)].first != kNoRun) at = run.entries + (bits ^ 1u);
  if (run_entries_[at].first == kNoRun) {
    const std::size_t first = run_residuals_.size();
    for (std::size_t i = run.first; i < run.end; ++i) {
      const Conjunct& c = list[i];
      if (c.current.empty() || !ctx_.triggered(c, key)) continue;
      const FormulaId r = active_residual(i + (env ? 0 : ctx_.env_conjuncts.size()), c, key);
      if (r == FormulaStore::kTrue) continue;
      run_residuals_.push_back({r, std::uint8_t(env ? 0 : c.reads_next_input ? 2 : 1)});
    }
    run_entries_[at] = {static_cast<std::uint32_t>(first), static_cast<std::uint32_t>(run_residuals_.size() - first)};
  } else {
    ++run_hits_;
  }
  std::vector<FormulaId>* const lists[3] = {&out.env, &out.core, &out.dep};
  const RunEntry& e = run_entries_[at];
  for (std::size_t j = e.first; j < e.first + e.size; ++j) lists[run_residuals_[j].list]->push_back(run_residuals_[j].residual);
}

// Whether some slot of r (an unprimed variable of the residual store) is an
// input: memoised per node of the DAG, so the region rules, which share
// their neighbour cubes, are walked once (not a support set per rule).
bool PartialEvaluator::reads_input(FormulaId r) {
  if (r >= reads_input_.size()) reads_input_.resize(residuals_.size() + 1024, -1);
  if (reads_input_[r] < 0) {
    const FormulaNode& n = residuals_.node(r);
    bool reads = n.op == Op::Var && !n.primed && ctx_.spec.is_input(n.var);
    for (std::size_t i = 0; !reads && i < n.arity && n.op != Op::Var; ++i)
      reads = reads_input(residuals_.children(r)[i]);
    reads_input_[r] = reads ? 1 : 0;
  }
  return reads_input_[r] == 1;
}

const detail::Program& PartialEvaluator::program(FormulaId r) {
  auto it = programs_.find(r);
  if (it == programs_.end()) it = programs_.emplace(r, detail::compile_program(residuals_, r)).first;
  return it->second;
}

void PartialEvaluator::take_pieces(PieceCache& out) {
  out.variables.clear();
  for (VarId v = 0; v < ctx_.spec.num_vars(); ++v) out.variables.push_back(ctx_.spec.var_name(v));
  out.words = compiler_.words();
  compiler_.set_source(nullptr);
  compiler_.take_pieces(out.index, out.pieces, out.reusable);
  out.residuals = std::move(residuals_);
}

}  // namespace gr1x::enumeration
