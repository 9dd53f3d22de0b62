// add_goals(): the game's goal sets, once every state and edge is known
// (see enumerate_finish.hpp). Beside build_indexes(), maybe on another thread.
#include <algorithm>
#include <optional>
#include <unordered_map>
#include <vector>

#include "enumerate_finish.hpp"

namespace gr1x::enumeration {

namespace {

// A one-step goal evaluated on 64 states at once: each variable it reads is
// a column (bit j: its value in state j of the block), and the formula's
// nodes, in post-order, are word operations. The mailbot on 1,000 regions
// has 68 goals on 2,000 states: one evaluation per state was 15% of its
// build.
// What the evaluators of one build share while they are laid out: the node
// of each formula id (kNoNode outside the goal being laid out) and a stack
// of children's nodes, so that a goal's layout allocates only its own
// arrays (the mailbot at 64 letters: 67 goals, 3 of them over 64 letters).
struct BlockLayout {
  static constexpr std::uint32_t kNoNode = ~std::uint32_t{0};
  explicit BlockLayout(const FormulaStore& store) : node_of(store.size(), kNoNode) {}
  std::vector<std::uint32_t> node_of;
  std::vector<FormulaId> laid_out;
  std::vector<std::uint32_t> kids;
};

class BlockEvaluator {
 public:
  BlockEvaluator(const FormulaStore& store, FormulaId f, BlockLayout& layout) : store_(store) {
    order(f, layout);
    for (FormulaId g : layout.laid_out) layout.node_of[g] = BlockLayout::kNoNode;
    layout.laid_out.clear();
    value_.resize(nodes_.size());
  }
  const std::vector<VarId>& vars() const { return vars_; }
  // columns[i]: vars()[i]'s values in the block.
  std::uint64_t evaluate(const std::vector<std::uint64_t>& columns) {
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      const Node& n = nodes_[i];
      std::uint64_t v = 0;
      switch (n.op) {
        case Op::False: v = 0; break;
        case Op::True: v = ~std::uint64_t{0}; break;
        case Op::Var: v = columns[n.var_slot]; break;
        case Op::Not: v = ~value_[kids_[n.first]]; break;
        case Op::And:
          v = ~std::uint64_t{0};
          for (std::uint32_t k = n.first; k < n.last; ++k) v &= value_[kids_[k]];
          break;
        case Op::Or:
          for (std::uint32_t k = n.first; k < n.last; ++k) v |= value_[kids_[k]];
          break;
        case Op::Xor:
          for (std::uint32_t k = n.first; k < n.last; ++k) v ^= value_[kids_[k]];
          break;
      }
      value_[i] = v;
    }
    return value_.back();
  }

 private:
  struct Node {
    Op op;
    std::uint32_t var_slot = 0, first = 0, last = 0;
  };
  std::uint32_t order(FormulaId f, BlockLayout& layout) {
    if (layout.node_of[f] != BlockLayout::kNoNode) return layout.node_of[f];
    const auto& fn = store_.node(f);
    const std::size_t base = layout.kids.size();
    for (FormulaId k : store_.children(f)) {
      const std::uint32_t kid = order(k, layout);
      layout.kids.push_back(kid);
    }
    Node n;
    n.op = fn.op;
    if (fn.op == Op::Var) {
      // Primed or not, a one-step goal reads the state's own value.
      auto it = std::find(vars_.begin(), vars_.end(), fn.var);
      n.var_slot = static_cast<std::uint32_t>(it - vars_.begin());
      if (it == vars_.end()) vars_.push_back(fn.var);
    }
    n.first = static_cast<std::uint32_t>(kids_.size());
    kids_.insert(kids_.end(), layout.kids.begin() + static_cast<std::ptrdiff_t>(base), layout.kids.end());
    layout.kids.resize(base);
    n.last = static_cast<std::uint32_t>(kids_.size());
    nodes_.push_back(n);
    layout.laid_out.push_back(f);
    return layout.node_of[f] = static_cast<std::uint32_t>(nodes_.size() - 1);
  }
  const FormulaStore& store_;
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> kids_;
  std::vector<VarId> vars_;
  std::vector<std::uint64_t> value_;
};

}  // namespace

void add_goals(const EnumerationContext& ctx, PartialEvaluator& eval, BuiltGraph& built) {
  GameGraph& g = built.graph;
  const std::size_t n = g.state_bundle.size();
  const std::size_t W = ctx.words;
  // Goals evaluated 64 states at a time, filled in after the loop below:
  // each block of states is transposed once into columns of every variable
  // such a goal reads, not once per goal (the mailbot at 64 letters has 66
  // goals, most over the same region and letter variables).
  struct BlockGoal {
    int side;
    std::size_t index;
    BlockEvaluator block;
  };
  std::vector<BlockGoal> block_goals;
  std::optional<BlockLayout> layout;  // made at the first block goal
  for (int side = 0; side < 2; ++side) {
    const auto& part = side == 0 ? ctx.spec.env_liveness : ctx.spec.sys_liveness;
    auto& goals = side == 0 ? g.env_goals : g.sys_goals;
    for (std::size_t i = 0; i < part.size(); ++i) {
      Goal goal;
      const FormulaId f = part[i];
      const Support& s = ctx.liveness_support[(side == 0 ? 0 : ctx.spec.env_liveness.size()) + i];  // of f
      if (!s.current.empty() && !s.next.empty()) {
        goal.kind = Goal::Kind::Edge;
        goal.edges = Bitset(g.successors.size());
        const auto& bits = built.edge_labels[ctx.edge_goal_index(side == 0, i)];
        for (std::size_t w = 0; w < goal.edges.num_words() && w < bits.size(); ++w) goal.edges.word(w) = bits[w];
      } else {
        // One-step goals are state sets: unprimed ones read the state as
        // current, primed ones as next; both are just the state's valuation.
        goal.states = Bitset(n);
        // A goal over bundle-key variables only (the grid's pending bits and
        // region) is one evaluation per bundle.
        bool on_key = true;
        for (const auto* vars : {&s.current, &s.next})
          for (VarId v : *vars) on_key = on_key && has_var(ctx.key_mask, v);
        if (on_key) {
          const detail::Program prog = detail::compile_program(eval.residuals(), eval.residual(f, nullptr));
          std::vector<char> holds(g.num_bundles());
          // 64 bundles at a time, a bit lane each (CleanRooms: 4 % of its build one by one).
          for (std::size_t b = 0; b < holds.size(); b += 64) {
            const std::size_t count = std::min<std::size_t>(64, holds.size() - b);
            const std::uint64_t lanes = prog.evaluate_lanes(built.bundle_keys.data() + b * W, count, W);
            for (std::size_t j = 0; j < count; ++j) holds[b + j] = static_cast<char>((lanes >> j) & 1u);
          }
          for (StateId t = 0; t < n; ++t)
            if (holds[g.state_bundle[t]]) goal.states.set(t);
        } else {
          if (!layout) layout.emplace(ctx.store);
          block_goals.push_back({side, goals.size(), BlockEvaluator(ctx.store, f, *layout)});
        }
      }
      goals.push_back(std::move(goal));
    }
    if (goals.empty()) {
      Goal all;
      all.states = Bitset(n, true);
      goals.push_back(std::move(all));
    }
  }
  if (block_goals.empty()) return;
  // The variables the block goals read, each with its column in `columns`.
  std::vector<VarId> read;
  for (const auto& bg : block_goals) read.insert(read.end(), bg.block.vars().begin(), bg.block.vars().end());
  std::sort(read.begin(), read.end());
  read.erase(std::unique(read.begin(), read.end()), read.end());
  std::unordered_map<VarId, std::uint32_t> column_of;
  for (std::uint32_t c = 0; c < read.size(); ++c) column_of.emplace(read[c], c);
  std::vector<std::vector<std::uint32_t>> slots(block_goals.size());
  for (std::size_t k = 0; k < block_goals.size(); ++k)
    for (VarId v : block_goals[k].block.vars()) slots[k].push_back(column_of.at(v));
  std::vector<std::uint64_t> columns(read.size()), goal_columns;
  for (std::size_t begin = 0; begin < n; begin += 64) {
    const std::size_t end = std::min<std::size_t>(n, begin + 64);
    std::fill(columns.begin(), columns.end(), 0);
    for (std::size_t t = begin; t < end; ++t) {
      const std::uint64_t* val = g.valuations.data() + t * W;
      for (std::size_t c = 0; c < read.size(); ++c) columns[c] |= ((val[read[c] / 64] >> (read[c] % 64)) & 1u) << (t - begin);
    }
    for (std::size_t k = 0; k < block_goals.size(); ++k) {
      goal_columns.resize(slots[k].size());
      for (std::size_t v = 0; v < slots[k].size(); ++v) goal_columns[v] = columns[slots[k][v]];
      std::uint64_t holds = block_goals[k].block.evaluate(goal_columns);
      if (end - begin < 64) holds &= (std::uint64_t{1} << (end - begin)) - 1;
      // States are numbered from 0: block `begin` is Bitset word begin / 64.
      auto& goals = block_goals[k].side == 0 ? g.env_goals : g.sys_goals;
      goals[block_goals[k].index].states.word(begin / 64) = holds;
    }
  }
}

}  // namespace gr1x::enumeration
