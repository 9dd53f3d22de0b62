// gr1x — the GR(1) specification IR.
//
// Front ends (slugsin, Structured English, LTL) produce a Spec; the game
// enumerator and the engines consume it. Variables are Boolean, inputs first
// then outputs, in declaration order: variable index v < num_inputs() is an
// environment input, otherwise a system output. Formulas live in one
// hash-consed DAG (FormulaStore), so shared subformulas are stored once; a
// variable occurrence is either the current value (x, y) or the next (x', y').
// Semantics: docs/semantics.md (Piterman, Pnueli, Sa'ar 2006).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "gr1x/error.hpp"

namespace gr1x {

using FormulaId = std::uint32_t;
using VarId = std::uint32_t;

enum class Op : std::uint8_t { False, True, Var, Not, And, Or, Xor };

struct FormulaNode {
  Op op;
  bool primed;          // Var only: the next-step value
  VarId var;            // Var only
  std::uint32_t first;  // And/Or/Xor/Not: offset of the children in the store
  std::uint32_t arity;  // number of children (Not: 1)
};

// A hash-consed formula DAG with light, always-sound simplification
// (constant folding, double negation, flattening of nested And/Or,
// duplicate removal). Ids are stable; nodes are never removed.
class FormulaStore {
 public:
  FormulaStore();

  FormulaId constant(bool value) const { return value ? kTrue : kFalse; }
  FormulaId var(VarId v, bool primed = false);
  FormulaId negate(FormulaId f);
  FormulaId conj(std::span<const FormulaId> fs);
  FormulaId disj(std::span<const FormulaId> fs);
  FormulaId conj(FormulaId a, FormulaId b) { FormulaId p[2] = {a, b}; return conj(p); }
  FormulaId disj(FormulaId a, FormulaId b) { FormulaId p[2] = {a, b}; return disj(p); }
  FormulaId exclusive_or(FormulaId a, FormulaId b);
  FormulaId implies(FormulaId a, FormulaId b) { return disj(negate(a), b); }
  FormulaId iff(FormulaId a, FormulaId b) { return negate(exclusive_or(a, b)); }

  const FormulaNode& node(FormulaId f) const { return nodes_[f]; }
  // The node with exactly this operator, variable and children (in this
  // order), or kNotFound: a lookup, no simplification, nothing added.
  static constexpr FormulaId kNotFound = ~FormulaId{0};
  FormulaId find(Op op, std::span<const FormulaId> kids, VarId v = 0, bool primed = false) const;
  std::span<const FormulaId> children(FormulaId f) const {
    const auto& n = nodes_[f];
    return {children_.data() + n.first, n.arity};
  }
  std::size_t size() const { return nodes_.size(); }
  // Nodes on the longest path from f to a leaf (a variable or constant: 1).
  // The formula walkers recurse on it: front ends and build_game refuse
  // formulas deeper than kMaxDepth, which every walker handles on an 8 MiB
  // stack even under AddressSanitizer (10,000 levels overflowed there).
  std::uint32_t depth(FormulaId f) const { return depth_[f]; }
  static constexpr std::uint32_t kMaxDepth = 2000;
  // "formula nested N levels deep; gr1x accepts at most kMaxDepth", for f.
  std::string depth_error(FormulaId f) const;
  bool is_true(FormulaId f) const { return f == kTrue; }
  bool is_false(FormulaId f) const { return f == kFalse; }

  static constexpr FormulaId kFalse = 0;
  static constexpr FormulaId kTrue = 1;

 private:
  FormulaId make(Op op, std::span<const FormulaId> kids, VarId v = 0, bool primed = false);
  FormulaId nary(Op op, std::span<const FormulaId> fs);

  std::vector<FormulaNode> nodes_;
  std::vector<std::uint32_t> depth_;  // per node, see depth()
  std::vector<FormulaId> children_;
  // Hash-consing index: open addressing over node ids, compared against the
  // nodes themselves (no key is allocated per lookup).
  std::uint64_t hash(Op op, std::span<const FormulaId> kids, VarId v, bool primed) const;
  void grow_index();
  std::vector<FormulaId> index_;  // power of two; kNoNode = empty
  // nary()'s flattened operands, kept between calls (the executor's
  // translation builds ~1,000 n-ary nodes per resynthesis).
  std::vector<FormulaId> nary_scratch_;
};

// Where a section entry came from (for error messages and `gr1x compile`).
struct Origin {
  SourceLocation where;
  std::string text;  // the source line or sentence
};

// The six parts of a GR(1) specification, in the order slugsin lists them.
// Code that treats every part alike loops over kSpecParts and uses
// Spec::part() / Spec::origins(), instead of naming the six fields.
enum class SpecPart : std::uint8_t { EnvInit, SysInit, EnvSafety, SysSafety, EnvLiveness, SysLiveness };
inline constexpr SpecPart kSpecParts[] = {SpecPart::EnvInit,   SpecPart::SysInit,     SpecPart::EnvSafety,
                                          SpecPart::SysSafety, SpecPart::EnvLiveness, SpecPart::SysLiveness};
// "env init", "sys init", "env safety", "sys safety", "env liveness", "sys liveness".
const char* to_string(SpecPart part);
// The slugsin section header: "[ENV_INIT]", …, "[SYS_LIVENESS]".
const char* slugsin_section(SpecPart part);
inline bool is_liveness(SpecPart p) { return p == SpecPart::EnvLiveness || p == SpecPart::SysLiveness; }
inline bool is_environment(SpecPart p) {
  return p == SpecPart::EnvInit || p == SpecPart::EnvSafety || p == SpecPart::EnvLiveness;
}

// The six parts of a GR(1) specification. Each part is a list of formulas:
// init and safety parts are conjoined, each liveness entry is one goal. An
// empty init or safety part is `true`; an empty liveness part means one goal
// `true`.
struct Spec {
  std::string name;  // usually the file name
  std::vector<std::string> inputs;
  std::vector<std::string> outputs;
  FormulaStore formulas;

  std::vector<FormulaId> env_init;      // over x
  std::vector<FormulaId> sys_init;      // over x, y
  std::vector<FormulaId> env_safety;    // over x, y, x'
  std::vector<FormulaId> sys_safety;    // over x, y, x', y'
  std::vector<FormulaId> env_liveness;  // over x, y (and x', y' in slugs)
  std::vector<FormulaId> sys_liveness;

  // Optional, parallel to the part vectors when non-empty.
  std::vector<Origin> env_init_origin, sys_init_origin, env_safety_origin,
      sys_safety_origin, env_liveness_origin, sys_liveness_origin;

  std::vector<FormulaId>& part(SpecPart p);
  const std::vector<FormulaId>& part(SpecPart p) const;
  std::vector<Origin>& origins(SpecPart p);
  const std::vector<Origin>& origins(SpecPart p) const;

  std::size_t num_inputs() const { return inputs.size(); }
  std::size_t num_outputs() const { return outputs.size(); }
  std::size_t num_vars() const { return inputs.size() + outputs.size(); }
  bool is_input(VarId v) const { return v < inputs.size(); }
  const std::string& var_name(VarId v) const {
    return v < inputs.size() ? inputs[v] : outputs[v - inputs.size()];
  }
  // Index of the variable with this exact name, or -1.
  std::int64_t find_var(std::string_view name) const;
  VarId add_input(std::string name);
  VarId add_output(std::string name);  // outputs may be added after inputs only
};

// A packed valuation of all variables: bit v of word v/64 is variable v.
using Valuation = std::span<const std::uint64_t>;

inline bool value_of(Valuation val, VarId v) { return (val[v / 64] >> (v % 64)) & 1u; }

// Evaluates f with unprimed variables read from `current` and primed ones
// from `next`. Plain recursion with a memo; meant for tests, the reference
// engine and one-off checks, not hot loops.
bool evaluate(const FormulaStore& store, FormulaId f, Valuation current, Valuation next);

// Support of a formula: which variables occur unprimed and which primed.
struct Support {
  std::vector<VarId> current;  // sorted, unique
  std::vector<VarId> next;     // sorted, unique
};
Support support(const FormulaStore& store, FormulaId f);
Support support(const FormulaStore& store, std::span<const FormulaId> fs);

// Prefix (slugsin) rendering with variable names, `'` for primes.
std::string to_prefix(const Spec& spec, FormulaId f);
// Infix rendering (`!`, `&`, `|`, `^`, `next(...)` for primes) for messages.
std::string to_infix(const Spec& spec, FormulaId f);

}  // namespace gr1x
