// PartialEvaluator: residuals of formulas on known current values (see
// enumerate_partial_eval.hpp). Runs on whichever thread holds the Producer.
#include "enumerate_partial_eval.hpp"

#include <algorithm>
#include <bit>
#include <span>

#include "enumerate_key_index.hpp"

namespace gr1x::enumeration {

namespace {
// Conjuncts reading at most this many current variables have their residuals memoised.
constexpr std::size_t kMemoSupport = 12;
}  // namespace

PartialEvaluator::PartialEvaluator(const EnumerationContext& ctx)
    : ctx_(ctx), compiler_(residuals_, ctx.num_vars) {
  memo_stamp_.assign(ctx.store.size(), 0);
  memo_value_.assign(ctx.store.size(), 0);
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
  const FormulaStore& store = ctx_.store;
  const auto& n = store.node(f);
  FormulaId r = 0;
  switch (n.op) {
    case Op::False: r = FormulaStore::kFalse; break;
    case Op::True: r = FormulaStore::kTrue; break;
    case Op::Var:
      if (n.primed || !current) r = residuals_.var(n.var);
      else r = residuals_.constant((current[n.var / 64] >> (n.var % 64)) & 1u);
      break;
    case Op::Not: r = residuals_.negate(residual_rec(store.children(f)[0], current)); break;
    case Op::And:
    case Op::Or: {
      // Kids on a shared stack: no allocation per node.
      const bool is_and = n.op == Op::And;
      const FormulaId absorbing = is_and ? FormulaStore::kFalse : FormulaStore::kTrue;
      const std::size_t base = residual_kids_.size();
      r = FormulaId(-1);
      for (FormulaId k : store.children(f)) {
        FormulaId rk = residual_rec(k, current);
        if (rk == absorbing) {
          r = absorbing;
          break;
        }
        residual_kids_.push_back(rk);
      }
      if (r == FormulaId(-1)) {
        const std::span<const FormulaId> kids(residual_kids_.data() + base, residual_kids_.size() - base);
        r = is_and ? residuals_.conj(kids) : residuals_.disj(kids);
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
  return r;
}

FormulaId PartialEvaluator::residual_keeping(FormulaId f, const Word* current, const Word* next, const Word* keep) {
  ++epoch_;
  if (epoch_ == 0) {
    std::fill(memo_stamp_.begin(), memo_stamp_.end(), 0);
    epoch_ = 1;
  }
  if (memo_read_.size() != memo_stamp_.size()) memo_read_.assign(memo_stamp_.size(), 0);
  std::vector<FormulaId>* cache = nullptr;
  for (auto& [mask, values] : kept_only_)
    if (mask == keep) cache = &values;
  if (!cache && kept_only_.size() < 4) {
    kept_only_.push_back({keep, std::vector<FormulaId>(ctx_.store.size(), kNotCached)});
    cache = &kept_only_.back().second;
  }
  read_value_ = false;
  kids_stack_.clear();
  return keeping_rec(f, current, next, keep, cache);
}

// Sets read_value_ when the result depends on `current` or `next`.
FormulaId PartialEvaluator::keeping_rec(FormulaId f, const Word* current, const Word* next, const Word* keep,
                                        std::vector<FormulaId>* cache) {
  if (cache && (*cache)[f] != kNotCached) return (*cache)[f];
  if (memo_stamp_[f] == epoch_) {
    read_value_ = read_value_ || memo_read_[f];
    return memo_value_[f];
  }
  const bool outer_read = read_value_;
  read_value_ = false;
  const FormulaStore& store = ctx_.store;
  const auto& n = store.node(f);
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
    case Op::Not: r = residuals_.negate(keeping_rec(store.children(f)[0], current, next, keep, cache)); break;
    case Op::And:
    case Op::Or: {
      // Kids on a shared stack (no allocation per node); the unit dropped
      // and a single kid returned as nary() would.
      const bool is_and = n.op == Op::And;
      const FormulaId absorbing = is_and ? FormulaStore::kFalse : FormulaStore::kTrue;
      const FormulaId unit = is_and ? FormulaStore::kTrue : FormulaStore::kFalse;
      const std::size_t base = kids_stack_.size();
      r = FormulaId(-1);
      for (FormulaId k : store.children(f)) {
        const FormulaId rk = keeping_rec(k, current, next, keep, cache);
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
        else {
          const std::vector<FormulaId> kids(kids_stack_.begin() + std::ptrdiff_t(base), kids_stack_.end());
          r = is_and ? residuals_.conj(kids) : residuals_.disj(kids);
        }
      }
      kids_stack_.resize(base);
      break;
    }
    case Op::Xor: {
      r = FormulaStore::kFalse;
      for (FormulaId k : store.children(f))
        r = residuals_.exclusive_or(r, keeping_rec(k, current, next, keep, cache));
      break;
    }
  }
  memo_stamp_[f] = epoch_;
  memo_value_[f] = r;
  memo_read_[f] = read_value_;
  if (cache && !read_value_) (*cache)[f] = r;
  read_value_ = read_value_ || outer_read;
  return r;
}

// Residual of a conjunct in the bundle with key `key`, memoised on the
// conjunct's own current support when that has few values: with a wide
// support (a 20-bit counter's carry) nearly every bundle projects
// differently and the memo would only grow.
FormulaId PartialEvaluator::conjunct_residual(std::size_t index, const Conjunct& c, const Word* key) {
  if (c.current.size() > kMemoSupport) return residual(c.formula, key);
  std::uint64_t bits = 0;
  for (std::size_t i = 0; i < c.current.size(); ++i)
    bits |= std::uint64_t((key[c.current[i] / 64] >> (c.current[i] % 64)) & 1u) << i;
  const std::uint64_t memo_key = mix(bits ^ mix(index + 1));
  auto [it, fresh] = residual_memo_.try_emplace(memo_key);
  auto& bucket = it->second;
  if (!fresh)
    for (const auto& e : bucket)
      if (e.index == index && e.bits == bits) return e.residual;
  const FormulaId r = residual(c.formula, key);
  bucket.push_back({index, bits, r});
  return r;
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
  active_.assign(index.always.begin(), index.always.end());
  for (std::size_t w = 0; w < ctx_.words; ++w)
    for (Word bits = key[w] & index.one_mask[w]; bits; bits &= bits - 1) {
      const auto& on = index.on_one[w * 64 + static_cast<std::size_t>(std::countr_zero(bits))];
      active_.insert(active_.end(), on.begin(), on.end());
    }
  for (const auto& group : index.cube_groups) {
    cube_key_.resize(ctx_.words);
    for (std::size_t w = 0; w < ctx_.words; ++w) cube_key_[w] = key[w] & group.mask[w];
    auto it = group.on_value.find(hash_key(cube_key_.data(), ctx_.words));
    if (it != group.on_value.end()) active_.insert(active_.end(), it->second.begin(), it->second.end());
  }
  std::sort(active_.begin(), active_.end());  // conjunct order: the lists key the memos
  for (std::size_t i : active_) {
    const Conjunct& c = list[i];
    if (!ctx_.triggered(c, key)) continue;  // also a cube whose hash collided
    // Memo keys number ρe's conjuncts first, then ρs's.
    const FormulaId r = conjunct_residual(i + (env ? 0 : ctx_.env_conjuncts.size()), c, key);
    if (r == FormulaStore::kTrue) continue;
    (env ? out.env : c.reads_next_input ? out.dep : out.core).push_back(r);
  }
}

bool PartialEvaluator::reads_input(FormulaId r) {
  if (r >= reads_input_.size()) reads_input_.resize(residuals_.size() + 1024, -1);
  if (reads_input_[r] < 0) {
    const Support s = support(residuals_, r);
    reads_input_[r] = std::any_of(s.current.begin(), s.current.end(), [&](VarId v) { return ctx_.spec.is_input(v); });
  }
  return reads_input_[r] == 1;
}

const detail::Program& PartialEvaluator::program(FormulaId r) {
  auto it = programs_.find(r);
  if (it == programs_.end()) it = programs_.emplace(r, detail::compile_program(residuals_, r)).first;
  return it->second;
}

}  // namespace gr1x::enumeration
