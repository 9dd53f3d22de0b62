// build_game(): enumerates the reachable game graph (layout in gr1x/game.hpp).
//
// BFS from the initial states. Each new state is mapped to its bundle (its
// valuation masked to the current-state variables the transitions read); a
// new bundle gets its environment moves x' and, per move, the system answers
// (x', y') from the move searches of move_search.hpp. Successor valuations
// are looked up in (or added to) an open-addressing table over the packed
// valuations, so state ids come out in BFS order. Merging unread variables
// masks every valuation to the variables a state keeps
// (choose_state_variables); choices whose successor lists repeat get them by
// id instead (shared successor lists, below).
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <new>
#include <thread>
#include <unordered_map>
#include <unordered_set>

#include <tbb/concurrent_queue.h>

#include "gr1x/game.hpp"
#include "move_search.hpp"

namespace gr1x {

using detail::Word;
using detail::MoveSearch;

std::size_t GameGraph::memory_bytes() const {
  auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  std::size_t n = bytes(valuations) + bytes(state_bundle) + bytes(bundle_choices) + bytes(bundle_states) +
                  bytes(bundle_state_ids) + bytes(choice_edges) + bytes(successors) + bytes(choice_bundle) +
                  bytes(pred_begin) + bytes(pred_choices) + bytes(init_groups) + bytes(init_states) +
                  bytes(init_inputs) + bytes(state_variables);
  for (const auto* goals : {&env_goals, &sys_goals})
    for (const Goal& g : *goals) n += (g.states.num_words() + g.edges.num_words()) * sizeof(Word);
  return n;
}

void require_full_valuations(const GameGraph& game, const char* what) {
  if (game.merges_unread_variables)
    throw Error(ErrorKind::Internal, std::string(what) +
                                         " needs a game built with every variable's value "
                                         "(BuildOptions::merge_unread_variables off)");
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

// One multiply per word, then a full mix: the tables use both the low bits
// (slot) and the high ones (tag). Keys are hashed millions of times (states,
// memo keys), so the chain of multiplies is what a lookup waits for.
inline std::uint64_t hash_key(const Word* key, std::size_t words) {
  std::uint64_t h = 0x9e3779b97f4a7c15ull ^ words;
  for (std::size_t w = 0; w < words; ++w) h = (h ^ key[w]) * 0xbf58476d1ce4e5b9ull + (h >> 29);
  return mix(h);
}

// Open addressing over ids: a slot holds a 32-bit hash tag and the id, and
// the keys themselves stay in the caller's array (`keys`, W words per id,
// appended to as ids are handed out). Eight bytes a slot keep the table at a
// fifth of the size of one that holds the keys inline (the grid's 4-word
// states): less to zero, to fault in and to miss in cache; the tag makes a
// key compare almost always a hit. Big tables sit on huge pages.
class KeyIndex {
 public:
  explicit KeyIndex(std::size_t words) : words_(words) { allocate(1024); }

  // Returns the id of `key`, adding it (appending to `keys`) when new.
  template <class Keys>
  std::pair<std::uint32_t, bool> find_or_add(const Word* key, Keys& keys) {
    reserve(1, keys);
    return find_or_add_hashed(key, hash(key), keys);
  }

  // Batched use: reserve room for `extra` new keys, hash them, prefetch
  // their slots and then their keys a few lookups ahead, then look them up:
  // the misses overlap.
  template <class Keys>
  void reserve(std::size_t extra, const Keys& keys) {
    while ((count_ + extra) * 4 > table_.size() * 3) grow(keys.data());
  }
  std::uint64_t hash(const Word* key) const { return hash_key(key, words_); }
  void prefetch_slot(std::uint64_t h) const { __builtin_prefetch(table_.data() + (h & mask_)); }
  // Once the slot is cached: the key its id names, when the tag matches.
  void prefetch_key(std::uint64_t h, const Word* keys) const {
    const Word slot = table_[h & mask_];
    if (slot != kEmpty && (slot >> 32) == (h >> 32))
      __builtin_prefetch(keys + (slot & 0xffffffffu) * words_);
  }
  // Requires room (reserve) for one more key.
  template <class Keys>
  std::pair<std::uint32_t, bool> find_or_add_hashed(const Word* key, std::uint64_t h, Keys& keys) {
    const Word tag = (h >> 32) << 32;
    for (std::size_t i = h & mask_;; i = (i + 1) & mask_) {
      const Word slot = table_[i];
      if (slot == kEmpty) {
        const auto fresh = static_cast<std::uint32_t>(count_++);
        table_[i] = tag | fresh;
        keys.insert(keys.end(), key, key + words_);
        return {fresh, true};
      }
      if ((slot & ~Word{0xffffffff}) != tag) continue;
      const auto id = static_cast<std::uint32_t>(slot);
      const Word* k = keys.data() + std::size_t(id) * words_;
      std::size_t w = 0;
      while (w < words_ && k[w] == key[w]) ++w;
      if (w == words_) return {id, false};
    }
  }
  std::size_t bytes() const { return table_.capacity() * sizeof(Word); }
  // Gives up the table (the index is empty afterwards), for its memory.
  LargeArray<Word> release() {
    count_ = 0;
    LargeArray<Word> out = std::move(table_);
    allocate(1024);
    return out;
  }
  void clear() {
    if (count_ == 0) return;
    if (table_.size() > 4096) allocate(1024);
    else std::fill(table_.begin(), table_.end(), kEmpty);
    count_ = 0;
  }

 private:
  // An id is < 2^32 - 1, so an all-ones word never is a used slot.
  static constexpr Word kEmpty = ~Word{0};
  void allocate(std::size_t capacity) {
    table_ = LargeArray<Word>();  // free the old table before taking the new one
    table_.assign(capacity, kEmpty);
    mask_ = capacity - 1;
  }
  // Rehashes from the keys, in id order: a sequential read.
  void grow(const Word* keys) {
    LargeArray<Word> bigger(table_.size() * 2, kEmpty);
    const std::size_t m = bigger.size() - 1;
    for (std::size_t id = 0; id < count_; ++id) {
      const std::uint64_t h = hash(keys + id * words_);
      std::size_t i = h & m;
      while (bigger[i] != kEmpty) i = (i + 1) & m;
      bigger[i] = ((h >> 32) << 32) | id;
    }
    table_ = std::move(bigger);
    mask_ = m;
  }
  std::size_t words_;
  std::size_t count_ = 0, mask_ = 0;
  LargeArray<Word> table_;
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
  // Whether the conjunct mentions some x' at all. For ρs this, not whether a
  // bundle's residual still does, decides the phase (see make_bundle): then
  // the phase-1 pieces, and the memos keyed by them, do not vary with the
  // current values the x'-reading conjuncts read (the grid's pending bits).
  bool reads_next_input = false;
};

// Conjuncts reading at most this many current variables have their residuals memoised.
constexpr std::size_t kMemoSupport = 12;

constexpr BundleId kNoBundle = ~BundleId{0};
constexpr std::uint32_t kNoList = ~std::uint32_t{0};
constexpr std::uint32_t kFreshList = std::uint32_t{1} << 31;

// Bundles for the producer to expand: their keys, W words each, in order.
// An empty batch tells the producer to stop.
struct TaskBatch {
  std::vector<Word> keys;
};

// What the producer computes for one bundle: its successor valuations, per
// choice (x') the end of its successors, their hashes for the state table,
// and the edge-goal labels of its edges.
struct BundleMoves {
  std::vector<Word> batch;
  std::vector<std::uint32_t> ends;
  // Per choice: kNoList (its successors are in `batch`), a shared list's id
  // with kFreshList set (in `batch`, and to be remembered under that id), or
  // an id alone (the successors of an earlier choice; none in `batch`).
  std::vector<std::uint32_t> lists;
  std::vector<std::uint64_t> hashes;
  std::vector<std::uint64_t> bundle_hashes;  // of each successor's bundle key, should it be new
  std::vector<Word> edge_labels;  // per edge goal, ⌈edges/64⌉ words
  std::exception_ptr error;       // the producer failed on this bundle
};

struct SolutionMemo {
  std::unordered_map<FormulaId, std::uint32_t> index;  // id of the list of dynamic residuals → values
  std::vector<std::vector<Word>> values;               // its solutions, W words each
  std::size_t bytes = 0;
};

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
        contexts_index_(W_ + 1),
        dep_memo_(W_ + 1) {
    dep_key_.assign(W_ + 1, 0);
    context_key_.assign(W_ + 1, 0);
    key_.assign(W_, 0);
    key_scratch_.assign(W_, 0);
    merge_ = options.merge_unread_variables;
    threads_ = resolve_threads(options.threads);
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
    choose_state_variables();
    g_.bundle_choices.push_back(0);
    g_.choice_edges.push_back(0);
    enumerate_initial_states();
    explore(threads_);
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
    // First, as the checks below (and the searches) recurse on formulas.
    for (SpecPart part : kSpecParts)
      for (FormulaId f : spec_.part(part))
        if (store_.depth(f) > FormulaStore::kMaxDepth) throw Error(ErrorKind::Input, "a " + store_.depth_error(f));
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
      const Support sup = support(store_, f);
      c.current = sup.current;
      c.reads_next_input = std::any_of(sup.next.begin(), sup.next.end(), [&](VarId v) { return spec_.is_input(v); });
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
    index_dynamic(env_conjuncts_, env_dynamic_, env_index_);
    index_dynamic(sys_conjuncts_, sys_dynamic_, sys_index_);
  }

  // ---- states

  // What a state keeps of a valuation: everything, or (merging) the bundle
  // key plus every variable a goal reads. Two valuations that agree there
  // have the same bundle, hence the same successors, and the same goal
  // values, on states and (the key holds an edge goal's current variables) on
  // edges: they are bisimilar.
  void choose_state_variables() {
    state_mask_.assign(W_, 0);
    for (VarId v = 0; v < V_; ++v)
      if (!merge_ || ((key_mask_[v / 64] >> (v % 64)) & 1u)) state_mask_[v / 64] |= Word{1} << (v % 64);
    if (merge_)
      for (const auto* part : {&spec_.env_liveness, &spec_.sys_liveness})
        for (FormulaId f : *part) {
          const Support s = support(store_, f);
          for (const auto* vars : {&s.current, &s.next})
            for (VarId v : *vars) state_mask_[v / 64] |= Word{1} << (v % 64);
        }
    std::size_t kept = 0;
    for (Word w : state_mask_) kept += static_cast<std::size_t>(std::popcount(w));
    masking_ = kept < V_;
    // The answers to one choice share x': they can only collide when an output is dropped.
    dedupe_ = false;
    for (VarId v : output_slots_) dedupe_ = dedupe_ || !((state_mask_[v / 64] >> (v % 64)) & 1u);
    g_.state_variables = state_mask_;
    g_.merges_unread_variables = masking_;
    // Edge labels depend on the full x', y': lists of states cannot stand for them.
    share_lists_ = edge_goals_.empty();
  }
  void mask_state(Word* val) const {
    for (std::size_t w = 0; w < W_; ++w) val[w] &= state_mask_[w];
  }

  // Looks a valuation up, adding it as a new state (and its bundle, when new:
  // a task for the producer) when it is not known yet.
  // h: the valuation's hash; bh: its bundle key's.
  StateId intern(const Word* val, std::uint64_t h, std::uint64_t bh) {
    auto [id, fresh] = states_.find_or_add_hashed(val, h, g_.valuations);
    if (fresh) on_new_state(id, bh);
    return id;
  }
  void on_new_state(StateId id, std::uint64_t bh) {
    if (id >= UINT32_MAX - 1) throw_resource_error("the game has more than 2^32 states: " + counts());
    const Word* val = g_.valuations.data() + std::size_t(id) * W_;
    for (std::size_t w = 0; w < W_; ++w) key_[w] = val[w] & key_mask_[w];
    bundles_.reserve(1, bundle_keys_);
    const auto [b, fresh] = bundles_.find_or_add_hashed(key_.data(), bh, bundle_keys_);
    g_.state_bundle.push_back(b);
    if (fresh && pending_tasks_) pending_tasks_->keys.insert(pending_tasks_->keys.end(), key_.begin(), key_.end());
    if ((id & 4095) == 0) check_budget();
  }

  std::size_t estimated_bytes() const {
    const std::size_t states = g_.valuations.size() / W_;
    return g_.valuations.capacity() * sizeof(Word) + states_.bytes() + bundles_.bytes() +
           bundle_keys_.capacity() * sizeof(Word) +
           states * (4 /*state_bundle*/ + 4 /*pred_begin*/ + 4 /*bundle_state_ids*/) +
           g_.successors.capacity() * (4 + 4 /*pred_choices*/) + g_.choice_edges.capacity() * 4 +
           g_.choice_bundle.capacity() * 4 + g_.bundle_choices.capacity() * 8 + edge_labels_bytes() +
           (list_states_.capacity() + list_begin_.capacity()) * 4;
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
        progress_("bundles expanded", g_.num_bundles(), bundle_keys_.size() / W_);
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
    std::vector<Word> x(W_), state(W_);
    env_init.enumerate(nullptr, nullptr, [&](const Word* xv) {
      for (std::size_t w = 0; w < W_; ++w) x[w] = xv[w] & input_mask_[w];
      g_.init_inputs.insert(g_.init_inputs.end(), x.begin(), x.end());
      std::unordered_set<StateId> in_group;
      sys_init.enumerate(input_mask_.data(), x.data(), [&](const Word* xy) {
        states_.reserve(1, g_.valuations);
        std::copy(xy, xy + W_, state.begin());
        mask_state(state.data());
        for (std::size_t w = 0; w < W_; ++w) key_[w] = state[w] & key_mask_[w];
        const StateId s = intern(state.data(), hash_key(state.data(), W_), hash_key(key_.data(), W_));
        // Merged outputs can make two answers one state: list it once.
        if (!dedupe_ || in_group.insert(s).second) g_.init_states.push_back(s);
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

  // The bundle's residuals of the dynamic conjuncts of `list`: for ρe all
  // into env_list_, for ρs into core_list_ or dep_list_ by whether they read x'.
  // Conjuncts triggered by a current variable being 1 are found from the
  // key's set bits: one-hot regions make 199 of 200 region conjuncts idle.
  struct DynamicIndex {
    std::vector<std::size_t> always;              // checked in every bundle
    std::vector<Word> one_mask;                   // trigger variables of the others
    std::vector<std::vector<std::size_t>> on_one;  // variable → conjuncts it triggers at 1
  };
  DynamicIndex env_index_, sys_index_;
  std::vector<std::size_t> active_;
  void index_dynamic(const std::vector<Conjunct>& list, const std::vector<std::size_t>& dynamic, DynamicIndex& out) {
    out.one_mask.assign(W_, 0);
    out.on_one.assign(V_, {});
    for (std::size_t i : dynamic) {
      const Conjunct& c = list[i];
      if (c.has_trigger && c.trigger_value) {
        out.on_one[c.trigger_var].push_back(i);
        out.one_mask[c.trigger_var / 64] |= Word{1} << (c.trigger_var % 64);
      } else {
        out.always.push_back(i);
      }
    }
  }
  void collect_residuals(const std::vector<Conjunct>& list, const Word* key) {
    const bool env = &list == &env_conjuncts_;
    const DynamicIndex& index = env ? env_index_ : sys_index_;
    active_.assign(index.always.begin(), index.always.end());
    for (std::size_t w = 0; w < W_; ++w)
      for (Word bits = key[w] & index.one_mask[w]; bits; bits &= bits - 1) {
        const auto& on = index.on_one[w * 64 + static_cast<std::size_t>(std::countr_zero(bits))];
        active_.insert(active_.end(), on.begin(), on.end());
      }
    std::sort(active_.begin(), active_.end());  // conjunct order: the lists key the memos
    for (std::size_t i : active_) {
      const Conjunct& c = list[i];
      if (c.has_trigger && (((key[c.trigger_var / 64] >> (c.trigger_var % 64)) & 1u) != c.trigger_value))
        continue;
      const FormulaId r = conjunct_residual(i + (env ? 0 : env_conjuncts_.size()), c, key);
      if (r == FormulaStore::kTrue) continue;
      (env ? env_list_ : c.reads_next_input ? dep_list_ : core_list_).push_back(r);
    }
  }

  // A dense id per distinct list of residuals (in conjunct order): what the
  // memos below are keyed by.
  struct ListHash {
    std::size_t operator()(const std::vector<FormulaId>& list) const noexcept {
      std::uint64_t h = list.size();
      for (FormulaId r : list) h = mix(h ^ r);
      return static_cast<std::size_t>(h);
    }
  };
  std::unordered_map<std::vector<FormulaId>, FormulaId, ListHash> list_ids_;
  std::size_t list_bytes_ = 0;
  // See trim_memos().
  bool shared_memos_ = true;
  static constexpr FormulaId kUnshared = FormulaId(-2);  // the id of every list when memos are per bundle
  std::size_t bundles_produced_ = 0, memo_lookups_ = 0, memo_hits_ = 0;
  std::vector<Word> unshared_solutions_;
  FormulaId list_id(const std::vector<FormulaId>& list) {
    if (!shared_memos_) return kUnshared;
    auto it = list_ids_.find(list);
    if (it == list_ids_.end()) {
      it = list_ids_.emplace(list, static_cast<FormulaId>(list_ids_.size())).first;
      list_bytes_ += 64 + list.size() * sizeof(FormulaId);  // node, vector and its buffer, roughly
    }
    return it->second;
  }

  // Loads the search `moves` with the dynamic pieces of `list` unless it
  // holds them already (`loaded` is the id of the list it holds).
  void load(MoveSearch& moves, FormulaId& loaded, FormulaId id, const std::vector<FormulaId>& list) {
    if (loaded == id) return;
    moves.reset_dynamic();
    for (FormulaId r : list) moves.add_dynamic(compiler_.pieces(r));
    loaded = id;
  }

  // The solutions of a search whose dynamic pieces are `list` (with id `id`),
  // memoised by id: bundles whose residuals agree (the grid's
  // regions with the same pending letters) share one search.
  const std::vector<Word>& solutions(MoveSearch& moves, FormulaId& loaded, FormulaId id,
                                     const std::vector<FormulaId>& list, SolutionMemo& memo) {
    // The system's core decides (see trim_memos): ρe is often the same everywhere.
    const bool counted = &memo == &core_memo_;
    memo_lookups_ += counted;
    if (shared_memos_) {
      auto [it, fresh] = memo.index.try_emplace(id, static_cast<std::uint32_t>(memo.values.size()));
      if (!fresh) {
        memo_hits_ += counted;
        return memo.values[it->second];
      }
    }
    load(moves, loaded, id, list);
    std::vector<Word>& out = unshared_solutions_;
    out.clear();
    moves.enumerate(nullptr, nullptr, [&](const Word* v) {
      out.insert(out.end(), v, v + W_);
      if ((out.size() & 0xFFFF) == 0 && out.size() * sizeof(Word) > budget_ / 4)
        throw_resource_error("one state has more than " + std::to_string(out.size() / W_) +
                             " moves, past the memory budget of " + format_bytes(budget_) + " (--max-memory)");
      return true;
    });
    if (!shared_memos_) return out;
    memo.bytes += out.size() * sizeof(Word);
    memo.values.push_back(out);
    return memo.values.back();
  }

  // What the system's two phases need for a pair (core pieces, x'-reading pieces).
  struct DepContext {
    std::vector<Word> core_mask;  // output slots the core decides
    std::vector<Word> dep_mask;   // output slots phase 2 decides
    std::vector<Word> fixed;      // inputs and core slots: fixed in phase 2
    std::vector<Word> reads;      // fixed slots the x'-reading pieces mention
  };

  // The output slots the core decides: those its pieces mention.
  const Word* core_mask(FormulaId core_id) {
    if (!shared_memos_) core_masks_index_.clear(), core_masks_.clear();
    auto [it, fresh] = core_masks_index_.try_emplace(core_id, core_masks_.size());
    if (fresh) {
      core_masks_.resize(core_masks_.size() + W_);
      Word* m = core_masks_.data() + it->second;
      sys_core_.static_slots(m);
      for (FormulaId r : core_list_) compiler_.mention(compiler_.pieces(r), m);
      for (std::size_t w = 0; w < W_; ++w) m[w] &= ~input_mask_[w];
    }
    return core_masks_.data() + it->second;
  }

  // Contexts are keyed by the x'-reading pieces and the core's slots, not by
  // the core's pieces: regions with different adjacency share them.
  std::uint32_t dep_context(FormulaId core_id, FormulaId dep_id) {
    const Word* mask = core_mask(core_id);
    context_key_[0] = dep_id;
    std::copy(mask, mask + W_, context_key_.begin() + 1);
    const auto [id, fresh] = contexts_index_.find_or_add(context_key_.data(), context_keys_);
    if (!fresh) return id;
    load(sys_dep_, loaded_dep_, dep_id, dep_list_);
    // Cleared contexts keep their buffers: no allocation per bundle.
    if (id == contexts_.size()) contexts_.emplace_back();
    DepContext& c = contexts_[id];
    c.core_mask.assign(mask, mask + W_);
    c.dep_mask.assign(W_, 0);
    c.fixed.assign(W_, 0);
    c.reads.assign(W_, 0);
    sys_dep_.constrained_slots(c.reads.data());
    for (std::size_t w = 0; w < W_; ++w) {
      c.dep_mask[w] = ~input_mask_[w] & ~c.core_mask[w];
      c.fixed[w] = input_mask_[w] | c.core_mask[w];
      c.reads[w] &= c.fixed[w];
    }
    if (V_ % 64) c.dep_mask[W_ - 1] &= (Word{1} << (V_ % 64)) - 1;
    return id;
  }

  // Phase 2 of the system's search: the x'-reading pieces' completions
  // (restricted to dep_mask) of `start` (x' and a core solution), memoised on
  // (context, the fixed slots those pieces read). Returns a range in dep_ext_.
  // Also sets completion_value_: the id of the completions' masked values (see share_lists_).
  std::pair<std::size_t, std::size_t> completions(std::uint32_t ctx, FormulaId dep_id, const Word* start) {
    const DepContext& c = contexts_[ctx];
    dep_key_[0] = ctx;
    for (std::size_t w = 0; w < W_; ++w) dep_key_[1 + w] = start[w] & c.reads[w];
    auto [entry, fresh] = dep_memo_.find_or_add(dep_key_.data(), dep_memo_keys_);
    if (!fresh) {
      completion_value_ = dep_values_[entry];
      return dep_ranges_[entry];
    }
    load(sys_dep_, loaded_dep_, dep_id, dep_list_);
    sys_dep_.set_decision_mask(c.dep_mask.data());
    const std::size_t begin = dep_ext_.size();
    sys_dep_.enumerate(c.fixed.data(), start, [&](const Word* xy) {
      for (std::size_t w = 0; w < W_; ++w) dep_ext_.push_back(xy[w] & c.dep_mask[w]);
      return true;
    });
    dep_ranges_.push_back({begin, dep_ext_.size()});
    completion_value_ = 0;
    if (share_lists_) {
      std::vector<Word> masked(dep_ext_.begin() + std::ptrdiff_t(begin), dep_ext_.end());
      for (std::size_t i = 0; i < masked.size(); ++i) masked[i] &= state_mask_[i % W_];
      completion_value_ = intern_value(std::move(masked));
    }
    dep_values_.push_back(completion_value_);
    return dep_ranges_.back();
  }

  // ---- shared successor lists
  //
  // A choice's successors, as states, are a function of the bundle's core
  // solutions and their patterns (its shape), of x' and of the completions'
  // values, all masked to the state's variables. Merged states make many
  // choices alike: the grid's (region, pending) bundles with input x' give
  // the successors of (region, pending ∪ x'), 51 k lists for 1.29 M choices.
  // The producer names each list by those parts, without building it, and
  // sends a known list as its id alone; the consumer copies its states.
  // Lists pay only when they repeat: after kProbeChoices choices with fewer
  // than 1 in 4 repeated, sharing stops. The graph is the same either way.
  static constexpr std::size_t kProbeChoices = std::size_t{1} << 16;
  bool share_lists_ = true;
  std::size_t choices_produced_ = 0, list_hits_ = 0;
  std::uint32_t completion_value_ = 0;
  std::vector<std::uint32_t> dep_values_;  // per completion memo entry
  struct WordsHash {
    std::size_t operator()(const std::vector<Word>& v) const noexcept {
      return static_cast<std::size_t>(hash_key(v.data(), v.size()) ^ v.size());
    }
  };
  std::unordered_map<std::vector<Word>, std::uint32_t, WordsHash> values_, shapes_;
  std::size_t value_bytes_ = 0;
  KeyIndex list_parts_{3};                 // chained list keys, see list_for()
  std::vector<Word> list_part_keys_;
  std::vector<std::uint32_t> list_of_part_;  // prefix id → list id, or kNoList
  std::uint32_t lists_made_ = 0;
  std::vector<Word> list_key_;

  std::uint32_t intern_value(std::vector<Word>&& v) {
    value_bytes_ += 64 + v.size() * sizeof(Word);
    return values_.try_emplace(std::move(v), static_cast<std::uint32_t>(values_.size())).first->second;
  }
  std::uint32_t shape_id(std::size_t num_core) {
    std::vector<Word> key;
    key.reserve(num_core * (W_ + 1));
    for (std::size_t k = 0; k < num_core; ++k) {
      key.push_back(pattern_of_[k]);
      for (std::size_t w = 0; w < W_; ++w) key.push_back(core_[k * W_ + w] & state_mask_[w]);
    }
    value_bytes_ += 64 + key.size() * sizeof(Word);
    return shapes_.try_emplace(std::move(key), static_cast<std::uint32_t>(shapes_.size())).first->second;
  }
  // The list id of (shape, masked x', a completion value per pattern), and
  // whether it is new (kNoList when no more ids are left). Parts are chained: [shape, x'] then one pattern at a
  // time, each step a fixed-width key.
  std::pair<std::uint32_t, bool> list_for(std::uint32_t shape, const Word* xv, const std::uint32_t* values,
                                          std::size_t num_values) {
    Word x_part = 0;  // the masked x' itself when it fits one word, else a value id
    bool small_x = true;
    for (std::size_t w = 1; w < W_; ++w) small_x = small_x && (xv[w] & input_mask_[w] & state_mask_[w]) == 0;
    small_x = small_x && ((xv[0] & input_mask_[0] & state_mask_[0]) >> 63) == 0;
    if (small_x) {
      x_part = xv[0] & input_mask_[0] & state_mask_[0];
    } else {
      std::vector<Word> x(W_);
      for (std::size_t w = 0; w < W_; ++w) x[w] = xv[w] & input_mask_[w] & state_mask_[w];
      x_part = Word{1} << 63 | intern_value(std::move(x));
    }
    // The first part repeats for a bundle's choices when x' is masked away.
    std::uint32_t prefix = 0;
    if (first_part_valid_ && first_part_shape_ == shape && first_part_x_ == x_part) {
      prefix = first_part_;
    } else {
      prefix = list_part(Word{shape}, x_part);
      first_part_valid_ = true;
      first_part_shape_ = shape;
      first_part_x_ = x_part;
      first_part_ = prefix;
    }
    for (std::size_t p = 0; p < num_values; ++p) prefix = list_part(Word{1} << 32 | prefix, Word{values[p]});
    std::uint32_t& list = list_of_part_[prefix];
    if (list != kNoList) return {list, false};
    // Ids leave bit 31 to kFreshList; past that, new lists are not shared (kNoList | kFreshList == kNoList).
    if (lists_made_ >= kFreshList - 1) return {kNoList, true};
    list = lists_made_++;
    return {list, true};
  }
  std::uint32_t list_part(Word a, Word b) {
    list_key_.assign({a, b, 0});
    list_parts_.reserve(1, list_part_keys_);
    const std::uint32_t id =
        list_parts_.find_or_add_hashed(list_key_.data(), hash_key(list_key_.data(), 3), list_part_keys_).first;
    if (id >= list_of_part_.size()) list_of_part_.resize(id + 1, kNoList);
    return id;
  }
  bool first_part_valid_ = false;
  std::uint32_t first_part_shape_ = 0, first_part_ = 0;
  Word first_part_x_ = 0;
  void stop_sharing_lists() {
    share_lists_ = false;
    first_part_valid_ = false;
    value_bytes_ = 0;
    values_ = {};
    shapes_ = {};
    list_parts_.clear();
    list_part_keys_ = {};
    list_of_part_ = {};
    dep_values_.assign(dep_values_.size(), 0);
  }

  // The memos are caches: past about this many bytes they are all dropped
  // and refilled (a 20-bit counter has a million bundles that share nothing).
  // They go together because they are keyed by list ids, which restart.
  static constexpr std::size_t kMemoBytes = std::size_t{64} << 20;
  std::size_t memo_bytes() const {
    return env_memo_.bytes + core_memo_.bytes + list_bytes_ +
           (dep_ext_.size() + dep_memo_keys_.size() + context_keys_.size() + core_masks_.size()) * sizeof(Word) +
           context_keys_.size() * 4 * sizeof(Word);
  }
  // What per-bundle memos drop at every bundle.
  void clear_phase2_memos() {
    contexts_index_.clear();
    context_keys_.clear();
    dep_memo_.clear();
    dep_memo_keys_.clear();
    dep_ext_.clear();
    dep_ranges_.clear();
    dep_values_.clear();
    loaded_env_ = loaded_core_ = loaded_dep_ = FormulaId(-1);
  }
  void clear_memos() {
    list_ids_.clear();
    list_bytes_ = 0;
    env_memo_ = {};
    core_memo_ = {};
    core_masks_index_.clear();
    core_masks_.clear();
    clear_phase2_memos();
  }
  // Memos shared across bundles pay when bundles read alike (the grid: 256
  // distinct searches for 50,176 bundles) and only cost when they do not (a
  // counter: every bundle its own). So after kProbeBundles bundles, a build
  // whose bundles found their system core memoised less than 1 time in 8
  // keeps its memos per bundle from then on. Either way the graph is the same.
  static constexpr std::size_t kProbeBundles = 2048;
  void trim_memos() {
    if (shared_memos_ && ++bundles_produced_ == kProbeBundles && memo_hits_ * 8 < memo_lookups_) {
      shared_memos_ = false;
      clear_memos();
    }
    if (!shared_memos_) {
      clear_phase2_memos();
      return;
    }
    if (memo_bytes() > kMemoBytes) clear_memos();
  }

  // ---- the producer: a bundle's moves, from its key alone. It owns the
  // searches, the residual store and the memos; it reads nothing of the graph.

  void produce(const Word* key, BundleMoves& out) {
    trim_memos();
    env_list_.clear();
    core_list_.clear();
    dep_list_.clear();
    collect_residuals(env_conjuncts_, key);
    collect_residuals(sys_conjuncts_, key);
    const FormulaId env_id = list_id(env_list_);
    const FormulaId core_id = list_id(core_list_);
    const FormulaId dep_id = list_id(dep_list_);
    // Edge goals read the bundle's current values: compile their residuals once per bundle.
    std::vector<const detail::Program*> edge_programs;
    for (const EdgeGoal& eg : edge_goals_) edge_programs.push_back(&edge_program(residual(eg.formula, key)));

    // Copies: the memos may be dropped by a later bundle, and `solutions`
    // may reallocate memo.values.
    moves_ = solutions(env_moves_, loaded_env_, env_id, env_list_, env_memo_);
    core_.clear();
    if (!moves_.empty()) {
      sys_core_.set_decision_mask(core_mask(core_id));
      core_ = solutions(sys_core_, loaded_core_, core_id, core_list_, core_memo_);
    }
    const std::uint32_t ctx = dep_context(core_id, dep_id);
    const DepContext& c = contexts_[ctx];
    const std::size_t num_core = core_.size() / W_;
    for (std::size_t k = 0; k < num_core; ++k)
      for (std::size_t w = 0; w < W_; ++w) core_[k * W_ + w] &= c.core_mask[w];

    // Core solutions that phase 2 cannot tell apart (they agree on the slots
    // it reads) share their completions: look those up once per pattern.
    pattern_of_.assign(num_core, 0);
    patterns_.clear();
    for (std::size_t k = 0; k < num_core; ++k) {
      std::size_t p = 0;
      for (; p < patterns_.size(); ++p) {
        const Word* a = core_.data() + patterns_[p] * W_;
        const Word* bk = core_.data() + k * W_;
        std::size_t w = 0;
        while (w < W_ && (a[w] & c.reads[w]) == (bk[w] & c.reads[w])) ++w;
        if (w == W_) break;
      }
      if (p == patterns_.size()) patterns_.push_back(k);
      pattern_of_[k] = static_cast<std::uint32_t>(p);
    }

    // Successor valuations are collected for the whole bundle and looked up
    // in one batch (see KeyIndex::reserve).
    std::vector<Word>& batch = out.batch;
    batch.clear();
    out.ends.clear();
    out.lists.clear();
    const bool share = share_lists_;
    const std::uint32_t shape = share ? shape_id(num_core) : 0;
    values_of_pattern_.resize(patterns_.size());
    std::vector<Word> start(W_);
    ranges_.resize(patterns_.size());
    const std::size_t num_moves = moves_.size() / W_;
    for (std::size_t m = 0; m < num_moves; ++m) {
      const Word* xv = moves_.data() + m * W_;
      std::size_t count = 0;
      for (std::size_t p = 0; p < patterns_.size(); ++p) {
        const Word* core = core_.data() + patterns_[p] * W_;
        for (std::size_t w = 0; w < W_; ++w) start[w] = (xv[w] & input_mask_[w]) | core[w];
        ranges_[p] = completions(ctx, dep_id, start.data());
        values_of_pattern_[p] = completion_value_;
      }
      if (share) {
        const auto [list, fresh] = list_for(shape, xv, values_of_pattern_.data(), patterns_.size());
        ++choices_produced_;
        if (!fresh) {
          ++list_hits_;
          out.lists.push_back(list);
          out.ends.push_back(static_cast<std::uint32_t>(batch.size() / W_));
          continue;
        }
        out.lists.push_back(list | kFreshList);
      }
      for (std::size_t k = 0; k < num_core; ++k) {
        const auto [begin, end] = ranges_[pattern_of_[k]];
        count += (end - begin) / W_;
      }
      std::size_t at = batch.size();
      if ((at + count * W_) * sizeof(Word) > budget_ / 4)
        throw_resource_error("one state has more than " + std::to_string((at / W_) + count) +
                             " successors, past the memory budget of " + format_bytes(budget_) +
                             " (--max-memory)");
      batch.resize(at + count * W_);
      Word* dst = batch.data() + at;
      for (std::size_t k = 0; k < num_core; ++k) {
        const Word* core = core_.data() + k * W_;
        const auto [begin, end] = ranges_[pattern_of_[k]];
        for (std::size_t e = begin; e < end; e += W_, dst += W_)
          for (std::size_t w = 0; w < W_; ++w) dst[w] = (xv[w] & input_mask_[w]) | core[w] | dep_ext_[e + w];
      }
      out.ends.push_back(static_cast<std::uint32_t>(batch.size() / W_));
    }
    // The producer's tables count against no budget the consumer checks: keep them small.
    if (share && ((choices_produced_ >= kProbeChoices && list_hits_ * 4 < choices_produced_) ||
                  value_bytes_ + list_part_keys_.capacity() * sizeof(Word) + list_parts_.bytes() > budget_ / 16))
      stop_sharing_lists();
    std::size_t n = batch.size() / W_;
    // Edge labels from the full valuations; merged states keep every
    // variable an edge goal reads, so merging never joins two labels.
    std::size_t label_words = (n + 63) / 64;
    out.edge_labels.assign(edge_goals_.size() * label_words, 0);
    for (std::size_t gi = 0; gi < edge_goals_.size(); ++gi)
      for (std::size_t i = 0; i < n; ++i)
        if (edge_programs[gi]->evaluate(batch.data() + i * W_))
          out.edge_labels[gi * label_words + i / 64] |= Word{1} << (i % 64);
    if (masking_) {
      for (std::size_t i = 0; i < n; ++i) mask_state(batch.data() + i * W_);
      if (dedupe_) n = drop_repeated_successors(out);
    }
    out.hashes.resize(n);
    out.bundle_hashes.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Word* v = batch.data() + i * W_;
      out.hashes[i] = hash_key(v, W_);
      for (std::size_t w = 0; w < W_; ++w) key_scratch_[w] = v[w] & key_mask_[w];
      out.bundle_hashes[i] = hash_key(key_scratch_.data(), W_);
    }
  }

  // Merged answers to one choice can be the same state: keeps the first of
  // each (their edge labels agree), compacting valuations, ends and labels.
  // Returns the new number of successors.
  std::size_t drop_repeated_successors(BundleMoves& out) {
    std::vector<Word>& batch = out.batch;
    const std::size_t n = batch.size() / W_, label_words = (n + 63) / 64;
    const std::size_t goals = edge_goals_.size();
    std::vector<Word> labels(out.edge_labels.size(), 0);
    std::size_t kept = 0, begin = 0;
    for (std::uint32_t& end : out.ends) {
      const std::size_t first_kept = kept;
      seen_.clear();
      for (std::size_t i = begin; i < end; ++i) {
        const Word* v = batch.data() + i * W_;
        if (!seen_.insert(hash_key(v, W_)).second) {
          bool repeated = false;
          for (std::size_t j = first_kept; j < kept && !repeated; ++j)
            repeated = std::equal(v, v + W_, batch.data() + j * W_);
          if (repeated) continue;
        }
        if (kept != i) std::copy(v, v + W_, batch.data() + kept * W_);
        for (std::size_t gi = 0; gi < goals; ++gi)
          if ((out.edge_labels[gi * label_words + i / 64] >> (i % 64)) & 1u)
            labels[gi * label_words + kept / 64] |= Word{1} << (kept % 64);
        ++kept;
      }
      begin = end;
      end = static_cast<std::uint32_t>(kept);
    }
    batch.resize(kept * W_);
    // consume() reads the labels at ⌈kept/64⌉ words per goal.
    const std::size_t kept_words = (kept + 63) / 64;
    out.edge_labels.assign(goals * kept_words, 0);
    for (std::size_t gi = 0; gi < goals; ++gi)
      std::copy(labels.begin() + std::ptrdiff_t(gi * label_words),
                labels.begin() + std::ptrdiff_t(gi * label_words + kept_words),
                out.edge_labels.begin() + std::ptrdiff_t(gi * kept_words));
    return kept;
  }

  // ---- the consumer: adds a bundle's moves to the graph, numbering new
  // states (and bundles) in the order it meets them.

  void consume(BundleId b, const BundleMoves& moves) {
    const std::size_t n = moves.batch.size() / W_;
    const std::size_t base = g_.successors.size();
    auto too_many_edges = [&] { throw_resource_error("the game has more than 2^32 edges: " + counts()); };
    if (base + n >= UINT32_MAX) too_many_edges();
    states_.reserve(n, g_.valuations);
    // Two stages ahead: the slot, then the key it names.
    constexpr std::size_t kSlotAhead = 16, kKeyAhead = 8;
    const std::uint64_t* hashes = moves.hashes.data();
    for (std::size_t i = 0; i < std::min(n, kSlotAhead); ++i) states_.prefetch_slot(hashes[i]);
    // Straight into the graph when no list is shared; else into interned_,
    // from which the choices take their ranges.
    auto intern_batch = [&](auto&& append) {
      for (std::size_t i = 0; i < n; ++i) {
        if (i + kSlotAhead < n) states_.prefetch_slot(hashes[i + kSlotAhead]);
        if (i + kKeyAhead < n) states_.prefetch_key(hashes[i + kKeyAhead], g_.valuations.data());
        append(intern(moves.batch.data() + i * W_, hashes[i], moves.bundle_hashes[i]));
      }
    };
    if (moves.lists.empty()) {
      intern_batch([&](StateId t) { g_.successors.push_back(t); });
      for (std::uint32_t end : moves.ends) {
        g_.choice_edges.push_back(static_cast<EdgeId>(base + end));
        g_.choice_bundle.push_back(b);
      }
    } else {
      interned_.clear();
      intern_batch([&](StateId t) { interned_.push_back(t); });
      std::size_t at = 0;
      for (std::size_t m = 0; m < moves.ends.size(); ++m) {
        const std::uint32_t list = moves.lists[m];
        const std::size_t end = moves.ends[m];
        if (list == kNoList || (list & kFreshList)) {
          g_.successors.insert(g_.successors.end(), interned_.begin() + std::ptrdiff_t(at),
                               interned_.begin() + std::ptrdiff_t(end));
          if (list & kFreshList) {
            if ((list & ~kFreshList) + 1 != list_begin_.size())
              throw Error(ErrorKind::Internal, "enumerator: shared successor lists out of order");
            list_states_.insert(list_states_.end(), interned_.begin() + std::ptrdiff_t(at),
                                interned_.begin() + std::ptrdiff_t(end));
            list_begin_.push_back(static_cast<std::uint32_t>(list_states_.size()));
          }
          at = end;
        } else {
          // A list seen earlier, maybe earlier in this bundle.
          if (g_.successors.size() + (list_begin_[list + 1] - list_begin_[list]) + n >= UINT32_MAX) too_many_edges();
          g_.successors.insert(g_.successors.end(), list_states_.begin() + list_begin_[list],
                               list_states_.begin() + list_begin_[list + 1]);
        }
        g_.choice_edges.push_back(static_cast<EdgeId>(g_.successors.size()));
        g_.choice_bundle.push_back(b);
      }
    }
    const std::size_t label_words = (n + 63) / 64;
    for (std::size_t gi = 0; gi < edge_goals_.size(); ++gi) {
      auto& bits = edge_labels_[gi];
      bits.resize((base + n + 63) / 64, 0);
      for (std::size_t i = 0; i < n; ++i)
        if ((moves.edge_labels[gi * label_words + i / 64] >> (i % 64)) & 1u)
          bits[(base + i) / 64] |= Word{1} << ((base + i) % 64);
    }
    g_.bundle_choices.push_back(static_cast<ChoiceId>(g_.choice_bundle.size()));
    if ((base >> 16) != (g_.successors.size() >> 16)) check_budget();
  }

  const detail::Program& edge_program(FormulaId r) {
    auto it = programs_.find(r);
    if (it == programs_.end()) it = programs_.emplace(r, detail::compile_program(residuals_, r)).first;
    return it->second;
  }

  // Bundles are expanded in the order they were found. With two or more
  // threads, one thread produces the bundles' moves while this one consumes
  // them; the producer runs the same code in the same order, so the graph is
  // the same for every thread count.
  // The first kSerialBundles bundles are expanded on this thread alone: a
  // small game is done before a second thread would have started.
  static constexpr BundleId kSerialBundles = 1024;
  void explore(unsigned threads) {
    BundleMoves moves;
    std::vector<Word> key(W_);
    auto serial = [&](BundleId b, BundleId stop) {
      for (; b < stop && std::size_t(b) * W_ < bundle_keys_.size(); ++b) {
        std::copy(bundle_keys_.begin() + std::ptrdiff_t(b) * W_, bundle_keys_.begin() + std::ptrdiff_t(b + 1) * W_,
                  key.begin());
        produce(key.data(), moves);
        consume(b, moves);
      }
      return b;
    };
    BundleId b = serial(0, threads > 1 ? kSerialBundles : kNoBundle);
    if (threads > 1 && std::size_t(b) * W_ < bundle_keys_.size()) b = explore_pipelined(b);
    serial(b, kNoBundle);
    check_budget();
  }

  // The queues carry batches, not single bundles: a 20-bit counter has a
  // million bundles of one edge each, and a hand-off per bundle would cost
  // more than the bundle.
  struct MovesBatch {
    std::vector<BundleMoves> moves;
    std::size_t count = 0;
    std::exception_ptr error;  // the producer failed on moves[count]
  };
  static constexpr std::size_t kBatchBundles = 256;
  static constexpr std::size_t kBatchEdges = std::size_t{1} << 14;
  static constexpr std::size_t kBatchesInFlight = 4;

  // Returns the first bundle it did not expand: all of them, unless the
  // graph turned out to be a chain of narrow BFS levels (a counter), where
  // every bundle would wait for a hand-off between the threads; then the
  // rest is left to the single-threaded loop.
  static constexpr std::size_t kWindowBatches = 256, kMinBundlesPerBatch = 4;
  BundleId explore_pipelined(BundleId first) {
    tbb::concurrent_bounded_queue<TaskBatch> tasks;
    tbb::concurrent_bounded_queue<MovesBatch*> done, spare;
    std::vector<MovesBatch> pool(kBatchesInFlight);
    for (auto& m : pool) {
      m.moves.resize(kBatchBundles);
      spare.push(&m);
    }
    TaskBatch pending;
    pending.keys.assign(bundle_keys_.begin() + std::ptrdiff_t(first) * W_, bundle_keys_.end());
    pending_tasks_ = &pending;
    std::thread producer([&] {
      try {
        std::vector<Word> keys;  // bundles received, not yet produced
        std::size_t next = 0;
        for (;;) {
          if (next * W_ == keys.size()) {
            keys.clear();
            next = 0;
            TaskBatch t;
            tasks.pop(t);  // blocks: nothing else to do
            if (t.keys.empty()) return;
            keys = std::move(t.keys);
          }
          MovesBatch* m = nullptr;
          spare.pop(m);
          if (!m) return;  // the consumer failed and stops the pipeline
          m->count = 0;
          m->error = nullptr;
          std::size_t edges = 0;
          while (m->count < kBatchBundles && edges < kBatchEdges) {
            if (next * W_ == keys.size()) {
              // Take what else has arrived, without waiting for it.
              TaskBatch t;
              if (!tasks.try_pop(t)) break;
              if (t.keys.empty()) {
                tasks.push(std::move(t));  // seen again once this batch is out
                break;
              }
              keys.erase(keys.begin(), keys.begin() + std::ptrdiff_t(next * W_));
              next = 0;
              keys.insert(keys.end(), t.keys.begin(), t.keys.end());
            }
            try {
              produce(keys.data() + next * W_, m->moves[m->count]);
            } catch (...) {
              m->error = std::current_exception();
              done.push(m);
              return;
            }
            edges += m->moves[m->count].batch.size() / W_;
            ++m->count;
            ++next;
          }
          done.push(m);
        }
      } catch (const tbb::user_abort&) {
        // The consumer stopped (an error of its own).
      }
    });
    auto flush = [&] {
      if (pending.keys.empty()) return;
      tasks.push(std::move(pending));
      pending.keys.clear();
    };
    try {
      BundleId b = first;
      std::size_t window_batches = 0, window_bundles = 0;
      auto take = [&](MovesBatch* m) {
        for (std::size_t i = 0; i < m->count; ++i) consume(b++, m->moves[i]);
        if (m->error) std::rethrow_exception(m->error);
        window_bundles += m->count;
        spare.push(m);
      };
      while (std::size_t(b) * W_ < bundle_keys_.size()) {
        flush();
        MovesBatch* m = nullptr;
        done.pop(m);
        take(m);
        if (++window_batches == kWindowBatches) {
          if (window_bundles < kMinBundlesPerBatch * kWindowBatches) break;
          window_batches = window_bundles = 0;
        }
      }
      // Stop the producer; what it still sends is consumed in order.
      pending_tasks_ = nullptr;
      tasks.push(TaskBatch{});
      std::atomic<bool> finished{false};
      std::thread waiter([&] {
        producer.join();
        finished = true;
      });
      try {
        for (;;) {
          MovesBatch* m = nullptr;
          if (done.try_pop(m)) take(m);
          else if (finished) break;
          else std::this_thread::yield();
        }
      } catch (...) {
        spare.push(nullptr);  // in case the producer waits for a batch
        waiter.join();
        throw;
      }
      waiter.join();
      MovesBatch* m = nullptr;
      while (done.try_pop(m)) take(m);
      return b;
    } catch (...) {
      // Wake the producer wherever it waits (a TBB queue's abort() only
      // reaches operations already waiting): the stop batch, and a null
      // batch to fill. Both queues are unbounded, so neither push blocks.
      pending_tasks_ = nullptr;
      if (producer.joinable()) {
        tasks.push(TaskBatch{});
        spare.push(nullptr);
        producer.join();
      }
      throw;
    }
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
          // A goal over bundle-key variables only (the grid's pending bits and
          // region) is one evaluation per bundle.
          bool on_key = true;
          for (const auto* vars : {&s.current, &s.next})
            for (VarId v : *vars) on_key = on_key && ((key_mask_[v / 64] >> (v % 64)) & 1u);
          if (on_key) {
            std::vector<char> holds(g_.num_bundles());
            for (std::size_t b = 0; b < holds.size(); ++b) holds[b] = prog.evaluate(bundle_keys_.data() + b * W_);
            for (StateId t = 0; t < n; ++t)
              if (holds[g_.state_bundle[t]]) goal.states.set(t);
          } else {
            for (StateId t = 0; t < n; ++t)
              if (prog.evaluate(g_.valuations.data() + std::size_t(t) * W_)) goal.states.set(t);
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
    // state → predecessor choices, by counting sort, on the state table's
    // memory (no longer needed, and already written once).
    g_.pred_begin.assign(n + 1, 0);
    for (StateId t : g_.successors) ++g_.pred_begin[t + 1];
    for (std::size_t s = 0; s < n; ++s) g_.pred_begin[s + 1] += g_.pred_begin[s];
    g_.pred_choices = states_.release().recycle_as<ChoiceId>();
    g_.pred_choices.resize(g_.successors.size());
    // pred_begin[t] serves as t's cursor, which leaves it at t+1's start;
    // shifting back restores it.
    for (ChoiceId c = 0; c < g_.num_choices(); ++c)
      for (EdgeId e = g_.choice_edges[c]; e < g_.choice_edges[c + 1]; ++e)
        g_.pred_choices[g_.pred_begin[g_.successors[e]]++] = c;
    for (std::size_t s = n; s > 0; --s) g_.pred_begin[s] = g_.pred_begin[s - 1];
    g_.pred_begin[0] = 0;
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
  bool merge_ = false;
  std::vector<Word> state_mask_;  // the variables a state keeps (choose_state_variables)
  bool masking_ = false;          // some variable is dropped
  bool dedupe_ = false;           // some output is dropped: answers to one choice can merge
  std::unordered_set<std::uint64_t> seen_;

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
  std::vector<Word> key_;          // the consumer's scratch bundle key
  std::vector<Word> key_scratch_;  // the producer's
  unsigned threads_;
  // Set while the pipeline runs: the consumer's new bundles, sent to the
  // producer in batches.
  TaskBatch* pending_tasks_ = nullptr;
  // Memoised searches (see solutions(), dep_context(), completions()).
  std::vector<FormulaId> env_list_, core_list_, dep_list_;
  FormulaId loaded_env_ = FormulaId(-1), loaded_core_ = FormulaId(-1), loaded_dep_ = FormulaId(-1);
  SolutionMemo env_memo_, core_memo_;
  std::unordered_map<FormulaId, std::size_t> core_masks_index_;  // core list id → offset in core_masks_
  std::vector<Word> core_masks_;
  KeyIndex contexts_index_;  // [dep list id, core mask] → context
  std::vector<Word> context_key_, context_keys_;
  std::vector<DepContext> contexts_;
  KeyIndex dep_memo_;
  std::vector<Word> dep_key_, dep_memo_keys_, dep_ext_;
  std::vector<std::pair<std::size_t, std::size_t>> dep_ranges_, ranges_;
  std::vector<std::size_t> patterns_;       // per distinct pattern: a core solution that has it
  std::vector<std::uint32_t> pattern_of_;   // core solution → its pattern
  std::vector<std::uint32_t> values_of_pattern_;  // per pattern: its completions' value id
  // The consumer's copy of the shared lists: list id → its states.
  std::vector<std::uint32_t> list_begin_{0};
  std::vector<StateId> list_states_;
  std::vector<StateId> interned_;  // the consumer's scratch: a bundle's batch, as states
};

}  // namespace

GameGraph build_game(const Spec& spec, const BuildOptions& options, BuildStats* stats) {
  Enumerator e(spec, options);
  return e.run(stats);
}

}  // namespace gr1x
