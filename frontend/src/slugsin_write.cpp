// The slugsin writer (format: gr1x/slugsin.hpp).
#include <algorithm>
#include <ostream>
#include <sstream>
#include <vector>

#include "gr1x/slugsin.hpp"
#include "slugsin_format.hpp"

namespace gr1x {

using slugsin::kInputHeader;
using slugsin::kOutputHeader;
using slugsin::quoted;

namespace {

// Renders formulas in prefix notation. Compound subformulas that occur more
// than once in a formula's DAG become elements of one `$` block, referenced
// with `? i`: plain tree rendering can be exponential in the DAG's size.
// Scratch arrays are sized to the store once and reset after each formula, so
// writing a spec costs time linear in its formulas' DAGs.
class PrefixWriter {
 public:
  explicit PrefixWriter(const Spec& spec)
      : spec_(spec), store_(spec.formulas), refs_(store_.size(), 0), slot_(store_.size(), kNoSlot) {}

  std::string render(FormulaId root) {
    count_references(root);
    std::vector<FormulaId> shared = shared_in_postorder(root);
    std::string out;
    if (!shared.empty()) {
      out += "$ " + std::to_string(shared.size() + 1);
      for (std::size_t i = 0; i < shared.size(); ++i) slot_[shared[i]] = static_cast<std::uint32_t>(i);
      for (FormulaId f : shared) emit(f, out);
    }
    emit(root, out);
    for (FormulaId f : touched_) {
      refs_[f] = 0;
      slot_[f] = kNoSlot;
    }
    touched_.clear();
    return out;
  }

 private:
  static constexpr std::uint32_t kNoSlot = ~std::uint32_t{0};

  static bool is_compound(const FormulaNode& n) {
    return n.op == Op::Not || n.op == Op::And || n.op == Op::Or || n.op == Op::Xor;
  }

  // refs_[f] = number of parent edges into f within root's DAG (root: 1).
  void count_references(FormulaId root) {
    std::vector<FormulaId> stack{root};
    refs_[root] = 1;
    touched_.push_back(root);
    while (!stack.empty()) {
      const FormulaId f = stack.back();
      stack.pop_back();
      for (FormulaId k : store_.children(f)) {
        if (refs_[k]++ == 0) {
          touched_.push_back(k);
          stack.push_back(k);
        }
      }
    }
  }

  // The shared compound nodes, children before parents.
  std::vector<FormulaId> shared_in_postorder(FormulaId root) {
    std::vector<FormulaId> order;
    // slot_ marks visited nodes during the walk; real slots are assigned later.
    std::vector<std::pair<FormulaId, std::size_t>> stack{{root, 0}};
    slot_[root] = 0;
    while (!stack.empty()) {
      auto& [f, next_child] = stack.back();
      const auto kids = store_.children(f);
      if (next_child < kids.size()) {
        const FormulaId k = kids[next_child++];
        if (slot_[k] == kNoSlot) {
          slot_[k] = 0;
          stack.push_back({k, 0});
        }
        continue;
      }
      if (f != root && refs_[f] >= 2 && is_compound(store_.node(f))) order.push_back(f);
      stack.pop_back();
    }
    for (FormulaId f : touched_) slot_[f] = kNoSlot;
    return order;
  }

  // Appends f in prefix notation; shared nodes below f become `? i`.
  void emit(FormulaId f, std::string& out) {
    std::vector<FormulaId> stack{f};
    bool top = true;
    while (!stack.empty()) {
      const FormulaId g = stack.back();
      stack.pop_back();
      if (!out.empty()) out += ' ';
      if (!top && slot_[g] != kNoSlot) {
        out += "? " + std::to_string(slot_[g]);
        continue;
      }
      top = false;
      const FormulaNode& n = store_.node(g);
      const auto kids = store_.children(g);
      switch (n.op) {
        case Op::False: out += '0'; break;
        case Op::True: out += '1'; break;
        case Op::Var:
          out += spec_.var_name(n.var);
          if (n.primed) out += '\'';
          break;
        case Op::Not: out += '!'; break;
        case Op::And:
        case Op::Or:
        case Op::Xor: {
          // n-ary nodes become nested binary operators, as to_prefix writes them.
          const char sym = n.op == Op::And ? '&' : n.op == Op::Or ? '|' : '^';
          for (std::size_t i = 0; i + 1 < kids.size(); ++i) {
            if (i) out += ' ';
            out += sym;
          }
          break;
        }
      }
      for (std::size_t i = kids.size(); i-- > 0;) stack.push_back(kids[i]);
    }
  }

  const Spec& spec_;
  const FormulaStore& store_;
  std::vector<std::uint32_t> refs_;
  std::vector<std::uint32_t> slot_;
  std::vector<FormulaId> touched_;
};

// Where a variable is first used, for an error about its name: the origin
// of the first formula that mentions it, or the spec's file.
SourceLocation first_use(const Spec& spec, VarId v) {
  for (SpecPart part : kSpecParts) {
    const auto& formulas = spec.part(part);
    const auto& origins = spec.origins(part);
    for (std::size_t i = 0; i < formulas.size() && i < origins.size(); ++i) {
      const Support s = support(spec.formulas, formulas[i]);
      if (std::binary_search(s.current.begin(), s.current.end(), v) ||
          std::binary_search(s.next.begin(), s.next.end(), v))
        return origins[i].where;
    }
  }
  return {spec.name.empty() ? std::string("<spec>") : spec.name, 0, 0};
}

}  // namespace

void write_slugsin(std::ostream& out, const Spec& spec) {
  for (VarId v = 0; v < spec.num_vars(); ++v)
    if (!is_slugsin_variable_name(spec.var_name(v)))
      throw Error(ErrorKind::Input,
                  "variable name " + quoted(spec.var_name(v)) +
                      " cannot be written as slugsin (it must be one UTF-8 token without ' or control "
                      "characters, and not one of ! & | ^ $ ? 0 1)",
                  first_use(spec, v));
  if (!spec.name.empty()) {
    std::string name = spec.name;
    for (char& c : name)
      if (c == '\n' || c == '\r') c = ' ';
    out << "# " << name << " (written by gr1x)\n";
  }
  PrefixWriter writer(spec);
  out << kInputHeader << '\n';
  for (const auto& name : spec.inputs) out << name << '\n';
  out << '\n' << kOutputHeader << '\n';
  for (const auto& name : spec.outputs) out << name << '\n';
  for (SpecPart part : kSpecParts) {
    out << '\n' << slugsin_section(part) << '\n';
    for (FormulaId f : spec.part(part)) out << writer.render(f) << '\n';
  }
}

std::string to_slugsin(const Spec& spec) {
  std::ostringstream out;
  write_slugsin(out, spec);
  return out.str();
}


}  // namespace gr1x
