// build_game(): enumerates the reachable game graph (layout in gr1x/game.hpp).
//
// BFS from the initial states. Each new state is mapped to its bundle (its
// valuation masked to the current-state variables the transitions read); a
// new bundle gets its environment moves x' and, per move, the system answers
// (x', y') from the move searches of move_search.hpp. Successor valuations
// are looked up in (or added to) an open-addressing table over the packed
// valuations, so state ids come out in BFS order.
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <unordered_map>

#include "gr1x/game.hpp"
#include "move_search.hpp"

namespace gr1x {

using detail::Word;
using detail::MoveSearch;

std::size_t GameGraph::memory_bytes() const {
  auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  std::size_t n = bytes(valuations) + bytes(state_bundle) + bytes(bundle_choices) + bytes(bundle_states) +
                  bytes(bundle_state_ids) + bytes(choice_edges) + bytes(successors) + bytes(choice_bundle) +
                  bytes(pred_begin) + bytes(pred_choices) + bytes(init_groups) + bytes(init_states);
  for (const auto* goals : {&env_goals, &sys_goals})
    for (const Goal& g : *goals) n += (g.states.num_words() + g.edges.num_words()) * sizeof(Word);
  return n;
}

std::size_t default_memory_budget() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return std::size_t{4} << 30;
  return static_cast<std::size_t>(pages) * static_cast<std::size_t>(page) / 2;
}

namespace {

inline std::uint64_t mix(std::uint64_t x) {
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdull;
  x ^= x >> 33;
  x *= 0xc4ceb9fe1a85ec53ull;
  x ^= x >> 33;
  return x;
}

// Open addressing with the keys stored in the slots (one cache line per probe
// instead of two), a hash tag to skip most key compares, and huge pages for
// the table (engine-design.md §4: random access gains 1.7–2.4×). New keys are
// also appended to `keys`, which is where ids index them.
class KeyIndex {
 public:
  explicit KeyIndex(std::size_t words) : words_(words), stride_(words + 1) { allocate(1024); }
  ~KeyIndex() { std::free(table_); }
  KeyIndex(const KeyIndex&) = delete;
  KeyIndex& operator=(const KeyIndex&) = delete;

  // Returns the id of `key`, adding it (appending to `keys`) when new.
  std::pair<std::uint32_t, bool> find_or_add(const Word* key, std::vector<Word>& keys) {
    if ((count_ + 1) * 2 > capacity_) grow();
    return find_or_add_hashed(key, hash(key), keys);
  }

  // Batched use: reserve room for `extra` new keys, hash them, prefetch their
  // slots a few keys ahead, then look them up: the misses overlap.
  void reserve(std::size_t extra) {
    while ((count_ + extra) * 2 > capacity_) grow();
  }
  std::uint64_t hash(const Word* key) const {
    std::uint64_t h = 0x9e3779b97f4a7c15ull;
    for (std::size_t w = 0; w < words_; ++w) h = mix(h ^ key[w]);
    return h;
  }
  void prefetch(std::uint64_t h) const { __builtin_prefetch(table_ + (h & (capacity_ - 1)) * stride_); }
  // Requires room (reserve) for one more key.
  std::pair<std::uint32_t, bool> find_or_add_hashed(const Word* key, std::uint64_t h, std::vector<Word>& keys) {
    const Word tag = (h >> 32) << 32;
    const std::size_t m = capacity_ - 1;
    for (std::size_t i = h & m;; i = (i + 1) & m) {
      Word* slot = table_ + i * stride_;
      if (slot[0] == kEmpty) {
        const auto fresh = static_cast<std::uint32_t>(count_++);
        slot[0] = tag | fresh;
        std::copy(key, key + words_, slot + 1);
        keys.insert(keys.end(), key, key + words_);
        return {fresh, true};
      }
      if ((slot[0] & ~Word{0xffffffff}) != tag) continue;
      std::size_t w = 0;
      while (w < words_ && slot[1 + w] == key[w]) ++w;
      if (w == words_) return {static_cast<std::uint32_t>(slot[0]), false};
    }
  }
  std::size_t bytes() const { return capacity_ * stride_ * sizeof(Word); }
  void clear() {
    if (count_ == 0) return;
    if (capacity_ > 4096) allocate(1024);
    else std::fill(table_, table_ + capacity_ * stride_, kEmpty);
    count_ = 0;
  }

 private:
  // An id is < 2^32 - 1, so an all-ones word never is a used slot.
  static constexpr Word kEmpty = ~Word{0};
  void allocate(std::size_t capacity) {
    std::free(table_);
    capacity_ = capacity;
    const std::size_t bytes_needed = capacity_ * stride_ * sizeof(Word);
    constexpr std::size_t kHuge = std::size_t{2} << 20;
    if (bytes_needed >= kHuge) {
      table_ = static_cast<Word*>(std::aligned_alloc(kHuge, (bytes_needed + kHuge - 1) / kHuge * kHuge));
      if (table_) madvise(table_, bytes_needed, MADV_HUGEPAGE);
    } else {
      table_ = static_cast<Word*>(std::malloc(bytes_needed));
    }
    if (!table_) throw std::bad_alloc();
    std::fill(table_, table_ + capacity_ * stride_, kEmpty);
  }
  void grow() {
    Word* old = table_;
    const std::size_t old_capacity = capacity_;
    table_ = nullptr;
    capacity_ = 0;
    try {
      allocate(old_capacity * 2);
    } catch (...) {
      table_ = old;
      capacity_ = old_capacity;
      throw;
    }
    const std::size_t m = capacity_ - 1;
    for (std::size_t j = 0; j < old_capacity; ++j) {
      const Word* from = old + j * stride_;
      if (from[0] == kEmpty) continue;
      std::size_t i = hash(from + 1) & m;
      while (table_[i * stride_] != kEmpty) i = (i + 1) & m;
      std::copy(from, from + stride_, table_ + i * stride_);
    }
    std::free(old);
  }
  std::size_t words_, stride_;
  std::size_t count_ = 0, capacity_ = 0;
  Word* table_ = nullptr;
};

// One conjunct of ρe or ρs, with what is needed to skip or reuse its residual.
struct Conjunct {
  FormulaId formula;
  std::vector<VarId> current;  // current-state support
  // When the conjunct is `¬l ∨ …` for a current literal l, it is true (and
  // skipped) in every bundle where l is false.
  bool has_trigger = false;
  VarId trigger_var = 0;
  bool trigger_value = false;  // the value of trigger_var that activates the conjunct
};

std::string format_bytes(std::size_t bytes) {
  const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB"};
  double v = static_cast<double>(bytes);
  int u = 0;
  while (v >= 1024 && u < 4) { v /= 1024; ++u; }
  char buf[32];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.1f %s", v, units[u]);
  return buf;
}

// Conjuncts reading at most this many current variables have their residuals memoised.
constexpr std::size_t kMemoSupport = 12;

class Enumerator {
 public:
  Enumerator(const Spec& spec, const BuildOptions& options)
      : spec_(spec),
        store_(spec.formulas),
        V_(spec.num_vars()),
        W_(std::max<std::size_t>(1, (spec.num_vars() + 63) / 64)),
        budget_(options.max_memory ? options.max_memory : default_memory_budget()),
        progress_(options.progress),
        compiler_(residuals_, V_),
        env_moves_(compiler_, V_),
        sys_core_(compiler_, V_),
        sys_dep_(compiler_, V_),
        states_(W_),
        bundles_(W_),
        dep_memo_(W_) {
    memo_stamp_.assign(store_.size(), 0);
    memo_value_.assign(store_.size(), 0);
    input_mask_.assign(W_, 0);
    for (VarId v = 0; v < V_; ++v) {
      (spec.is_input(v) ? input_slots_ : output_slots_).push_back(v);
      if (spec.is_input(v)) input_mask_[v / 64] |= Word{1} << (v % 64);
    }
  }

  GameGraph run(BuildStats* stats) {
    const auto start = std::chrono::steady_clock::now();
    last_report_ = start;
    g_.num_vars = V_;
    g_.num_inputs = spec_.num_inputs();
    g_.words_per_state = W_;
    validate();
    classify_goals();
    register_edge_goals();
    prepare_transitions();
    enumerate_initial_states();
    explore();
    finish_goals();
    build_indexes();
    if (stats) {
      stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      stats->search_nodes = env_moves_.search_nodes() + sys_core_.search_nodes() + sys_dep_.search_nodes();
      std::size_t k = 0;
      for (Word w : key_mask_) k += static_cast<std::size_t>(std::popcount(w));
      stats->bundle_support = k;
    }
    return std::move(g_);
  }

 private:
  // ---- partial evaluation

  // Residual of f over slots: unprimed variables read from `current` (or, when
  // current == nullptr, taken as slots themselves, for θ and goal formulas),
  // primed ones become slots.
  FormulaId residual(FormulaId f, const Word* current) {
    ++epoch_;
    if (epoch_ == 0) { std::fill(memo_stamp_.begin(), memo_stamp_.end(), 0); epoch_ = 1; }
    return residual_rec(f, current);
  }
  FormulaId residual_rec(FormulaId f, const Word* current) {
    if (memo_stamp_[f] == epoch_) return memo_value_[f];
    const auto& n = store_.node(f);
    FormulaId r = 0;
    switch (n.op) {
      case Op::False: r = FormulaStore::kFalse; break;
      case Op::True: r = FormulaStore::kTrue; break;
      case Op::Var:
        if (n.primed || !current) r = residuals_.var(n.var);
        else r = residuals_.constant((current[n.var / 64] >> (n.var % 64)) & 1u);
        break;
      case Op::Not: r = residuals_.negate(residual_rec(store_.children(f)[0], current)); break;
      case Op::And:
      case Op::Or: {
        const bool is_and = n.op == Op::And;
        const FormulaId absorbing = is_and ? FormulaStore::kFalse : FormulaStore::kTrue;
        std::vector<FormulaId> kids;
        r = FormulaId(-1);
        for (FormulaId k : store_.children(f)) {
          FormulaId rk = residual_rec(k, current);
          if (rk == absorbing) { r = absorbing; break; }
          kids.push_back(rk);
        }
        if (r == FormulaId(-1)) r = is_and ? residuals_.conj(kids) : residuals_.disj(kids);
        break;
      }
      case Op::Xor: {
        r = FormulaStore::kFalse;
        for (FormulaId k : store_.children(f)) r = residuals_.exclusive_or(r, residual_rec(k, current));
        break;
      }
    }
    memo_stamp_[f] = epoch_;
    memo_value_[f] = r;
    return r;
  }

  // Residual of a conjunct in the bundle with key `key`, memoised on the
  // conjunct's own current support when that has few values: with a wide
  // support (a 20-bit counter's carry) nearly every bundle projects
  // differently and the memo would only grow.
  FormulaId conjunct_residual(std::size_t index, const Conjunct& c, const Word* key) {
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

  // ---- setup

  // What the parsers reject, checked again for specs built in code: the move
  // searches rely on it (ρe decides only x', θe reads only x).
  void validate() const {
    auto fail = [&](const char* part, const char* what) {
      throw Error(ErrorKind::Input, std::string(part) + " " + what);
    };
    for (FormulaId f : spec_.env_safety)
      for (VarId v : support(store_, f).next)
        if (!spec_.is_input(v)) fail("env safety", ("mentions the next value of output " + spec_.var_name(v)).c_str());
    for (FormulaId f : spec_.env_init) {
      const Support s = support(store_, f);
      if (!s.next.empty()) fail("env init", "mentions a next value");
      for (VarId v : s.current)
        if (!spec_.is_input(v)) fail("env init", ("mentions output " + spec_.var_name(v)).c_str());
    }
    for (FormulaId f : spec_.sys_init)
      if (!support(store_, f).next.empty()) fail("sys init", "mentions a next value");
  }

  void split_conjuncts(const std::vector<FormulaId>& part, std::vector<Conjunct>& out) {
    std::vector<FormulaId> todo(part.rbegin(), part.rend());
    while (!todo.empty()) {
      FormulaId f = todo.back();
      todo.pop_back();
      if (store_.node(f).op == Op::And) {
        auto kids = store_.children(f);
        todo.insert(todo.end(), kids.rbegin(), kids.rend());
        continue;
      }
      Conjunct c;
      c.formula = f;
      c.current = support(store_, f).current;
      if (store_.node(f).op == Op::Or) {
        for (FormulaId k : store_.children(f)) {
          const auto& kn = store_.node(k);
          const bool negated_var = kn.op == Op::Not && store_.node(store_.children(k)[0]).op == Op::Var;
          const auto& vn = negated_var ? store_.node(store_.children(k)[0]) : kn;
          if ((kn.op == Op::Var || negated_var) && !vn.primed) {
            c.has_trigger = true;
            c.trigger_var = vn.var;
            c.trigger_value = negated_var;  // ¬v ∨ … is active only when v holds
            break;
          }
        }
      }
      out.push_back(std::move(c));
    }
  }

  void classify_goals() {
    key_mask_.assign(W_, 0);
    for (auto* part : {&spec_.env_liveness, &spec_.sys_liveness}) {
      for (FormulaId f : *part) {
        Support s = support(store_, f);
        if (!s.current.empty() && !s.next.empty())
          for (VarId v : s.current) key_mask_[v / 64] |= Word{1} << (v % 64);
      }
    }
  }

  void prepare_transitions() {
    split_conjuncts(spec_.env_safety, env_conjuncts_);
    split_conjuncts(spec_.sys_safety, sys_conjuncts_);
    for (auto* list : {&env_conjuncts_, &sys_conjuncts_}) {
      for (std::size_t i = 0; i < list->size(); ++i) {
        const Conjunct& c = (*list)[i];
        for (VarId v : c.current) key_mask_[v / 64] |= Word{1} << (v % 64);
        if (!c.current.empty()) {
          (list == &env_conjuncts_ ? env_dynamic_ : sys_dynamic_).push_back(i);
          continue;
        }
        const FormulaId r = residual(c.formula, key_mask_.data());
        if (list == &env_conjuncts_) env_moves_.add_static(compiler_.pieces(r));
        else (reads_input(r) ? sys_dep_ : sys_core_).add_static(compiler_.pieces(r));
      }
    }
    env_moves_.set_decision_slots(input_slots_);
  }

  // ---- states

  StateId add_state(const Word* val) {
    auto [id, fresh] = states_.find_or_add(val, g_.valuations);
    if (fresh) {
      if (id >= UINT32_MAX - 1)
        throw_resource_error("the game has more than 2^32 states: " + counts());
      if ((id & 4095) == 0) check_budget();
    }
    return id;
  }

  std::size_t estimated_bytes() const {
    const std::size_t states = g_.valuations.size() / W_;
    return g_.valuations.capacity() * sizeof(Word) + states_.bytes() + bundles_.bytes() +
           bundle_keys_.capacity() * sizeof(Word) +
           states * (4 /*state_bundle*/ + 4 /*pred_begin*/ + 4 /*bundle_state_ids*/) +
           g_.successors.capacity() * (4 + 4 /*pred_choices*/) + g_.choice_edges.capacity() * 4 +
           g_.choice_bundle.capacity() * 4 + g_.bundle_choices.capacity() * 8 + edge_labels_bytes();
  }
  std::size_t edge_labels_bytes() const {
    std::size_t n = 0;
    for (const auto& l : edge_labels_) n += l.capacity() * sizeof(Word);
    return n;
  }

  std::string counts() const {
    return std::to_string(g_.valuations.size() / W_) + " states, " + std::to_string(g_.choice_bundle.size()) +
           " environment choices and " + std::to_string(g_.successors.size()) + " edges enumerated so far (" +
           format_bytes(estimated_bytes()) + ")";
  }

  void check_budget() {
    if (estimated_bytes() > budget_)
      throw_resource_error("the game graph would pass the memory budget of " + format_bytes(budget_) +
                           " (--max-memory): " + counts());
    if (progress_) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last_report_ > std::chrono::milliseconds(250)) {
        last_report_ = now;
        progress_("enumerate", g_.state_bundle.size(), g_.valuations.size() / W_);
      }
    }
  }

  void enumerate_initial_states() {
    detail::MoveSearch env_init(compiler_, V_), sys_init(compiler_, V_);
    for (FormulaId f : spec_.env_init) env_init.add_static(compiler_.pieces(residual(f, nullptr)));
    for (FormulaId f : spec_.sys_init) sys_init.add_static(compiler_.pieces(residual(f, nullptr)));
    env_init.set_decision_slots(input_slots_);
    sys_init.set_decision_slots(output_slots_);
    g_.init_groups.push_back(0);
    std::vector<Word> x(W_);
    env_init.enumerate(nullptr, nullptr, [&](const Word* xv) {
      std::copy(xv, xv + W_, x.begin());
      sys_init.enumerate(input_mask_.data(), x.data(), [&](const Word* xy) {
        g_.init_states.push_back(add_state(xy));
        return true;
      });
      g_.init_groups.push_back(static_cast<std::uint32_t>(g_.init_states.size()));
      return true;
    });
  }

  // ---- transitions

  bool reads_input(FormulaId r) {
    if (r >= reads_input_.size()) reads_input_.resize(residuals_.size() + 1024, -1);
    if (reads_input_[r] < 0) {
      const Support s = support(residuals_, r);
      reads_input_[r] = std::any_of(s.current.begin(), s.current.end(), [&](VarId v) { return spec_.is_input(v); });
    }
    return reads_input_[r] == 1;
  }

  // Adds the bundle's residuals of `list` to `moves`, or for the system's
  // conjuncts to sys_core_ / sys_dep_ by whether they read x'.
  void add_dynamic_conjuncts(MoveSearch* moves, const std::vector<Conjunct>& list, const Word* key) {
    if (moves) moves->reset_dynamic();
    else { sys_core_.reset_dynamic(); sys_dep_.reset_dynamic(); }
    const auto& dynamic = &list == &env_conjuncts_ ? env_dynamic_ : sys_dynamic_;
    for (std::size_t i : dynamic) {
      const Conjunct& c = list[i];
      if (c.has_trigger && (((key[c.trigger_var / 64] >> (c.trigger_var % 64)) & 1u) != c.trigger_value))
        continue;
      const FormulaId r = conjunct_residual(i + (&list == &sys_conjuncts_ ? env_conjuncts_.size() : 0), c, key);
      if (r == FormulaStore::kTrue) continue;
      MoveSearch& target = moves ? *moves : (reads_input(r) ? sys_dep_ : sys_core_);
      target.add_dynamic(compiler_.pieces(r));
    }
  }

  BundleId make_bundle(const Word* key) {
    const auto b = static_cast<BundleId>(g_.bundle_choices.size() - 1);
    add_dynamic_conjuncts(&env_moves_, env_conjuncts_, key);
    add_dynamic_conjuncts(nullptr, sys_conjuncts_, key);
    // Edge goals read the bundle's current values: compile their residuals once per bundle.
    std::vector<const detail::Program*> edge_programs;
    for (const EdgeGoal& eg : edge_goals_) edge_programs.push_back(&edge_program(residual(eg.formula, key)));

    moves_.clear();
    env_moves_.enumerate(nullptr, nullptr, [&](const Word* xv) {
      moves_.insert(moves_.end(), xv, xv + W_);
      return true;
    });
    // Phase 1: the core, over the output slots the x'-free pieces mention.
    std::vector<Word> core_mask(W_), dep_mask(W_), fixed(W_), start(W_);
    sys_core_.constrained_slots(core_mask.data());
    for (std::size_t w = 0; w < W_; ++w) {
      core_mask[w] &= ~input_mask_[w];
      dep_mask[w] = ~input_mask_[w] & ~core_mask[w];
      fixed[w] = input_mask_[w] | core_mask[w];
    }
    if (V_ % 64) dep_mask[W_ - 1] &= (Word{1} << (V_ % 64)) - 1;
    sys_core_.set_decision_mask(core_mask.data());
    sys_dep_.set_decision_mask(dep_mask.data());
    core_.clear();
    if (!moves_.empty())
      sys_core_.enumerate(nullptr, nullptr, [&](const Word* y) {
        core_.insert(core_.end(), y, y + W_);
        return true;
      });
    // Phase-2 results depend only on the fixed slots the x'-reading pieces
    // mention: memoise them per bundle (in the grid family most neighbouring
    // regions read alike).
    std::vector<Word> dep_reads(W_);
    sys_dep_.constrained_slots(dep_reads.data());
    for (std::size_t w = 0; w < W_; ++w) dep_reads[w] &= fixed[w];
    dep_memo_.clear();
    dep_memo_keys_.clear();
    dep_memo_ext_.clear();
    std::vector<Word> memo_key(W_);
    // Successor valuations are collected for the whole bundle and looked up
    // in one batch (see KeyIndex::reserve).
    batch_.clear();
    batch_ends_.clear();
    auto emit_edge = [&](const Word* xy) {
      batch_.insert(batch_.end(), xy, xy + W_);
      if ((batch_.size() & 0xFFFF) == 0 && batch_.size() * sizeof(Word) > budget_ / 4)
        throw_resource_error("one bundle has more than " + std::to_string(batch_.size() / W_) +
                             " successors, past the memory budget (--max-memory): " + counts());
    };
    std::vector<Word> full(W_);
    for (std::size_t m = 0; m * W_ < moves_.size(); ++m) {
      g_.choice_bundle.push_back(b);
      const Word* xv = moves_.data() + m * W_;
      for (std::size_t k = 0; k * W_ < core_.size(); ++k) {
        // Phase 2: x' and the core solution fixed, the x'-reading pieces decide the rest.
        for (std::size_t w = 0; w < W_; ++w) {
          start[w] = (xv[w] & input_mask_[w]) | (core_[k * W_ + w] & core_mask[w]);
          memo_key[w] = start[w] & dep_reads[w];
        }
        auto [entry, fresh] = dep_memo_.find_or_add(memo_key.data(), dep_memo_keys_);
        if (fresh) {
          const std::size_t begin = dep_memo_ext_.size();
          sys_dep_.enumerate(fixed.data(), start.data(), [&](const Word* xy) {
            for (std::size_t w = 0; w < W_; ++w) dep_memo_ext_.push_back(xy[w] & dep_mask[w]);
            return true;
          });
          dep_memo_range_.resize(entry + 1);
          dep_memo_range_[entry] = {begin, dep_memo_ext_.size()};
        }
        const auto [begin, end] = dep_memo_range_[entry];
        for (std::size_t at = begin; at < end; at += W_) {
          for (std::size_t w = 0; w < W_; ++w) full[w] = start[w] | dep_memo_ext_[at + w];
          emit_edge(full.data());
        }
      }
      batch_ends_.push_back(batch_.size() / W_);
    }
    lookup_batch(edge_programs);
    g_.bundle_choices.push_back(static_cast<ChoiceId>(g_.choice_bundle.size()));
    return b;
  }

  // Adds the bundle's successors (batch_, split by batch_ends_) as edges.
  void lookup_batch(const std::vector<const detail::Program*>& edge_programs) {
    const std::size_t n = batch_.size() / W_;
    const std::size_t base = g_.successors.size();
    if (base + n >= UINT32_MAX) throw_resource_error("the game has more than 2^32 edges: " + counts());
    states_.reserve(n);
    hashes_.resize(n);
    for (std::size_t i = 0; i < n; ++i) hashes_[i] = states_.hash(batch_.data() + i * W_);
    constexpr std::size_t kAhead = 8;
    for (std::size_t i = 0; i < std::min(n, kAhead); ++i) states_.prefetch(hashes_[i]);
    for (std::size_t i = 0; i < n; ++i) {
      if (i + kAhead < n) states_.prefetch(hashes_[i + kAhead]);
      const Word* xy = batch_.data() + i * W_;
      auto [t, fresh] = states_.find_or_add_hashed(xy, hashes_[i], g_.valuations);
      if (fresh && t >= UINT32_MAX - 1) throw_resource_error("the game has more than 2^32 states: " + counts());
      g_.successors.push_back(t);
      const std::size_t e = base + i;
      for (std::size_t gi = 0; gi < edge_goals_.size(); ++gi) {
        auto& bits = edge_labels_[gi];
        if (e / 64 >= bits.size()) bits.push_back(0);
        if (edge_programs[gi]->evaluate(xy)) bits[e / 64] |= Word{1} << (e % 64);
      }
    }
    for (std::size_t end : batch_ends_) g_.choice_edges.push_back(static_cast<EdgeId>(base + end));
    if ((base >> 16) != ((base + n) >> 16)) check_budget();
  }

  const detail::Program& edge_program(FormulaId r) {
    auto it = programs_.find(r);
    if (it == programs_.end()) it = programs_.emplace(r, detail::compile_program(residuals_, r)).first;
    return it->second;
  }

  void explore() {
    g_.bundle_choices.push_back(0);
    g_.choice_edges.push_back(0);
    std::vector<Word> key(W_);
    for (StateId s = 0; std::size_t(s) * W_ < g_.valuations.size(); ++s) {
      const Word* val = g_.valuations.data() + std::size_t(s) * W_;
      for (std::size_t w = 0; w < W_; ++w) key[w] = val[w] & key_mask_[w];
      auto [b, fresh] = bundles_.find_or_add(key.data(), bundle_keys_);
      if (fresh) {
        const BundleId made = make_bundle(key.data());
        if (made != b) throw Error(ErrorKind::Internal, "bundle numbering out of step");
      }
      g_.state_bundle.push_back(b);
      if ((s & 4095) == 0) check_budget();
    }
    check_budget();
  }

  // ---- goals

  struct EdgeGoal {
    FormulaId formula;
    bool env;
    std::size_t index;  // position in its liveness part
  };

  void finish_goals() {
    const std::size_t n = g_.state_bundle.size();
    for (int side = 0; side < 2; ++side) {
      const auto& part = side == 0 ? spec_.env_liveness : spec_.sys_liveness;
      auto& goals = side == 0 ? g_.env_goals : g_.sys_goals;
      for (std::size_t i = 0; i < part.size(); ++i) {
        Goal goal;
        const FormulaId f = part[i];
        const Support s = support(store_, f);
        if (!s.current.empty() && !s.next.empty()) {
          goal.kind = Goal::Kind::Edge;
          goal.edges = Bitset(g_.successors.size());
          const auto& bits = edge_labels_[edge_goal_index(side == 0, i)];
          for (std::size_t w = 0; w < goal.edges.num_words() && w < bits.size(); ++w) goal.edges.word(w) = bits[w];
        } else {
          // One-step goals are state sets: unprimed ones read the state as
          // current, primed ones as next; both are just the state's valuation.
          goal.states = Bitset(n);
          const detail::Program prog = detail::compile_program(residuals_, residual(f, nullptr));
          for (StateId t = 0; t < n; ++t)
            if (prog.evaluate(g_.valuations.data() + std::size_t(t) * W_)) goal.states.set(t);
        }
        goals.push_back(std::move(goal));
      }
      if (goals.empty()) {
        Goal all;
        all.states = Bitset(n, true);
        goals.push_back(std::move(all));
      }
    }
  }

  std::size_t edge_goal_index(bool env, std::size_t index) const {
    for (std::size_t k = 0; k < edge_goals_.size(); ++k)
      if (edge_goals_[k].env == env && edge_goals_[k].index == index) return k;
    throw Error(ErrorKind::Internal, "edge goal not registered");
  }

  void register_edge_goals() {
    for (int side = 0; side < 2; ++side) {
      const auto& part = side == 0 ? spec_.env_liveness : spec_.sys_liveness;
      for (std::size_t i = 0; i < part.size(); ++i) {
        const Support s = support(store_, part[i]);
        if (!s.current.empty() && !s.next.empty()) edge_goals_.push_back({part[i], side == 0, i});
      }
    }
    edge_labels_.resize(edge_goals_.size());
  }

  // ---- indexes

  void build_indexes() {
    const std::size_t n = g_.state_bundle.size();
    const std::size_t nb = g_.num_bundles();
    // bundle → states, by counting sort.
    g_.bundle_states.assign(nb + 1, 0);
    for (BundleId b : g_.state_bundle) ++g_.bundle_states[b + 1];
    for (std::size_t b = 0; b < nb; ++b) g_.bundle_states[b + 1] += g_.bundle_states[b];
    g_.bundle_state_ids.resize(n);
    {
      std::vector<std::uint32_t> fill(g_.bundle_states.begin(), g_.bundle_states.end() - 1);
      for (StateId s = 0; s < n; ++s) g_.bundle_state_ids[fill[g_.state_bundle[s]]++] = s;
    }
    // state → predecessor choices, by counting sort.
    g_.pred_begin.assign(n + 1, 0);
    for (StateId t : g_.successors) ++g_.pred_begin[t + 1];
    for (std::size_t s = 0; s < n; ++s) g_.pred_begin[s + 1] += g_.pred_begin[s];
    g_.pred_choices.resize(g_.successors.size());
    std::vector<std::uint32_t> fill(g_.pred_begin.begin(), g_.pred_begin.end() - 1);
    for (ChoiceId c = 0; c < g_.num_choices(); ++c)
      for (EdgeId e = g_.choice_edges[c]; e < g_.choice_edges[c + 1]; ++e) g_.pred_choices[fill[g_.successors[e]]++] = c;
  }

 private:

  const Spec& spec_;
  const FormulaStore& store_;
  const std::size_t V_, W_;
  const std::size_t budget_;
  ProgressFn progress_;
  std::chrono::steady_clock::time_point last_report_;

  FormulaStore residuals_;
  detail::PieceCompiler compiler_;
  // The system's answers are found in two phases: the pieces that do not read
  // x' (the region constraints, typically) are solved once per bundle (the
  // core), and per environment move only the pieces that read x' are
  // propagated on top of each core solution.
  MoveSearch env_moves_, sys_core_, sys_dep_;
  std::vector<std::int8_t> reads_input_;  // residual id → 1 if it mentions an x' slot, -1 unknown
  std::vector<Conjunct> env_conjuncts_, sys_conjuncts_;
  std::vector<std::size_t> env_dynamic_, sys_dynamic_;  // conjuncts that read the current state
  std::vector<VarId> input_slots_, output_slots_;
  std::vector<Word> input_mask_, key_mask_;

  std::vector<std::uint32_t> memo_stamp_;
  std::vector<FormulaId> memo_value_;
  std::uint32_t epoch_ = 0;
  struct MemoEntry {
    std::size_t index;
    std::uint64_t bits;
    FormulaId residual;
  };
  std::unordered_map<std::uint64_t, std::vector<MemoEntry>> residual_memo_;
  std::unordered_map<FormulaId, detail::Program> programs_;

  std::vector<EdgeGoal> edge_goals_;
  std::vector<std::vector<Word>> edge_labels_;

  GameGraph g_;
  KeyIndex states_, bundles_;
  std::vector<Word> bundle_keys_;
  std::vector<Word> moves_, core_;
  std::vector<Word> batch_;               // a bundle's successor valuations
  std::vector<std::size_t> batch_ends_;   // per choice: end of its successors in batch_ (in valuations)
  std::vector<std::uint64_t> hashes_;
  KeyIndex dep_memo_;
  std::vector<Word> dep_memo_keys_, dep_memo_ext_;
  std::vector<std::pair<std::size_t, std::size_t>> dep_memo_range_;
};

}  // namespace

GameGraph build_game(const Spec& spec, const BuildOptions& options, BuildStats* stats) {
  Enumerator e(spec, options);
  return e.run(stats);
}

}  // namespace gr1x
