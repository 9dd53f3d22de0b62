// Internal: enumerating the moves of one step (x' for ρe, y' for ρs, initial
// valuations for θe/θs) without trying all 2^k assignments.
//
// Formulas are first partially evaluated on the known current-state values
// (residuals live in their own hash-consed store, over "slots": slot v is the
// next value of variable v). Each residual is compiled once into pieces:
// unit literals, binary clauses (kept as per-literal implication masks when
// they hold for every bundle), longer clauses as bit masks, disjunctions of
// cubes (LTLMoP's `∨_q (r_q ∧ ∧_{p≠q} ¬r_p)` region constraints) as cube
// masks, and — for what has none of these forms — general formulas checked
// by three-valued evaluation.
// A DPLL-style search with word-parallel propagation then enumerates exactly
// the solutions: a one-hot group costs one propagation per real successor.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <memory_resource>
#include <span>
#include <type_traits>
#include <vector>

#include "gr1x/spec.hpp"

namespace gr1x::detail {

using Word = std::uint64_t;

// A formula compiled into a flat post-order program over slots.
struct Program {
  struct Instr {
    Op op;
    std::uint32_t arg;    // Var: slot; And/Or/Xor/Not: index of first child in `kids`
    std::uint32_t arity;
  };
  std::vector<Instr> code;
  std::vector<std::uint32_t> kids;  // child instruction indices
  bool evaluate(const Word* slots) const;
  // evaluate() on `count` <= 64 valuations at once (valuation i at
  // slots + i·words): bit i of the result is evaluate(slots + i·words).
  Word evaluate_lanes(const Word* slots, std::size_t count, std::size_t words) const;
  // Three-valued (Kleene): 0 false, 1 true, 2 unknown. A function of which
  // support slots are assigned and their values alone, so past
  // kMemoAfterCalls calls a program of at most kMemoSlots slots answers
  // from a table over those (2 bits an entry, 3 until computed): a static
  // conjunct of the system's core is evaluated at every node of every core
  // search (water_reservoir: 2 programs, 3,500 calls of 1,350 instructions).
  // Past 8 calls rather than 32 since a miss fills a block of 64 keys
  // (water_reservoir's 23 level programs made 320 calls before their
  // tables, 14 each; the 1,000-region mailbot's memory is the same).
  // The table is a cache in a const object: a Program belongs to one
  // PieceCompiler, used by one thread at a time.
  std::uint8_t evaluate3(const Word* assigned, const Word* value) const;
  std::uint8_t evaluate3_uncached(const Word* assigned, const Word* value) const;
  static constexpr std::size_t kMemoSlots = 8;
  static constexpr std::uint32_t kMemoAfterCalls = 8;
  mutable std::uint32_t calls3 = 0;
  mutable std::vector<std::uint32_t> support;  // the slots Var instructions read, increasing (with the table)
  mutable std::vector<std::uint8_t> memo3;
  mutable std::vector<std::uint32_t> support_index;  // per Var instruction, its slot's place in `support` (fill_block())
  // With the table, the support's word and bits there when it lies in one
  // word (0: it does not), for the key's PEXT.
  mutable std::size_t support_word = 0;
  mutable Word support_bits = 0;
  // Tests only: the PEXT key's halves swapped (tests/solver/program_memo_test.cpp
  // must then see wrong answers).
  bool key_mutation = false;
  void fill_block(std::size_t block) const;
};
Program compile_program(const FormulaStore& store, FormulaId f);

// The compiled form of one residual formula. Its lists allocate from a
// memory resource: PieceCompiler gives its pieces its arena (a compile made
// 6-8 allocations, the adder CNF's a few KiB each, at ~200 instructions a
// malloc: water_reservoir's 281 compiles made 1,300); a copy allocates
// from the default resource.
struct Pieces {
  Pieces() = default;
  explicit Pieces(std::pmr::memory_resource* arena)
      : unit_pos(arena), unit_neg(arena), binary(arena), clauses(arena), dnfs(arena), generals(arena),
        mask_parts(arena), flat_masks(arena) {}
  bool unsatisfiable = false;
  std::pmr::vector<Word> unit_pos, unit_neg;           // W words each
  std::pmr::vector<std::pair<std::uint32_t, std::uint32_t>> binary;  // literal codes (slot*2 + negated)
  std::pmr::vector<std::uint32_t> clauses;             // per clause: length, then its literal codes
  std::pmr::vector<std::pmr::vector<Word>> dnfs;       // per DNF: per cube pos[W], neg[W]
  std::pmr::vector<std::uint32_t> generals;            // indices into the compiler's programs
  // Where PieceCompiler::pieces() keeps the slots the above mention,
  // generals aside (see PieceCompiler::mentioned_slots).
  static constexpr std::size_t kNoSlots = ~std::size_t{0};
  std::size_t slots_at = kNoSlots;
  // Every clause's literals increase: true of what the compiler compiles,
  // not known of other pieces (a PieceSource renumbers slots). See
  // MoveSearch's clause masks.
  bool normalised = false;
  // With one-word valuations, the binary and then the longer clauses as
  // MoveSearch's clause masks, and whether each clause's literals increase:
  // kept by the second load of these pieces into a search (has_masks), a
  // cache for the searches of the same thread (error_resilience loads the
  // same pieces many times, each time for a few propagations).
  mutable std::vector<std::pair<Word, Word>> clause_masks;
  mutable bool loaded = false, has_masks = false, masks_ordered = false;
  // What PieceCompiler::pieces() compiled gives its masks at its first
  // load from these (masks_by_parts; PieceCompiler::append_clause_masks): per conjunct
  // filed, in order, its entry in the compiler's conjunct memo (code
  // entry·4), which holds that conjunct's masks, or a clause of literals
  // filed as it is (code i·4 + 1 binary, i·4 + 2 longer), its mask
  // flat_masks[i]. water_reservoir's adder CNF, 900 literals a residual,
  // was read literal by literal at each first load, and keeping the masks
  // with each residual's pieces cost 56 page faults of 560.
  std::pmr::vector<std::uint32_t> mask_parts;
  std::pmr::vector<std::pair<Word, Word>> flat_masks;
  bool masks_by_parts = false;
  // What PieceCompiler::pieces() compiles with one-word valuations: binary
  // and clauses are empty until PieceCompiler::fill_lists() makes them
  // from the mask parts (a search reads the masks; add_static(),
  // take_pieces() and a load whose masks cannot be ordered read the lists).
  bool lists_by_parts = false;
};

// Clauses as one array of literal codes and the end of each clause: the CNF
// conversion makes many short clauses, and one allocation per clause was most
// of the enumerator's time on small real specs.
struct Cnf {
  std::vector<std::uint32_t> lits;
  std::vector<std::uint32_t> ends;  // clause i is lits[ends[i-1], ends[i])

  std::size_t size() const { return ends.size(); }
  std::span<const std::uint32_t> clause(std::size_t i) const {
    const std::uint32_t from = i == 0 ? 0 : ends[i - 1];
    return {lits.data() + from, ends[i] - from};
  }
  void end_clause() { ends.push_back(static_cast<std::uint32_t>(lits.size())); }
  void clear() {
    lits.clear();
    ends.clear();
  }
  // Appends to `out` the clause x ∪ y for every x of a and y of b.
  static void cross(const Cnf& a, const Cnf& b, Cnf& out);
};

// Pieces compiled by an earlier build, offered to a PieceCompiler before it
// compiles (enumeration::PieceReuse, enumerate_piece_cache.hpp): find()
// fills `out` with what compiling `residual` would give, or returns false.
class PieceSource {
 public:
  virtual ~PieceSource() = default;
  virtual bool find(FormulaId residual, Pieces& out) = 0;
};

// Compiles residual formulas (over slots, in `store`) to Pieces, memoised by id.
class PieceCompiler {
 public:
  PieceCompiler(FormulaStore& store, std::size_t num_slots);
  ~PieceCompiler();
  PieceCompiler(const PieceCompiler&) = delete;
  PieceCompiler& operator=(const PieceCompiler&) = delete;
  // The memo's hit inline: most calls are one (example_outermost: 22,880
  // calls, 213 compiles), and the compiling function's entry saved and
  // restored registers for each.
  const Pieces& pieces(FormulaId residual) {
    if (residual < index_.size() && index_[residual] >= 0) return *pieces_[static_cast<std::size_t>(index_[residual])];
    return compile_pieces(residual);
  }
  // pieces() asks `source` first (null: compiles everything).
  void set_source(PieceSource* source) { source_ = source; }
  // For the next build's PieceSource: per residual id, the entry of its
  // pieces (-1: none), and the pieces, copied out of the compiler's arena
  // (the compiler goes before the next build); `reusable[e]` says
  // whether compiling entry e left the store as it was and needed no
  // general program (only such pieces can stand for a compile elsewhere).
  // The compiler is empty afterwards.
  void take_pieces(std::vector<std::int32_t>& index, std::vector<Pieces>& pieces, std::vector<bool>& reusable);
  const Program& general(std::uint32_t i) const { return generals_[i]; }
  // The slots general(i) reads, W words: a search's loads and its bundle's
  // decision masks took them from the program's code each time
  // (water_reservoir's level programs are hundreds of instructions).
  const Word* general_slots(std::uint32_t i) const { return general_slots_.data() + std::size_t{i} * words_; }
  // Appends the clause masks of pieces `p` that pieces() compiled (masks_by_parts).
  void append_clause_masks(const Pieces& p, std::vector<std::pair<Word, Word>>& out) const;
  // Makes p's binary and clauses lists if pieces() left them to its mask
  // parts (Pieces::lists_by_parts): `p` must be pieces() of this compiler.
  void fill_lists(const Pieces& p) const;
  // Sets in `out` the slots that `p` mentions.
  void mention(const Pieces& p, Word* out) const;
  // The same, generals aside: for pieces() of this compiler read from what
  // it kept, once per pieces (a bundle's searches and masks take them per
  // list of residuals, and water_reservoir's adder CNF, 600 literals, was
  // walked for them each time), for others walked.
  void mentioned_slots(const Pieces& p, Word* out) const {
    if (p.slots_at == Pieces::kNoSlots) return walk_slots(p, out);
    const Word* kept = slots_.data() + p.slots_at;
    for (std::size_t w = 0; w < words_; ++w) out[w] |= kept[w];
  }
  std::size_t words() const { return words_; }
  // Tests only: the conjunct memo answers with the entry after the right
  // one (tests/solver/conjunct_memo_test.cpp must then see other pieces).
  void set_memo_mutation(bool on) { memo_mutation_ = on; }
  // Tests only: fill_lists() makes a flat clause's literals all positive
  // (tests/solver/move_search_test.cpp must then see other lists).
  void set_lists_mutation(bool on) { lists_mutation_ = on; }

 private:
  const Pieces& compile_pieces(FormulaId residual);  // pieces() past its memo
  void walk_slots(const Pieces& p, Word* out) const;  // mentioned_slots() of pieces it did not keep
  bool to_cnf(FormulaId f, bool negated, Cnf& out, std::size_t limit);
  // The number of clauses to_cnf(f, negated) makes, or limit + 1 if more.
  std::size_t cnf_size(FormulaId f, bool negated, std::size_t limit) const;
  std::size_t cnf_size_rec(FormulaId f, bool negated, std::size_t limit) const;
  std::size_t cnf_size_node(FormulaId f, bool negated, std::size_t limit) const;
  bool to_dnf(FormulaId f, std::pmr::vector<Word>& cubes);
  std::size_t literal_count(FormulaId f) const;  // occurrences, capped
  mutable std::vector<FormulaId> literal_todo_;   // its walk, kept: a vector per call was a malloc and free each
  Word truth_table(FormulaId f, const std::vector<VarId>& support);
  void add_clause(Pieces& p, std::span<const std::uint32_t> clause, Word* mentioned);
  bool normalise_clause(std::span<const std::uint32_t> clause);
  void insert_unit(Pieces& p, std::uint32_t lit);
  // What one conjunct (past the literal and literal-clause cases) adds to
  // its residual's pieces: normalised clauses, or one cube list, or one
  // general program; `touched`: compiling it called a store method that may
  // add a node. The clauses are kept as Pieces hold them (unit
  // literals, binary pairs, longer clauses in their order), with the slots
  // they and the cubes mention: a residual is assembled from its
  // conjuncts' entries by ors and appends (water_reservoir: 2,402 replays,
  // each clause inserted and each slot marked again, were 15 % of its build).
  // Its lists in the compiler's arena, at their sizes (file_clauses()
  // counts first: example_outermost's 177 conjuncts grew them one clause at
  // a time, 1,242 mallocs and 940 frees).
  struct ConjunctPieces {
    explicit ConjunctPieces(std::pmr::memory_resource* arena)
        : units(arena), binary(arena), long_clauses(arena), slots(arena), binary_masks(arena), long_masks(arena),
          dnf(arena) {}
    bool empty_clause = false;
    std::pmr::vector<std::uint32_t> units;  // literal codes
    std::pmr::vector<std::pair<std::uint32_t, std::uint32_t>> binary;
    std::pmr::vector<std::uint32_t> long_clauses;  // [length, literals…]*, length >= 3
    std::pmr::vector<Word> slots;                  // W words
    // With one-word valuations, the clauses' masks (Pieces::clause_masks).
    std::pmr::vector<std::pair<Word, Word>> binary_masks, long_masks;
    std::pmr::vector<Word> dnf;
    bool has_dnf = false;
    std::int32_t general = -1;
    bool touched = false;
    std::uint32_t entry = 0;        // its place in conjuncts_
    bool has_clause_masks = false;  // binary_masks or long_masks not empty
  };
  // The memo's hit inline (water_reservoir: 2,402 calls, 44 compiles).
  const ConjunctPieces& conjunct(FormulaId f) {
    if (f < conjunct_index_.size() && conjunct_index_[f] >= 0 && !memo_mutation_)
      return conjuncts_[static_cast<std::size_t>(conjunct_index_[f])];
    return conjunct_entry(f);
  }
  const ConjunctPieces& conjunct_entry(FormulaId f);  // conjunct() past its memo, or with the test's mutation
  void compile_conjunct(FormulaId f, ConjunctPieces& e);
  void file_clauses(ConjunctPieces& e);
  std::vector<std::uint32_t> conjunct_clauses_;  // compile_conjunct()'s clauses, [length, literals…]*, for file_clauses()
  // pieces()' mask parts as it files them (one-word valuations, see Pieces::mask_parts).
  std::vector<std::uint32_t> mask_parts_;
  std::vector<std::pair<Word, Word>> flat_masks_;
  // pieces()' clauses of two or more literals, cube lists and programs as it
  // files them: per part, a conjunct's entry (code entry·2) or a clause of
  // literals (code i·2 + 1: flat_clauses_[i] its length, its literals after),
  // and what they add to each list.
  std::vector<std::uint32_t> parts_;
  std::vector<std::uint32_t> flat_clauses_;
  std::size_t binary_count_ = 0, long_words_ = 0, dnf_count_ = 0, general_count_ = 0;
  void append_parts(Pieces& p);
  std::vector<FormulaId> todo_;  // pieces()' conjuncts to file
  void add_conjunct(Pieces& p, const ConjunctPieces& e, Word* mentioned);

  FormulaStore& store_;
  std::size_t words_;  // words per slot bit set
  std::vector<std::int32_t> index_;  // residual id → entry in pieces_, -1 = not compiled
  std::pmr::monotonic_buffer_resource arena_{std::size_t{16} << 10};  // pieces_' lists; outlives them
  // The pieces themselves in the arena too: they never move (a vector of
  // them moved them all as it grew), and the memo's hit is one load
  // (a Pieces is not a power of two bytes: its index was multiplied).
  std::vector<Pieces*> pieces_;
  const Pieces& file(FormulaId residual, Pieces& p, bool reusable);  // compile_pieces()' last step
  std::vector<Word> slots_;  // each entry's mentioned slots, W words at its slots_at
  void keep_slots(Pieces& p);
  void keep_slots(Pieces& p, const Word* mentioned);
  std::vector<Word> mentioned_scratch_;  // pieces()' slots, gathered as it goes
  PieceSource* source_ = nullptr;
  std::vector<bool> reusable_;  // per entry, see take_pieces()
  bool store_touched_ = false;  // a store method that may add a node was called during this compile
  std::vector<Program> generals_;
  std::vector<Word> general_slots_;  // per general program, W words
  std::vector<std::int32_t> conjunct_index_;  // conjunct id → entry in conjuncts_, -1 = not compiled
  std::vector<ConjunctPieces> conjuncts_;
  bool memo_mutation_ = false;
  bool lists_mutation_ = false;
  Cnf cnf_scratch_;                          // pieces()' CNF of one conjunct
  std::deque<Cnf> cnf_pool_;  // to_cnf()'s clause sets (a deque: a set stays put while deeper calls add more)
  std::size_t cnf_pool_used_ = 0;
  class ScratchCnfs {
   public:
    ScratchCnfs(PieceCompiler& c, std::size_t count);
    ~ScratchCnfs() { compiler_.cnf_pool_used_ = first_; }
    ScratchCnfs(const ScratchCnfs&) = delete;
    ScratchCnfs& operator=(const ScratchCnfs&) = delete;
    Cnf& operator[](std::size_t i) const { return compiler_.cnf_pool_[first_ + i]; }

   private:
    PieceCompiler& compiler_;
    std::size_t first_;
  };
  std::vector<std::uint32_t> clause_scratch_;  // add_clause()'s sorted copy
  // cnf_size()'s memo: per (node, polarity), the call (epoch) it was counted in and its count.
  mutable std::vector<std::uint32_t> cnf_size_stamp_;
  mutable std::vector<std::size_t> cnf_size_value_;
  mutable std::uint32_t cnf_size_epoch_ = 0;
  // truth_table()'s per-node lanes, stamped like cnf_size()'s memo.
  std::vector<std::uint32_t> table_stamp_;
  std::vector<Word> table_value_;
  std::uint32_t table_epoch_ = 0;
  std::vector<std::pair<FormulaId, bool>> table_stack_;
  std::vector<std::uint32_t> truth_clause_;
};

// enumerate()'s callback: a callable's address and a function that calls
// it. std::function copied its callers' lambdas (three references and up:
// a heap allocation per search) and called them through two indirections.
// The callable must outlive the call it is passed to.
class SolutionSink {
 public:
  template <class F, class = std::enable_if_t<!std::is_same_v<std::remove_cvref_t<F>, SolutionSink>>>
  SolutionSink(F&& f)  // implicit: a lambda passes as it is
      : callable_(const_cast<void*>(static_cast<const void*>(std::addressof(f)))),
        call_([](void* c, const Word* v) -> bool { return (*static_cast<std::remove_reference_t<F>*>(c))(v); }) {}
  bool operator()(const Word* v) const { return call_(callable_, v); }

 private:
  void* callable_;
  bool (*call_)(void*, const Word*);
};

// A conjunction of pieces to enumerate the solutions of. Static pieces (those
// that do not depend on the current state) are added once with
// add_static(); per-bundle pieces with add_dynamic() after reset_dynamic().
class MoveSearch {
 public:
  MoveSearch(PieceCompiler& compiler, std::size_t num_slots);
  ~MoveSearch();

  void add_static(const Pieces& p);
  void reset_dynamic();
  void add_dynamic(const Pieces& p);
  void set_decision_slots(std::span<const std::uint32_t> slots);
  void set_decision_mask(const Word* mask);
  // Slots that some static or dynamic piece mentions.
  void constrained_slots(Word* out) const;
  // Slots that some static piece mentions: constrained_slots() after
  // add_dynamic(p…) is this plus PieceCompiler::mention(p) for each p.
  void static_slots(Word* out) const;

  // Enumerates every assignment of the decision slots that, together with the
  // fixed slot values (`fixed_mask` / `fixed_value`, e.g. x' for the system's
  // search), satisfies every piece. Calls on_solution(values) with all slots
  // (undecided non-decision slots are 0). Returns false if a callback asked to
  // stop by returning false.
  bool enumerate(const Word* fixed_mask, const Word* fixed_value, SolutionSink on_solution);

  std::uint64_t search_nodes() const { return nodes_; }

  // Tests only: Joint searches cube lists together even where the product
  // applies (enumerate_product()); ReversedMutation nests the product's
  // lists last first (tests/solver/move_search_test.cpp must then see
  // another order).
  enum class ProductMode { Product, Joint, ReversedMutation };
  void set_product_mode(ProductMode mode) {
    product_mode_ = mode;
    product_applies_ = -1;
  }
  // Tests only: a node hands its children its open clause masks but the
  // last one (tests/solver/move_search_test.cpp must then see other
  // solutions).
  void set_open_masks_mutation(bool on) { open_masks_mutation_ = on; }
  // Tests only: the per-bundle clauses loaded as literals leave out those
  // of compiled (ordered) pieces (tests/solver/move_search_test.cpp must
  // then see other solutions where ordered and unordered pieces meet).
  void set_lazy_clauses_mutation(bool on) { lazy_clauses_mutation_ = on; }

 private:
  struct Dnf {
    std::size_t offset;  // static ones: into static_dnf_words_
    const Word* at;      // its cubes: static ones in static_dnf_words_, the others in their Pieces
    std::size_t cubes;
    mutable std::size_t watch = 0;  // a cube that was satisfied last time: checked first
  };
  enum class DnfStatus { Conflict, Satisfied, Open, Forced };
  DnfStatus dnf_status(const Dnf& d, const Word* assigned, const Word* value, std::size_t& alive_cube) const;
  template <bool kOneWord>
  DnfStatus dnf_status_in(const Dnf& d, const Word* assigned, const Word* value, std::size_t& alive_cube) const;
  // With mask_runs_, the one-word clause masks a search node at `depth`
  // may still find open: open_runs_[depth - 1] up to open_runs_[depth],
  // its parent's open ones (at the root, the static and the dynamic
  // lists). A clause satisfied at a node is satisfied below it, so
  // propagate() passes over these alone, in the lists' order, and leaves
  // the ones its last pass found open from open_runs_[depth] up to
  // open_runs_[depth + 1] (in place on a second pass): its children's
  // (example_outermost passed 6.6 clauses a pass, 9 in 10 of them
  // satisfied; water_reservoir's adder CNF 63).
  using Mask = std::pair<Word, Word>;
  bool propagate(Word* assigned, Word* value, std::vector<std::uint32_t>& queue, std::size_t depth) const;
  bool dnf_pass_one_word(Word* assigned, Word* value, std::vector<std::uint32_t>& queue, bool& forced) const;
  bool assign(Word* assigned, Word* value, std::uint32_t lit, std::vector<std::uint32_t>& queue) const;
  void assign_unassigned(Word* assigned, Word* value, std::size_t w, Word m, int sign,
                         std::vector<std::uint32_t>& queue) const;
  bool search(Word* assigned, Word* value, std::size_t depth);
  bool emit(const Word* assigned, const Word* value);

  // Cube lists alone over disjoint slots, one-word valuations: search()
  // branches on the first open list until it is satisfied, then on the
  // next, so below each leaf of the first list's search it repeats the
  // rest's. enumerate_product() searches each list once per watched cube
  // it starts from (the only state a repeat carries over) and emits the
  // product of the leaves: the same solutions in the same order, the same
  // node count and watches (example_outermost's environment: an x' list and
  // a y' list, the y' search repeated under each x' cube).
  bool product_applies() const;
  int product_applies_ = -1;  // product_applies() of the pieces loaded, -1: not yet asked
  bool enumerate_product(Word* assigned, Word* value);
  bool product(std::size_t j, Word assigned, Word value);
  void list_search(const Dnf& d, const Word* cubes, Word assigned, Word value, std::uint64_t& nodes);
  struct ProductLeaf {
    Word assigned, value;
    std::size_t watch;    // the list's watched cube there
    std::uint64_t nodes;  // the run's nodes up to this leaf, itself included
  };
  struct ProductRun {
    std::size_t list, start_watch, final_watch;
    std::uint32_t first, end;  // its leaves in product_leaves_
    std::uint64_t nodes;
  };
  std::vector<std::pair<const Dnf*, const Word*>> product_lists_;  // search() order, with their cube words
  std::vector<ProductLeaf> product_leaves_;
  std::vector<ProductRun> product_runs_;
  Word product_root_assigned_ = 0, product_root_value_ = 0;
  ProductMode product_mode_ = ProductMode::Product;

  PieceCompiler& compiler_;
  std::size_t slots_, words_;
  // Static implications: literal → forced positive / negative slot masks.
  std::vector<Word> imp_pos_, imp_neg_;  // (2*slots) × W
  std::vector<Word> has_imp_;            // per literal code: bit set when it has implications
  std::vector<Word> imp_vars_;           // slots that occur in an implication
  std::vector<Word> imp_from_pos_, imp_from_neg_;  // slots whose literal (true / false) implies something
  std::vector<Word> static_unit_pos_, static_unit_neg_;
  std::vector<std::uint32_t> static_clauses_;  // [length, literals…]*
  std::vector<std::uint32_t> static_generals_;
  std::vector<Dnf> static_dnfs_;
  std::vector<Word> static_dnf_words_;
  bool static_unsat_ = false;
  // Dynamic part: with one-word valuations the pieces loaded (they
  // outlive their load), and their clauses as literals once
  // load_dynamic_clauses() made them (clauses whose literals need not
  // increase; otherwise propagate() reads their masks alone, and
  // example_outermost copied 5,000 pieces' clauses for nothing); wider
  // valuations append the clauses at each add_dynamic().
  std::vector<Word> unit_pos_, unit_neg_;
  std::vector<const Pieces*> dynamic_pieces_;
  std::vector<std::uint32_t> clauses_;
  bool clauses_loaded_ = false;
  bool lazy_clauses_mutation_ = false;
  void load_dynamic_clauses();
  // With one-word valuations, the clauses (static ones; the dynamic binary
  // and longer ones) also as (positive, negative) slot masks (made from the
  // clauses at a pieces' first load, copied from Pieces::clause_masks at
  // later ones), for propagate(): water_reservoir's adder CNF is
  // hundreds of literals. A clause's last unassigned literal is then its
  // highest unassigned slot, so a list with a clause whose literals do not
  // increase is passed literal by literal.
  std::vector<std::pair<Word, Word>> static_clause_masks_, clause_masks_;
  bool static_masks_ordered_ = true, masks_ordered_ = true;
  // Whether propagate() keeps runs of open clauses (set with
  // product_applies_, once per load): with a few clauses, a pass over them
  // all costs less than keeping the open ones (evasion's 25,000 searches
  // are one node each).
  bool mask_runs_ = false;
  static constexpr std::size_t kMaskRunsFrom = 4;
  // The runs, one per depth on the way down (open_runs_[d] is where depth
  // d's begins), with room for the deepest (made once per load), so they
  // never move during a search.
  std::unique_ptr<Mask[]> open_masks_;
  std::size_t open_masks_room_ = 0;
  std::unique_ptr<Mask*[]> open_runs_;
  bool open_masks_mutation_ = false;
  std::vector<std::uint32_t> generals_;
  std::vector<Dnf> dnfs_;
  std::vector<Word> general_support_;  // union of slots the generals read
  std::vector<Word> static_general_support_;  // the same for the static ones
  std::vector<Word> static_slots_, dynamic_slots_;  // slots the pieces mention
  bool dynamic_unsat_ = false;

  std::vector<Word> decision_;
  std::vector<Word> stack_;  // per-depth copies of assigned/value
  std::vector<std::uint32_t> queue_;
  // propagate()'s last clause pass: the first shortest open clause's open
  // literal and its number of unassigned literals (UINT32_MAX / INT32_MAX: none).
  mutable std::uint32_t branch_literal_ = UINT32_MAX;
  mutable int branch_open_ = INT32_MAX;
  // Its last pass over the cube lists and the general programs: the first
  // open list's branching literal (UINT32_MAX: none), and whether a program
  // is unknown.
  mutable std::uint32_t dnf_branch_ = UINT32_MAX;
  mutable bool open_general_ = false;
  const SolutionSink* on_solution_ = nullptr;
  std::vector<Word> scratch_, free_;  // emit()'s solution and free decision slots
  std::uint64_t nodes_ = 0;
};

}  // namespace gr1x::detail
