#include "grid_spec.hpp"

#include <algorithm>

#include "gr1x/error.hpp"

namespace gr1x::bench {

const char* to_string(RegionEncoding e) { return e == RegionEncoding::OneHot ? "onehot" : "binary"; }

GridLayout grid_layout(const GridSpecOptions& o) {
  if (o.regions == 0) throw Error(ErrorKind::Usage, "grid spec: at least one region is needed");
  GridLayout g;
  g.regions = o.regions;
  g.columns = o.columns;
  if (g.columns == 0) {
    g.columns = 1;
    while (g.columns * g.columns < o.regions) ++g.columns;
  }
  if (g.columns > o.regions) g.columns = o.regions;
  g.rows = (o.regions + g.columns - 1) / g.columns;
  g.home = 0;
  for (std::size_t i = 0; i < o.letters; ++i)
    g.offices.push_back(o.regions == 1 ? 0 : 1 + i * (o.regions - 1) / o.letters);
  g.neighbours.resize(o.regions);
  for (std::size_t r = 0; r < o.regions; ++r) {
    const std::size_t row = r / g.columns, col = r % g.columns;
    auto& nb = g.neighbours[r];
    if (row > 0) nb.push_back(r - g.columns);
    if (col > 0) nb.push_back(r - 1);
    if (col + 1 < g.columns && r + 1 < o.regions) nb.push_back(r + 1);
    if (r + g.columns < o.regions) nb.push_back(r + g.columns);
  }
  return g;
}

std::string grid_spec_name(const GridSpecOptions& o) {
  std::string name = std::string("grid-") + to_string(o.encoding) + "-N" + std::to_string(o.regions) +
                     "-M" + std::to_string(o.letters);
  if (o.blocked) name += "-blocked";
  if (!o.letter_waits_for_delivery) name += "-free";
  if (o.encoding == RegionEncoding::OneHot && o.one_hot_style == OneHotStyle::Ltlmop) name += "-ltlmop";
  return name;
}

namespace {

// Builds the region encoding: at(r) over current or next values.
class Regions {
 public:
  Regions(Spec& spec, const GridSpecOptions& o)
      : f_(spec.formulas), n_(o.regions), enc_(o.encoding), ltlmop_(o.one_hot_style == OneHotStyle::Ltlmop) {
    if (enc_ == RegionEncoding::OneHot) {
      for (std::size_t r = 0; r < n_; ++r) first_ = std::min(first_, spec.add_output("r" + std::to_string(r)));
      bits_ = n_;
    } else {
      bits_ = 1;
      while ((std::size_t{1} << bits_) < n_) ++bits_;
      for (std::size_t b = 0; b < bits_; ++b) first_ = std::min(first_, spec.add_output("rbit" + std::to_string(b)));
    }
    for (int p = 0; p < 2; ++p) at_[p].assign(n_, FormulaStore::kFalse);
  }

  // The region is r (one-hot: exactly r; binary: the code of r).
  FormulaId at(std::size_t r, bool primed) {
    FormulaId& memo = at_[primed][r];
    if (memo != FormulaStore::kFalse) return memo;
    std::vector<FormulaId> lits;
    lits.reserve(bits_);
    for (std::size_t b = 0; b < bits_; ++b) {
      const bool on = enc_ == RegionEncoding::OneHot ? b == r : ((r >> b) & 1u) != 0;
      const FormulaId v = f_.var(bit(b), primed);
      lits.push_back(on ? v : f_.negate(v));
    }
    return memo = f_.conj(lits);
  }
  // Where the robot may be next, coming from r (one-hot clauses: the bits;
  // LTLMoP style: the only'(q) terms; binary: the codes).
  FormulaId may_go(const std::vector<std::size_t>& to) {
    std::vector<FormulaId> terms;
    for (std::size_t q : to) terms.push_back(enc_ == RegionEncoding::OneHot && !ltlmop_ ? weak_at(q, true) : at(q, true));
    return f_.disj(terms);
  }
  // The region bit for r alone (one-hot), or at(r) (binary).
  FormulaId weak_at(std::size_t r, bool primed) {
    return enc_ == RegionEncoding::OneHot ? f_.var(bit(r), primed) : at(r, primed);
  }
  // The next region is a valid region (one-hot: exactly one bit; binary: code' < N).
  FormulaId valid_next() {
    if (enc_ == RegionEncoding::OneHot && !ltlmop_) {
      // at least one, and pairwise at most one
      std::vector<FormulaId> clauses, some;
      for (std::size_t q = 0; q < n_; ++q) some.push_back(weak_at(q, true));
      clauses.push_back(f_.disj(some));
      for (std::size_t p = 0; p < n_; ++p)
        for (std::size_t q = p + 1; q < n_; ++q)
          clauses.push_back(f_.disj(f_.negate(some[p]), f_.negate(some[q])));
      return f_.conj(clauses);
    }
    if (enc_ == RegionEncoding::OneHot) {
      std::vector<FormulaId> only;
      for (std::size_t r = 0; r < n_; ++r) only.push_back(at(r, true));
      return f_.disj(only);
    }
    if ((std::size_t{1} << bits_) == n_) return FormulaStore::kTrue;
    // code < N, from the least significant bit up: lt_b is "bits 0..b of the code < bits 0..b of N".
    FormulaId lt = FormulaStore::kFalse;
    for (std::size_t b = 0; b < bits_; ++b) {
      const FormulaId x = f_.var(bit(b), true);
      lt = ((n_ >> b) & 1u) ? f_.disj(f_.negate(x), lt) : f_.conj(f_.negate(x), lt);
    }
    return lt;
  }
  // The region does not change.
  FormulaId stays() {
    std::vector<FormulaId> same;
    for (std::size_t b = 0; b < bits_; ++b) same.push_back(f_.iff(f_.var(bit(b), true), f_.var(bit(b), false)));
    return f_.conj(same);
  }

 private:
  VarId bit(std::size_t b) const { return first_ + static_cast<VarId>(b); }
  FormulaStore& f_;
  std::size_t n_;
  RegionEncoding enc_;
  bool ltlmop_;
  std::size_t bits_ = 0;
  VarId first_ = ~VarId{0};
  std::vector<FormulaId> at_[2];
};

}  // namespace

Spec make_grid_spec(const GridSpecOptions& o) {
  const GridLayout g = grid_layout(o);
  Spec spec;
  spec.name = grid_spec_name(o);
  FormulaStore& f = spec.formulas;
  const std::size_t m = o.letters;

  std::vector<VarId> letter(m), pending(m);
  for (std::size_t i = 0; i < m; ++i) letter[i] = spec.add_input("letter_" + std::to_string(i));
  const VarId blocked = o.blocked ? spec.add_input("blocked") : 0;
  Regions regions(spec, o);
  for (std::size_t i = 0; i < m; ++i) pending[i] = spec.add_output("pending_" + std::to_string(i));

  // θe, θs
  for (std::size_t i = 0; i < m; ++i) spec.env_init.push_back(f.negate(f.var(letter[i])));
  if (o.blocked) spec.env_init.push_back(f.negate(f.var(blocked)));
  spec.sys_init.push_back(regions.at(g.home, false));
  for (std::size_t i = 0; i < m; ++i) spec.sys_init.push_back(f.negate(f.var(pending[i])));

  // ρe
  if (o.letter_waits_for_delivery)
    for (std::size_t i = 0; i < m; ++i)
      spec.env_safety.push_back(f.implies(f.var(pending[i]), f.negate(f.var(letter[i], true))));

  // ρs: topology, valid region, pending bits, blocking.
  for (std::size_t r = 0; r < o.regions; ++r) {
    std::vector<std::size_t> to{r};
    to.insert(to.end(), g.neighbours[r].begin(), g.neighbours[r].end());
    spec.sys_safety.push_back(f.implies(regions.weak_at(r, false), regions.may_go(to)));
  }
  if (FormulaId v = regions.valid_next(); !f.is_true(v)) spec.sys_safety.push_back(v);
  for (std::size_t i = 0; i < m; ++i) {
    const FormulaId next = f.conj(f.disj(f.var(pending[i]), f.var(letter[i], true)),
                                  f.negate(regions.weak_at(g.offices[i], true)));
    spec.sys_safety.push_back(f.iff(f.var(pending[i], true), next));
  }
  if (o.blocked) spec.sys_safety.push_back(f.implies(f.var(blocked, true), regions.stays()));

  // Je, Js
  if (o.blocked) spec.env_liveness.push_back(f.negate(f.var(blocked)));
  for (std::size_t i = 0; i < m; ++i) spec.sys_liveness.push_back(f.negate(f.var(pending[i])));
  spec.sys_liveness.push_back(regions.weak_at(g.home, false));
  return spec;
}

GridCounts expected_counts(const GridSpecOptions& o) {
  const GridLayout g = grid_layout(o);
  const std::uint64_t b = o.blocked ? 2 : 1;
  GridCounts c;
  for (std::size_t r = 0; r < o.regions; ++r) {
    std::uint64_t states = 1, bundles = 1, choices = 1;
    for (std::size_t i = 0; i < o.letters; ++i) {
      const bool office = g.offices[i] == r;
      states *= office ? 2 : 3;
      bundles *= office ? 1 : 2;
      choices *= office ? 2 : (o.letter_waits_for_delivery ? 3 : 4);
    }
    c.states += b * states;
    c.bundles += bundles;
    c.choices += b * choices;
    c.edges += choices * (g.neighbours[r].size() + 1 + (o.blocked ? 1 : 0));
  }
  return c;
}

}  // namespace gr1x::bench
