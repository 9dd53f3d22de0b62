// CompiledFormula: the DNF as bit masks when it is small, else a flat program.
#include <algorithm>
#include <bit>
#include <optional>
#include <string>

#include "gr1x/formula_evaluator.hpp"

namespace gr1x {

namespace {

// A cube: 4 masks per word (current true, current false, next true, next
// false), as in CompiledFormula.
using Cube = std::vector<std::uint64_t>;
using Dnf = std::vector<Cube>;

// The DNF of f (positive) or of !f, at most max_cubes cubes, else nullopt.
// `budget` bounds the calls (a DAG with much sharing could otherwise take
// exponential time to find out that its DNF is too large).
class DnfBuilder {
 public:
  DnfBuilder(const FormulaStore& store, std::size_t words, std::size_t max_cubes)
      : store_(store), words_(words), max_cubes_(max_cubes) {}

  std::optional<Dnf> build(FormulaId f, bool positive) {
    if (++calls_ > kMaxCalls) return std::nullopt;
    const FormulaNode& n = store_.node(f);
    switch (n.op) {
      case Op::True:
      case Op::False:
        if ((n.op == Op::True) == positive) return Dnf{Cube(4 * words_, 0)};
        return Dnf{};
      case Op::Var: {
        Cube c(4 * words_, 0);
        c[4 * (n.var / 64) + (n.primed ? 2 : 0) + (positive ? 0 : 1)] |= std::uint64_t{1} << (n.var % 64);
        return Dnf{std::move(c)};
      }
      case Op::Not: return build(store_.children(f)[0], !positive);
      case Op::And:
      case Op::Or: {
        const bool product = (n.op == Op::And) == positive;
        Dnf acc;
        if (product) acc.push_back(Cube(4 * words_, 0));
        for (FormulaId k : store_.children(f)) {
          std::optional<Dnf> d = build(k, positive);
          if (!d) return std::nullopt;
          if (product) {
            std::optional<Dnf> p = multiply(acc, *d);
            if (!p) return std::nullopt;
            acc = std::move(*p);
          } else {
            acc.insert(acc.end(), d->begin(), d->end());
            if (acc.size() > max_cubes_) return std::nullopt;
          }
        }
        return acc;
      }
      case Op::Xor: {
        // Fold: a ^ b = (a & !b) | (!a & b), !(a ^ b) = (a & b) | (!a & !b).
        auto kids = store_.children(f);
        std::optional<Dnf> p = build(kids[0], true), q = build(kids[0], false);
        if (!p || !q) return std::nullopt;
        for (std::size_t i = 1; i < kids.size(); ++i) {
          std::optional<Dnf> kp = build(kids[i], true), kq = build(kids[i], false);
          if (!kp || !kq) return std::nullopt;
          std::optional<Dnf> a = multiply(*p, *kq), b = multiply(*q, *kp), c = multiply(*p, *kp),
                             d = multiply(*q, *kq);
          if (!a || !b || !c || !d || a->size() + b->size() > max_cubes_ || c->size() + d->size() > max_cubes_)
            return std::nullopt;
          a->insert(a->end(), b->begin(), b->end());
          c->insert(c->end(), d->begin(), d->end());
          p = std::move(a);
          q = std::move(c);
        }
        return positive ? p : q;
      }
    }
    return std::nullopt;
  }

 private:
  static constexpr std::size_t kMaxCalls = 100000;

  // Every conjunction of a cube of a and one of b, without the contradictory ones.
  std::optional<Dnf> multiply(const Dnf& a, const Dnf& b) const {
    Dnf out;
    for (const Cube& x : a)
      for (const Cube& y : b) {
        Cube c(4 * words_);
        bool consistent = true;
        for (std::size_t i = 0; i < c.size(); ++i) c[i] = x[i] | y[i];
        for (std::size_t w = 0; w < words_ && consistent; ++w)
          consistent = (c[4 * w] & c[4 * w + 1]) == 0 && (c[4 * w + 2] & c[4 * w + 3]) == 0;
        if (!consistent) continue;
        out.push_back(std::move(c));
        if (out.size() > max_cubes_) return std::nullopt;
      }
    return out;
  }

  const FormulaStore& store_;
  std::size_t words_, max_cubes_;
  std::size_t calls_ = 0;
};

std::size_t literals(const Cube& c) {
  std::size_t n = 0;
  for (std::uint64_t m : c) n += static_cast<std::size_t>(std::popcount(m));
  return n;
}

}  // namespace

CompiledFormula::CompiledFormula(const FormulaStore& store, FormulaId f, std::size_t words, std::size_t max_cubes)
    : words_(words) {
  // Every variable must fit the valuations (a caller's bug otherwise).
  for (VarId v : support(store, f).current)
    if (v / 64 >= words) throw Error(ErrorKind::Internal, "CompiledFormula: variable " + std::to_string(v) + " past the valuation");
  for (VarId v : support(store, f).next)
    if (v / 64 >= words) throw Error(ErrorKind::Internal, "CompiledFormula: variable " + std::to_string(v) + " past the valuation");
  std::optional<Dnf> dnf;
  if (max_cubes > 0) dnf = DnfBuilder(store, words, max_cubes).build(f, true);
  if (dnf) {
    dnf_ = true;
    clause_.assign(4 * words, 0);
    for (const Cube& c : *dnf) {
      const std::size_t n = literals(c);
      if (n == 0) always_true_ = true;
      else if (n == 1)
        for (std::size_t i = 0; i < c.size(); ++i) clause_[i] |= c[i];
      else {
        cubes_.insert(cubes_.end(), c.begin(), c.end());
        ++cube_count_;
      }
    }
    return;
  }
  // The program: the DAG's nodes in post-order, each once.
  dnf_ = false;
  std::vector<std::uint32_t> reg(store.size(), ~std::uint32_t{0});
  std::vector<std::pair<FormulaId, bool>> stack{{f, false}};
  while (!stack.empty()) {
    auto [g, expanded] = stack.back();
    if (reg[g] != ~std::uint32_t{0}) {
      stack.pop_back();
      continue;
    }
    const FormulaNode& n = store.node(g);
    auto kids = store.children(g);
    const bool leaf = n.op == Op::True || n.op == Op::False || n.op == Op::Var;
    if (!leaf && !expanded) {
      stack.back().second = true;
      for (FormulaId k : kids)
        if (reg[k] == ~std::uint32_t{0}) stack.push_back({k, false});
      continue;
    }
    Instruction ins{n.op, n.primed, n.var, static_cast<std::uint32_t>(args_.size()), 0};
    if (!leaf) {
      for (FormulaId k : kids) args_.push_back(reg[k]);
      ins.arity = static_cast<std::uint32_t>(kids.size());
    }
    reg[g] = static_cast<std::uint32_t>(program_.size());
    program_.push_back(ins);
    stack.pop_back();
  }
  registers_.assign(program_.size(), 0);
}

bool CompiledFormula::program_value(Valuation current, Valuation next) const {
  std::uint8_t* r = registers_.data();
  for (std::size_t i = 0; i < program_.size(); ++i) {
    const Instruction& ins = program_[i];
    const std::uint32_t* a = args_.data() + ins.first;
    std::uint8_t v = 0;
    switch (ins.op) {
      case Op::False: v = 0; break;
      case Op::True: v = 1; break;
      case Op::Var: v = static_cast<std::uint8_t>(value_of(ins.primed ? next : current, ins.var)); break;
      case Op::Not: v = static_cast<std::uint8_t>(!r[a[0]]); break;
      case Op::And:
        v = 1;
        for (std::uint32_t j = 0; j < ins.arity && v; ++j) v = r[a[j]];
        break;
      case Op::Or:
        for (std::uint32_t j = 0; j < ins.arity && !v; ++j) v = r[a[j]];
        break;
      case Op::Xor:
        for (std::uint32_t j = 0; j < ins.arity; ++j) v ^= r[a[j]];
        break;
    }
    r[i] = v;
  }
  return r[program_.size() - 1] != 0;
}

}  // namespace gr1x
