#include "gr1x/spec.hpp"
#include "gr1x/formula_evaluator.hpp"

#include <algorithm>
#include <cstring>
#include <functional>
#include <utility>

namespace gr1x {

namespace {
constexpr FormulaId kNoNode = ~FormulaId{0};
// nary(): operands sorted by insertion up to this many.
constexpr std::size_t kInsertionSortOperands = 16;
}  // namespace

FormulaStore::FormulaStore() {
  nodes_.push_back({Op::False, false, 0, 0, 0});
  nodes_.push_back({Op::True, false, 0, 0, 0});
  depth_.assign(2, 1);
  index_.assign(1024, kNoNode);
}

std::uint64_t FormulaStore::hash(Op op, std::span<const FormulaId> kids, VarId v, bool primed) const {
  std::uint64_t h = 0x9e3779b97f4a7c15ull ^ (static_cast<std::uint64_t>(op) << 1) ^ (primed ? 1u : 0u);
  auto step = [&](std::uint64_t w) {
    h ^= w;
    h *= 0xff51afd7ed558ccdull;
    h ^= h >> 32;
  };
  if (op == Op::Var) step(v);
  for (FormulaId k : kids) step(k);
  return h;
}

void FormulaStore::grow_index() {
  std::vector<FormulaId> bigger(index_.size() * 2, kNoNode);
  const std::size_t mask = bigger.size() - 1;
  for (FormulaId id = 2; id < nodes_.size(); ++id) {
    const FormulaNode& n = nodes_[id];
    std::size_t i = hash(n.op, {children_.data() + n.first, n.arity}, n.var, n.primed) & mask;
    while (bigger[i] != kNoNode) i = (i + 1) & mask;
    bigger[i] = id;
  }
  index_ = std::move(bigger);
}

FormulaId FormulaStore::make(Op op, std::span<const FormulaId> kids, VarId v, bool primed) {
  if ((nodes_.size() + 1) * 2 > index_.size()) grow_index();
  const std::size_t mask = index_.size() - 1;
  for (std::size_t i = hash(op, kids, v, primed) & mask;; i = (i + 1) & mask) {
    const FormulaId id = index_[i];
    if (id == kNoNode) {
      const auto fresh = static_cast<FormulaId>(nodes_.size());
      std::uint32_t d = 0;
      for (FormulaId k : kids) d = std::max(d, depth_[k]);
      depth_.push_back(d + 1);
      nodes_.push_back({op, primed, op == Op::Var ? v : 0, static_cast<std::uint32_t>(children_.size()),
                        static_cast<std::uint32_t>(kids.size())});
      if (!kids.empty() && kids.data() >= children_.data() && kids.data() < children_.data() + children_.size()) {
        const std::vector<FormulaId> copy(kids.begin(), kids.end());  // insert may reallocate under kids
        children_.insert(children_.end(), copy.begin(), copy.end());
      } else {
        children_.insert(children_.end(), kids.begin(), kids.end());
      }
      index_[i] = fresh;
      return fresh;
    }
    const FormulaNode& n = nodes_[id];
    if (n.op == op && n.primed == primed && (op != Op::Var || n.var == v) && n.arity == kids.size() &&
        std::equal(kids.begin(), kids.end(), children_.begin() + n.first))
      return id;
  }
}

FormulaId FormulaStore::find(Op op, std::span<const FormulaId> kids, VarId v, bool primed) const {
  if (op == Op::False) return kFalse;
  if (op == Op::True) return kTrue;
  const std::size_t mask = index_.size() - 1;
  for (std::size_t i = hash(op, kids, v, primed) & mask;; i = (i + 1) & mask) {
    const FormulaId id = index_[i];
    if (id == kNoNode) return kNotFound;
    const FormulaNode& n = nodes_[id];
    if (n.op == op && n.primed == primed && (op != Op::Var || n.var == v) && n.arity == kids.size() &&
        std::equal(kids.begin(), kids.end(), children_.begin() + n.first))
      return id;
  }
}

std::string FormulaStore::depth_error(FormulaId f) const {
  return "formula nested " + std::to_string(depth_[f]) + " levels deep; gr1x accepts at most " +
         std::to_string(kMaxDepth);
}

FormulaId FormulaStore::var(VarId v, bool primed) { return make(Op::Var, {}, v, primed); }

FormulaId FormulaStore::negate(FormulaId f) {
  const auto& n = nodes_[f];
  if (n.op == Op::True) return kFalse;
  if (n.op == Op::False) return kTrue;
  if (n.op == Op::Not) return children_[n.first];
  FormulaId k[1] = {f};
  return make(Op::Not, k);
}

FormulaId FormulaStore::nary(Op op, std::span<const FormulaId> fs) {
  const bool is_and = op == Op::And;
  const FormulaId unit = is_and ? kTrue : kFalse;
  const FormulaId zero = is_and ? kFalse : kTrue;
  // Two operands, neither a constant nor of this operator (a guarded move's
  // residual, `A_x | A_y`: example_outermost's 1,300 calls a build): what
  // the general path below would do, without its loops.
  if (fs.size() == 2 && fs[0] > kTrue && fs[1] > kTrue && nodes_[fs[0]].op != op && nodes_[fs[1]].op != op) {
    FormulaId k[2] = {std::min(fs[0], fs[1]), std::max(fs[0], fs[1])};
    if (k[0] == k[1]) return k[0];
    // a & !a = false, a | !a = true; !a was made after a.
    const FormulaNode& high = nodes_[k[1]];
    if (high.op == Op::Not && children_[high.first] == k[0]) return zero;
    return make(op, k);
  }
  std::vector<FormulaId>& flat = nary_scratch_;  // never aliases fs (private)
  // Written through a pointer into room for every operand (a nested node's
  // kids make more room): no capacity check per operand.
  if (flat.size() < fs.size()) flat.resize(fs.size());
  FormulaId* out = flat.data();
  // Operands often come sorted and unique (a residual's kids, in its
  // formula's order), and often without a negation: then neither the sort
  // nor the search for complements has anything to do.
  bool increasing = true, negations = false;
  FormulaId last = 0;  // flat's last operand so far (ids 0 and 1 are never kept)
  // A bit per operand id modulo 64: a negation whose operand's bit is clear
  // has no complement among them (no search).
  std::uint64_t present = 0;
  for (std::size_t j = 0; j < fs.size(); ++j) {
    const FormulaId f = fs[j];
    if (f == unit) continue;
    if (f == zero) return zero;
    const Op kind = nodes_[f].op;
    if (kind == op) {
      auto kids = children(f);
      const auto kept = static_cast<std::size_t>(out - flat.data());
      const std::size_t room = kept + kids.size() + (fs.size() - j - 1);
      if (flat.size() < room) flat.resize(room);
      out = std::copy(kids.begin(), kids.end(), flat.data() + kept);
      increasing = increasing && last < kids.front();
      negations = true;  // not looked at
      for (FormulaId k : kids) present |= std::uint64_t{1} << (k % 64);
      last = kids.back();
    } else {
      increasing = increasing && last < f;
      negations = negations || kind == Op::Not;
      present |= std::uint64_t{1} << (f % 64);
      *out++ = f;
      last = f;
    }
  }
  // flat keeps its size between calls (growing it again would write it).
  auto size = static_cast<std::size_t>(out - flat.data());
  if (!increasing && size <= kInsertionSortOperands) {
    // Sorted and made unique in place by insertion: few operands (a
    // residual's kids, ~10 in a water_reservoir level equality) cost less so
    // than through std::sort and std::unique.
    std::size_t kept = 0;
    for (std::size_t i = 0; i < size; ++i) {
      const FormulaId f = flat[i];
      std::size_t j = kept;
      for (; j > 0 && flat[j - 1] > f; --j) flat[j] = flat[j - 1];
      if (j > 0 && flat[j - 1] == f) {  // a duplicate: the shifted ones back
        for (; j < kept; ++j) flat[j] = flat[j + 1];
        continue;
      }
      flat[j] = f;
      ++kept;
    }
    size = kept;
  } else if (!increasing) {
    std::sort(flat.begin(), flat.begin() + static_cast<std::ptrdiff_t>(size));
    size = static_cast<std::size_t>(std::unique(flat.begin(), flat.begin() + static_cast<std::ptrdiff_t>(size)) -
                                    flat.begin());
  }
  const auto end = flat.begin() + static_cast<std::ptrdiff_t>(size);
  // a & !a = false, a | !a = true; !a was made after a, so a comes first.
  if (negations)
    for (auto it = flat.begin(); it != end; ++it) {
      const auto& n = nodes_[*it];
      if (n.op != Op::Not) continue;
      const FormulaId a = children_[n.first];
      if (((present >> (a % 64)) & 1u) && std::binary_search(flat.begin(), it, a)) return zero;
    }
  if (size == 0) return unit;
  if (size == 1) return flat[0];
  return make(op, {flat.data(), size});
}

FormulaId FormulaStore::conj(std::span<const FormulaId> fs) { return nary(Op::And, fs); }
FormulaId FormulaStore::disj(std::span<const FormulaId> fs) { return nary(Op::Or, fs); }

FormulaId FormulaStore::exclusive_or(FormulaId a, FormulaId b) {
  if (a == kFalse) return b;
  if (b == kFalse) return a;
  if (a == kTrue) return negate(b);
  if (b == kTrue) return negate(a);
  if (a == b) return kFalse;
  // Keep negations outside so that a ^ !b and !a ^ b share a node.
  bool flip = false;
  if (nodes_[a].op == Op::Not) { a = children_[nodes_[a].first]; flip = !flip; }
  if (nodes_[b].op == Op::Not) { b = children_[nodes_[b].first]; flip = !flip; }
  if (a == b) return flip ? kTrue : kFalse;
  if (a > b) std::swap(a, b);
  FormulaId k[2] = {a, b};
  FormulaId x = make(Op::Xor, k);
  return flip ? negate(x) : x;
}

const char* to_string(SpecPart part) {
  switch (part) {
    case SpecPart::EnvInit: return "env init";
    case SpecPart::SysInit: return "sys init";
    case SpecPart::EnvSafety: return "env safety";
    case SpecPart::SysSafety: return "sys safety";
    case SpecPart::EnvLiveness: return "env liveness";
    case SpecPart::SysLiveness: return "sys liveness";
  }
  return "?";
}

const char* slugsin_section(SpecPart part) {
  switch (part) {
    case SpecPart::EnvInit: return "[ENV_INIT]";
    case SpecPart::SysInit: return "[SYS_INIT]";
    case SpecPart::EnvSafety: return "[ENV_TRANS]";
    case SpecPart::SysSafety: return "[SYS_TRANS]";
    case SpecPart::EnvLiveness: return "[ENV_LIVENESS]";
    case SpecPart::SysLiveness: return "[SYS_LIVENESS]";
  }
  return "?";
}

const std::vector<FormulaId>& Spec::part(SpecPart p) const {
  switch (p) {
    case SpecPart::EnvInit: return env_init;
    case SpecPart::SysInit: return sys_init;
    case SpecPart::EnvSafety: return env_safety;
    case SpecPart::SysSafety: return sys_safety;
    case SpecPart::EnvLiveness: return env_liveness;
    case SpecPart::SysLiveness: break;
  }
  return sys_liveness;
}
std::vector<FormulaId>& Spec::part(SpecPart p) {
  return const_cast<std::vector<FormulaId>&>(std::as_const(*this).part(p));
}

const std::vector<Origin>& Spec::origins(SpecPart p) const {
  switch (p) {
    case SpecPart::EnvInit: return env_init_origin;
    case SpecPart::SysInit: return sys_init_origin;
    case SpecPart::EnvSafety: return env_safety_origin;
    case SpecPart::SysSafety: return sys_safety_origin;
    case SpecPart::EnvLiveness: return env_liveness_origin;
    case SpecPart::SysLiveness: break;
  }
  return sys_liveness_origin;
}
std::vector<Origin>& Spec::origins(SpecPart p) {
  return const_cast<std::vector<Origin>&>(std::as_const(*this).origins(p));
}

std::int64_t Spec::find_var(std::string_view wanted) const {
  for (std::size_t i = 0; i < inputs.size(); ++i) if (inputs[i] == wanted) return static_cast<std::int64_t>(i);
  for (std::size_t i = 0; i < outputs.size(); ++i)
    if (outputs[i] == wanted) return static_cast<std::int64_t>(inputs.size() + i);
  return -1;
}

VarId Spec::add_input(std::string n) {
  if (!outputs.empty())
    throw Error(ErrorKind::Internal, "Spec::add_input after outputs were added would renumber outputs");
  inputs.push_back(std::move(n));
  return static_cast<VarId>(inputs.size() - 1);
}

VarId Spec::add_output(std::string n) {
  outputs.push_back(std::move(n));
  return static_cast<VarId>(inputs.size() + outputs.size() - 1);
}

bool evaluate(const FormulaStore& store, FormulaId root, Valuation current, Valuation next) {
  FormulaEvaluator eval;
  return eval(store, root, current, next);
}

void FormulaEvaluator::start() {
  if (++now_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    now_ = 1;
  }
}

bool FormulaEvaluator::value(const FormulaStore& store, FormulaId root, Valuation current, Valuation next) {
  // Iterative post-order with a memo so that deep DAGs (long slugsin chains) do
  // not overflow the stack. memo_[f] is valid when stamp_[f] == now_.
  if (stamp_.size() < store.size()) {
    stamp_.resize(store.size(), 0);
    memo_.resize(store.size(), -1);
  }
  auto known = [&](FormulaId f) { return stamp_[f] == now_; };
  auto set = [&](FormulaId f, bool v) {
    stamp_[f] = now_;
    memo_[f] = v;
  };
  stack_.clear();
  stack_.push_back({root, false});
  while (!stack_.empty()) {
    auto [f, expanded] = stack_.back();
    if (known(f)) { stack_.pop_back(); continue; }
    const auto& n = store.node(f);
    if (n.op == Op::True || n.op == Op::False || n.op == Op::Var) {
      set(f, n.op == Op::True || (n.op == Op::Var && value_of(n.primed ? next : current, n.var)));
      stack_.pop_back();
      continue;
    }
    auto kids = store.children(f);
    if (!expanded) {
      stack_.back().second = true;
      for (FormulaId k : kids) if (!known(k)) stack_.push_back({k, false});
      continue;
    }
    bool v = false;
    switch (n.op) {
      case Op::Not: v = !memo_[kids[0]]; break;
      case Op::And: v = std::all_of(kids.begin(), kids.end(), [&](FormulaId k) { return memo_[k] == 1; }); break;
      case Op::Or: v = std::any_of(kids.begin(), kids.end(), [&](FormulaId k) { return memo_[k] == 1; }); break;
      case Op::Xor: for (FormulaId k : kids) v ^= memo_[k] == 1; break;
      default: break;
    }
    set(f, v);
    stack_.pop_back();
  }
  return memo_[root] == 1;
}

Support support(const FormulaStore& store, std::span<const FormulaId> roots) {
  Support s;
  // Visited marks by generation, kept per thread: a call costs the size of
  // the formula, not of the store (the enumerator asks for the support of
  // every goal several times; the mailbot's store at 64 letters is large).
  thread_local std::vector<std::uint32_t> seen;
  thread_local std::uint32_t generation = 0;
  if (seen.size() < store.size()) seen.resize(store.size(), 0);
  if (++generation == 0) {
    std::fill(seen.begin(), seen.end(), 0);
    generation = 1;
  }
  thread_local std::vector<FormulaId> stack;
  stack.assign(roots.begin(), roots.end());
  while (!stack.empty()) {
    FormulaId f = stack.back();
    stack.pop_back();
    if (seen[f] == generation) continue;
    seen[f] = generation;
    const auto& n = store.node(f);
    if (n.op == Op::Var) (n.primed ? s.next : s.current).push_back(n.var);
    for (FormulaId k : store.children(f)) stack.push_back(k);
  }
  for (auto* v : {&s.current, &s.next}) {
    std::sort(v->begin(), v->end());
    v->erase(std::unique(v->begin(), v->end()), v->end());
  }
  return s;
}

Support support(const FormulaStore& store, FormulaId f) {
  FormulaId r[1] = {f};
  return support(store, std::span<const FormulaId>(r));
}

std::string to_prefix(const Spec& spec, FormulaId root) {
  const auto& store = spec.formulas;
  std::string out;
  std::function<void(FormulaId)> rec = [&](FormulaId f) {
    const auto& n = store.node(f);
    auto kids = store.children(f);
    switch (n.op) {
      case Op::False: out += "0"; return;
      case Op::True: out += "1"; return;
      case Op::Var: out += spec.var_name(n.var); if (n.primed) out += "'"; return;
      case Op::Not: out += "! "; rec(kids[0]); return;
      default: {
        const char* sym = n.op == Op::And ? "& " : n.op == Op::Or ? "| " : "^ ";
        // n-ary nodes become right-nested binary operators.
        for (std::size_t i = 0; i + 1 < kids.size(); ++i) out += sym;
        for (std::size_t i = 0; i < kids.size(); ++i) {
          if (i) out += ' ';
          rec(kids[i]);
        }
      }
    }
  };
  rec(root);
  return out;
}

namespace {
// to_infix's walk, appending to one string (no string per node: the
// executor names its 67 goals at every resynthesis).
void append_infix(const Spec& spec, FormulaId f, std::string& out) {
  const auto& store = spec.formulas;
  const auto& n = store.node(f);
  auto kids = store.children(f);
  switch (n.op) {
    case Op::False: out += "false"; return;
    case Op::True: out += "true"; return;
    case Op::Var:
      if (n.primed) out += "next(";
      out += spec.var_name(n.var);
      if (n.primed) out += ')';
      return;
    case Op::Not: {
      const auto& k = store.node(kids[0]);
      const bool bare = k.op == Op::Var || k.op == Op::Not;
      out += bare ? "!" : "!(";
      append_infix(spec, kids[0], out);
      if (!bare) out += ')';
      return;
    }
    default: {
      const char* sym = n.op == Op::And ? " & " : n.op == Op::Or ? " | " : " ^ ";
      for (std::size_t i = 0; i < kids.size(); ++i) {
        if (i) out += sym;
        const auto& k = store.node(kids[i]);
        const bool paren = k.op == Op::And || k.op == Op::Or || k.op == Op::Xor;
        if (paren) out += '(';
        append_infix(spec, kids[i], out);
        if (paren) out += ')';
      }
      return;
    }
  }
}
}  // namespace

std::string to_infix(const Spec& spec, FormulaId root) {
  std::string out;
  append_infix(spec, root, out);
  return out;
}

}  // namespace gr1x
