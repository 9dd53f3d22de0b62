// Engine `graphblas`: the GR(1) fixpoint of fixpoint.hpp (same driver, same
// plan) with cpre and the attractors written as masked matrix–vector
// products in SuiteSparse:GraphBLAS (Debian's libgraphblas-dev, 7.4, OpenMP).
//
// The game's levels are three Boolean matrices, built once from its CSR
// arrays and held by column, so that a product with a sparse frontier is a
// saxpy over the frontier's columns (push):
//   E  choices × states   E(c, t) when choice c has an edge to t; by column
//                         this is the predecessor index (pred_begin/pred_choices)
//   B  bundles × choices  B(b, c) when c is a choice of b (one entry a column)
//   S  states × bundles   S(s, b) when s is in bundle b (bundle_states)
//   P  bundles × states   Sᵀ: state → its bundle (state_bundle)
//   C  choices × bundles  Bᵀ: bundle → its choices (bundle_choices)
// plus, per goal that labels edges, the same E restricted to the edges on
// which a system goal holds (E_j) or an environment goal fails (V_i).
// GraphBLAS 7.4 indexes with 64-bit GrB_Index, and the game's arrays are
// 32-bit, so each array is widened once into a malloc'd buffer that is then
// *packed* (GxB_Matrix_pack_CSC): GraphBLAS takes the buffer over without a
// second copy. (32-bit indices, which would let the game's arrays be packed
// as they are, arrived in GraphBLAS 10.)
//
// Sets are Boolean vectors: long-lived ones (Y, the good choices, X, the
// bundles still in X) are full vectors used as valued masks and updated by
// masked scalar assignment; frontiers are sparse vectors, the outputs of
// products under (mostly complemented) masks with replace, so that each
// round reads only the columns of its frontier and keeps only the open part
// (the level steps apply their mask after the product: level_product()):
//   attractor  fy<¬Y>     = S ⊕.⊗ newly good bundles         (ANY_PAIR)
//              fc<¬good>  = E ⊕.⊗ fy   (a choice is good when some
//                                        successor is in the target or Y)
//              pending   -= B +.⊗ fc   (PLUS_PAIR: good choices per bundle;
//                                       a bundle is good at 0 = all good)
//   νX_i       open bundles<pending ≠ 0> = P ⊕.⊗ X, open choices<¬good> =
//              C ⊕.⊗ open bundles,
//              live<open> = V_i +.⊗ X  (successors in X through ¬Je_i edges)
//              a choice at 0 makes its bundle dead (B ⊕.⊗ dead), whose
//              states leave X (S ⊕.⊗ dead bundles), which lowers live by
//              V_i +.⊗ (states gone).
// The products are GrB_mxv with the default GxB_AxB_METHOD: GraphBLAS picks
// the saxpy variant (Gustavson, hash or bitmap) per call from the frontier's
// size; set GR1X_GRAPHBLAS_BURBLE=1 to have it print what it picked.
//
// Threads: GraphBLAS's own OpenMP pool, capped with GxB_NTHREADS at
// resolve_threads(options.threads); the TBB arena that Engine::solve opens
// stays idle meanwhile, so the two do not oversubscribe the machine.
//
// Stats: edge_visits counts the entries of E (or E_j, V_i) in the columns of
// each product's input vector, which is what a saxpy reads; the products
// with B, S, P and C (one entry per choice or state) are not edges.

// GraphBLAS.h 7.4 declares its C functions without extern "C" of its own.
extern "C" {
#include <GraphBLAS.h>
}

#include <algorithm>
#include <cstdlib>
#include <deque>
#include <cstring>
#include <mutex>
#include <new>
#include <string>

#include "engine_plugin.hpp"
#include "fixpoint.hpp"

namespace gr1x {
namespace {

using namespace fixpoint;

void check(GrB_Info info, const char* what) {
  if (info == GrB_SUCCESS || info == GrB_NO_VALUE) return;
  if (info == GrB_OUT_OF_MEMORY)
    throw Error(ErrorKind::Resource, std::string("graphblas engine: out of memory in ") + what);
  throw Error(ErrorKind::Internal, std::string("graphblas engine: ") + what + " failed (GrB_Info " +
                                       std::to_string(static_cast<int>(info)) + ")");
}
#define GRB_CHECK(call) check((call), #call)

// GrB_init once per process (GraphBLAS allows one init); finalized at exit so
// that its global workspace is returned (leak checkers see it freed).
void init_graphblas() {
  static std::once_flag once;
  std::call_once(once, [] {
    GRB_CHECK(GrB_init(GrB_NONBLOCKING));
    std::atexit([] { GrB_finalize(); });
    if (const char* b = std::getenv("GR1X_GRAPHBLAS_BURBLE"); b && *b && std::strcmp(b, "0") != 0)
      GRB_CHECK(GxB_Global_Option_set(GxB_BURBLE, true));
  });
}

// A malloc'd array for GraphBLAS to take over (it frees what it is packed
// with through its own free(), the C library's by default).
template <class T>
T* gb_alloc(std::size_t n) {
  void* p = std::malloc(std::max<std::size_t>(n, 1) * sizeof(T));
  if (!p) throw Error(ErrorKind::Resource, "graphblas engine: out of memory building the matrices");
  return static_cast<T*>(p);
}

// RAII for GrB_Vector / GrB_Matrix.
class Vector {
 public:
  Vector(GrB_Type type, std::size_t n) : n_(n) { GRB_CHECK(GrB_Vector_new(&v_, type, n)); }
  ~Vector() { GrB_Vector_free(&v_); }
  Vector(const Vector&) = delete;
  Vector& operator=(const Vector&) = delete;
  operator GrB_Vector() const { return v_; }
  std::size_t size() const { return n_; }
  GrB_Index nvals() const {
    GrB_Index n = 0;
    GRB_CHECK(GrB_Vector_nvals(&n, v_));
    return n;
  }
  // The indices of the entries, in increasing order.
  void indices(std::vector<GrB_Index>& out) const {
    GrB_Index n = nvals();
    out.resize(n);
    if (n) GRB_CHECK(GrB_Vector_extractTuples_BOOL(out.data(), nullptr, &n, v_));
    out.resize(n);
  }
  // Every entry present, all equal to `value` (a full, iso vector).
  void fill_bool(bool value) { GRB_CHECK(GrB_Vector_assign_BOOL(v_, nullptr, nullptr, value, GrB_ALL, n_, nullptr)); }
  void fill_uint32(std::uint32_t value) {
    GRB_CHECK(GrB_Vector_assign_UINT32(v_, nullptr, nullptr, value, GrB_ALL, n_, nullptr));
  }
  // Entries at the `indices`, sorted (sparse, iso true). Packed, not copied.
  void pack_set(const std::vector<GrB_Index>& indices) {
    GrB_Index* idx = gb_alloc<GrB_Index>(indices.size());
    if (!indices.empty()) std::memcpy(idx, indices.data(), indices.size() * sizeof(GrB_Index));
    bool* one = gb_alloc<bool>(1);
    *one = true;
    GRB_CHECK(GxB_Vector_pack_CSC(v_, &idx, reinterpret_cast<void**>(&one), std::max<std::size_t>(indices.size(), 1) * sizeof(GrB_Index),
                           sizeof(bool), true, indices.size(), false, nullptr));
  }
  void pack_set(const Bitset& bits) {
    std::vector<GrB_Index> idx;
    idx.reserve(bits.count());
    bits.for_each([&](std::size_t i) { idx.push_back(i); });
    pack_set(idx);
  }
  // Keep the vector sparse: GraphBLAS would otherwise switch a large
  // frontier to a bitmap, and every later call on it (select, eWiseMult,
  // the next product) would then cost the vector's length, per level.
  void keep_sparse() { GRB_CHECK(GxB_Vector_Option_set(v_, GxB_SPARSITY_CONTROL, GxB_SPARSE)); }
  // Set masked entries (structural mask) to value.
  void set_where(GrB_Vector mask, bool value) {
    GRB_CHECK(GrB_Vector_assign_BOOL(v_, mask, nullptr, value, GrB_ALL, n_, GrB_DESC_S));
  }

 private:
  GrB_Vector v_ = nullptr;
  std::size_t n_;
};

class Matrix {
 public:
  Matrix() = default;
  ~Matrix() { GrB_Matrix_free(&m_); }
  Matrix(const Matrix&) = delete;
  Matrix& operator=(const Matrix&) = delete;
  Matrix(Matrix&& o) noexcept : m_(o.m_) { o.m_ = nullptr; }
  Matrix& operator=(Matrix&& o) noexcept {
    std::swap(m_, o.m_);
    return *this;
  }
  operator GrB_Matrix() const { return m_; }
  // A Boolean iso matrix held by column, taking over the arrays (CSC).
  static Matrix pack_csc(std::size_t rows, std::size_t cols, GrB_Index* col_begin, GrB_Index* row_ids,
                         bool jumbled) {
    Matrix a;
    GRB_CHECK(GrB_Matrix_new(&a.m_, GrB_BOOL, rows, cols));
    GRB_CHECK(GxB_Matrix_Option_set(a.m_, GxB_FORMAT, GxB_BY_COL));
    const GrB_Index nnz = col_begin[cols];
    bool* one = gb_alloc<bool>(1);
    *one = true;
    GRB_CHECK(GxB_Matrix_pack_CSC(a.m_, &col_begin, &row_ids, reinterpret_cast<void**>(&one), (cols + 1) * sizeof(GrB_Index),
                           std::max<GrB_Index>(nnz, 1) * sizeof(GrB_Index), sizeof(bool), true, jumbled, nullptr));
    return a;
  }

 private:
  GrB_Matrix m_ = nullptr;
};

// E, or E restricted to the edges `keep` accepts (by edge id), by column from
// the predecessor index. col_begin gets the column pointers for counting.
template <class Keep>
Matrix edge_matrix(const GameGraph& g, const std::vector<EdgeId>& pred_edges, Keep&& keep,
                   std::vector<std::uint64_t>* col_begin) {
  const std::size_t ns = g.num_states();
  GrB_Index* ap = gb_alloc<GrB_Index>(ns + 1);
  std::size_t nnz = 0;
  for (std::size_t t = 0; t < ns; ++t)
    for (std::uint32_t k = g.pred_begin[t]; k < g.pred_begin[t + 1]; ++k) nnz += keep(pred_edges[k]);
  GrB_Index* ai = gb_alloc<GrB_Index>(nnz);
  std::size_t at = 0;
  for (std::size_t t = 0; t < ns; ++t) {
    ap[t] = at;
    for (std::uint32_t k = g.pred_begin[t]; k < g.pred_begin[t + 1]; ++k)
      if (keep(pred_edges[k])) ai[at++] = g.pred_choices[k];
  }
  ap[ns] = at;
  if (col_begin) col_begin->assign(ap, ap + ns + 1);
  return Matrix::pack_csc(g.num_choices(), ns, ap, ai, true);
}

class GraphBlasKernel {
 public:
  ~GraphBlasKernel() {
    GrB_Descriptor_free(&level_r_);
    GrB_Descriptor_free(&level_rc_);
    GrB_Descriptor_free(&product_);
  }
  GraphBlasKernel(const GraphBlasKernel&) = delete;
  GraphBlasKernel& operator=(const GraphBlasKernel&) = delete;
  GraphBlasKernel(const GameGraph& game, SolveStats& stats)
      : g_(game),
        stats_(stats),
        ns_(game.num_states()),
        nb_(game.num_bundles()),
        nc_(game.num_choices()),
        reached_(ns_),
        y_(GrB_BOOL, ns_),
        good_(GrB_BOOL, nc_),
        pending_(GrB_UINT32, nb_),
        degree_(GrB_UINT32, nb_),
        x_(GrB_BOOL, ns_),
        in_(GrB_BOOL, nb_),
        live_(GrB_UINT32, nc_),
        fy_(GrB_BOOL, ns_),
        fc_(GrB_BOOL, nc_),
        fb_(GrB_BOOL, nb_),
        delta_(GrB_UINT32, nb_),
        tmp_b_(GrB_UINT32, nb_),
        xs_(GrB_BOOL, ns_),
        xall_(GrB_BOOL, ns_),
        open_b_(GrB_BOOL, nb_),
        open_c_(GrB_BOOL, nc_),
        live_c_(GrB_UINT32, nc_),
        dead_(GrB_BOOL, nc_),
        dec_(GrB_UINT32, nc_),
        tmp_c_(GrB_UINT32, nc_),
        scratch_s_(GrB_BOOL, ns_),
        scratch_b_(GrB_BOOL, nb_),
        scratch_c_(GrB_BOOL, nc_) {
    GRB_CHECK(GrB_Descriptor_new(&level_r_));
    GRB_CHECK(GrB_Descriptor_set(level_r_, GrB_OUTP, GrB_REPLACE));
    GRB_CHECK(GrB_Descriptor_new(&level_rc_));
    GRB_CHECK(GrB_Descriptor_set(level_rc_, GrB_OUTP, GrB_REPLACE));
    GRB_CHECK(GrB_Descriptor_set(level_rc_, GrB_MASK, GrB_COMP));
    GRB_CHECK(GrB_Descriptor_new(&product_));
    if (const char* m = std::getenv("GR1X_GRAPHBLAS_PRODUCT_METHOD"); m && std::strcmp(m, "hash") == 0)
      GRB_CHECK(GrB_Descriptor_set(product_, GxB_AxB_METHOD, GxB_AxB_HASH));
    if (const char* m = std::getenv("GR1X_GRAPHBLAS_MASKED_MXV")) masked_mxv_ = *m && std::strcmp(m, "0") != 0;
    for (Vector* v : {&fy_, &fc_, &fb_, &delta_, &tmp_b_, &xs_, &xall_, &open_b_, &open_c_, &live_c_, &dead_, &dec_,
                      &tmp_c_, &scratch_s_, &scratch_b_, &scratch_c_})
      v->keep_sparse();
    // E by column is the predecessor index.
    {
      GrB_Index* ap = gb_alloc<GrB_Index>(ns_ + 1);
      GrB_Index* ai = gb_alloc<GrB_Index>(g_.num_edges());
      for (std::size_t t = 0; t <= ns_; ++t) ap[t] = g_.pred_begin[t];
      for (std::size_t k = 0; k < g_.num_edges(); ++k) ai[k] = g_.pred_choices[k];
      e_ = Matrix::pack_csc(nc_, ns_, ap, ai, true);
    }
    // B: column c holds its bundle.
    {
      GrB_Index* ap = gb_alloc<GrB_Index>(nc_ + 1);
      GrB_Index* ai = gb_alloc<GrB_Index>(nc_);
      for (std::size_t c = 0; c <= nc_; ++c) ap[c] = c;
      for (std::size_t c = 0; c < nc_; ++c) ai[c] = g_.choice_bundle[c];
      b_ = Matrix::pack_csc(nb_, nc_, ap, ai, false);
    }
    // S: column b holds the bundle's states.
    {
      GrB_Index* ap = gb_alloc<GrB_Index>(nb_ + 1);
      GrB_Index* ai = gb_alloc<GrB_Index>(ns_);
      for (std::size_t b = 0; b <= nb_; ++b) ap[b] = g_.bundle_states[b];
      for (std::size_t k = 0; k < ns_; ++k) ai[k] = g_.bundle_state_ids[k];
      s_ = Matrix::pack_csc(ns_, nb_, ap, ai, true);
    }
    // P: column s holds its bundle (state → bundle), and C = Bᵀ: column b
    // holds the bundle's choices. With them the νX round's start is two
    // saxpys from X as well (a vxm with S or B would be a dot over every
    // column, or an explicit transpose, which is what GraphBLAS picks).
    {
      GrB_Index* ap = gb_alloc<GrB_Index>(ns_ + 1);
      GrB_Index* ai = gb_alloc<GrB_Index>(ns_);
      for (std::size_t s = 0; s <= ns_; ++s) ap[s] = s;
      for (std::size_t s = 0; s < ns_; ++s) ai[s] = g_.state_bundle[s];
      p_ = Matrix::pack_csc(nb_, ns_, ap, ai, false);
    }
    {
      GrB_Index* ap = gb_alloc<GrB_Index>(nb_ + 1);
      GrB_Index* ai = gb_alloc<GrB_Index>(nc_);
      for (std::size_t b = 0; b <= nb_; ++b) ap[b] = g_.bundle_choices[b];
      for (std::size_t c = 0; c < nc_; ++c) ai[c] = c;
      bt_ = Matrix::pack_csc(nc_, nb_, ap, ai, false);
    }
    // Choices per bundle, as a full vector.
    {
      std::uint32_t* d = gb_alloc<std::uint32_t>(nb_);
      for (std::size_t b = 0; b < nb_; ++b) d[b] = g_.bundle_choices[b + 1] - g_.bundle_choices[b];
      GRB_CHECK(GxB_Vector_pack_Full(degree_, reinterpret_cast<void**>(&d), std::max<std::size_t>(nb_, 1) * sizeof(std::uint32_t),
                              false, nullptr));
    }
    bool edge_goals = false;
    for (const Goal& goal : g_.env_goals) edge_goals |= goal.kind == Goal::Kind::Edge;
    for (const Goal& goal : g_.sys_goals) edge_goals |= goal.kind == Goal::Kind::Edge;
    if (edge_goals) pred_edges_ = predecessor_edges(g_);
  }

  const Bitset& reached() const { return reached_; }

  void attractor_start(const SysTarget& target) {
    reached_.fill(false);
    y_.fill_bool(false);
    // The choices with an edge into the target.
    if (const Bitset* states = target.states()) {
      Vector t(GrB_BOOL, ns_);
      t.pack_set(*states);
      count_columns(*states);
      GRB_CHECK(GrB_mxv(fc_, nullptr, nullptr, GxB_ANY_PAIR_BOOL, e_, t, nullptr));
    } else {
      const EdgeMatrix& ej = sys_edge_matrix(target.goal());
      Vector z(GrB_BOOL, ns_);
      z.pack_set(target.z());
      target.z().for_each([&](std::size_t t) { stats_.edge_visits += ej.col_begin[t + 1] - ej.col_begin[t]; });
      GRB_CHECK(GrB_mxv(fc_, nullptr, nullptr, GxB_ANY_PAIR_BOOL, ej.matrix, z, nullptr));
    }
    good_.fill_bool(false);
    good_.set_where(fc_, true);
    // pending = degree − good choices; the bundles at 0 (bundles without
    // choices too: the environment is stuck there) are good.
    GRB_CHECK(GrB_Vector_assign(pending_, nullptr, nullptr, degree_, GrB_ALL, nb_, nullptr));
    // Only with some good choice: with none (or no choices at all) GraphBLAS
    // 7.4 returns B +.PAIR (empty) as a full vector of ones, not of zeros.
    if (fc_.nvals() != 0) {
      GRB_CHECK(GrB_mxv(delta_, nullptr, nullptr, GxB_PLUS_PAIR_UINT32, b_, fc_, nullptr));
      GRB_CHECK(GrB_Vector_assign(pending_, nullptr, GrB_MINUS_UINT32, delta_, GrB_ALL, nb_, nullptr));
    }
    GRB_CHECK(GrB_Vector_select_UINT32(fb_, nullptr, nullptr, GrB_VALUEEQ_UINT32, pending_, 0, nullptr));
    close(false);
  }

  void attractor_extend(std::span<const StateId> added) {
    std::vector<GrB_Index> fresh;
    for (StateId s : added)
      if (!reached_.test(s)) fresh.push_back(s);
    std::sort(fresh.begin(), fresh.end());
    fresh.erase(std::unique(fresh.begin(), fresh.end()), fresh.end());
    fy_.pack_set(fresh);
    close(true);
  }

  void nu_x(const Goal& env_goal, const Bitset& candidates, std::vector<StateId>& added) {
    const bool state_goal = env_goal.kind == Goal::Kind::State;
    const EdgeMatrix* vi = state_goal ? nullptr : &env_edge_matrix(env_goal);
    const GrB_Matrix v = state_goal ? static_cast<GrB_Matrix>(e_) : static_cast<GrB_Matrix>(vi->matrix);

    // X = candidates \ Y, on the host (for the result) and as a full mask.
    remaining_ = candidates;
    remaining_.subtract(reached_);
    xall_.pack_set(remaining_);
    x_.fill_bool(false);
    x_.set_where(xall_, true);
    // The states whose ¬Je_i edges count.
    if (state_goal) {
      Bitset counted = remaining_;
      counted.subtract(env_goal.states);
      xs_.pack_set(counted);
      count_columns(counted);
    } else {
      remaining_.for_each([&](std::size_t t) { stats_.edge_visits += vi->col_begin[t + 1] - vi->col_begin[t]; });
    }
    const GrB_Vector xs = state_goal ? static_cast<GrB_Vector>(xs_) : static_cast<GrB_Vector>(xall_);

    // Open bundles: not in Y (pending ≠ 0) and with a state in X. Their
    // choices that are not good are the open choices.
    GRB_CHECK(GrB_mxv(open_b_, pending_, nullptr, GxB_ANY_PAIR_BOOL, p_, xall_, GrB_DESC_R));
    in_.fill_bool(false);
    in_.set_where(open_b_, true);
    GRB_CHECK(GrB_mxv(open_c_, good_, nullptr, GxB_ANY_PAIR_BOOL, bt_, open_b_, GrB_DESC_RC));
    // live = successors in X through ¬Je_i edges, per open choice.
    GRB_CHECK(GrB_mxv(live_c_, open_c_, nullptr, GxB_PLUS_PAIR_UINT32, v, xs, GrB_DESC_RS));
    live_.fill_uint32(0);
    GRB_CHECK(GrB_Vector_assign(live_, nullptr, nullptr, live_c_, GrB_ALL, nc_, nullptr));
    GRB_CHECK(GrB_Vector_apply(dead_, live_c_, nullptr, GrB_IDENTITY_BOOL, open_c_, GrB_DESC_RSC));

    std::vector<GrB_Index> gone, counted;
    Vector gv(GrB_BOOL, ns_);
    while (dead_.nvals() != 0) {
      // Bundles still in X with a dead choice leave, and so do their states.
      level_product(fb_, in_, false, b_, dead_, scratch_b_);
      if (fb_.nvals() == 0) break;
      in_.set_where(fb_, false);
      level_product(fy_, x_, false, s_, fb_, scratch_s_);
      if (fy_.nvals() == 0) break;
      x_.set_where(fy_, false);
      fy_.indices(gone);
      for (GrB_Index s : gone) remaining_.reset(s);
      // Their ¬Je_i edges no longer count.
      GrB_Vector lost = fy_;
      if (state_goal) {
        counted.clear();
        for (GrB_Index s : gone)
          if (!env_goal.states.test(s)) {
            counted.push_back(s);
            stats_.edge_visits += in_degree(g_, static_cast<StateId>(s));
          }
        gv.pack_set(counted);
        lost = gv;
      } else {
        for (GrB_Index s : gone) stats_.edge_visits += vi->col_begin[s + 1] - vi->col_begin[s];
      }
      GRB_CHECK(GrB_mxv(dec_, open_c_, nullptr, GxB_PLUS_PAIR_UINT32, v, lost, GrB_DESC_RS));
      GRB_CHECK(GrB_Vector_assign(live_, nullptr, GrB_MINUS_UINT32, dec_, GrB_ALL, nc_, nullptr));
      GRB_CHECK(GrB_Vector_eWiseMult_BinaryOp(tmp_c_, nullptr, nullptr, GrB_FIRST_UINT32, live_, dec_, nullptr));
      GRB_CHECK(GrB_Vector_select_UINT32(dead_, nullptr, nullptr, GrB_VALUEEQ_UINT32, tmp_c_, 0, nullptr));
    }
    remaining_.for_each([&](std::size_t s) { added.push_back(static_cast<StateId>(s)); });
  }

 private:
  struct EdgeMatrix {
    const Goal* goal = nullptr;
    Matrix matrix;
    std::vector<std::uint64_t> col_begin;
  };

  // Closes Y: from the good bundles in fb_ (or, with from_states, the new
  // states in fy_), alternately the states of newly good bundles and the
  // choices into newly reached states, until nothing new is good.
  void close(bool from_states) {
    std::vector<GrB_Index> entered;
    for (bool first = true;; first = false) {
      if (!(first && from_states)) {
        if (fb_.nvals() == 0) break;
        level_product(fy_, y_, true, s_, fb_, scratch_s_);
      }
      if (fy_.nvals() == 0) break;
      y_.set_where(fy_, true);
      fy_.indices(entered);
      for (GrB_Index s : entered) {
        reached_.set(s);
        stats_.edge_visits += in_degree(g_, static_cast<StateId>(s));
      }
      level_product(fc_, good_, true, e_, fy_, scratch_c_);
      if (fc_.nvals() == 0) break;
      good_.set_where(fc_, true);
      GRB_CHECK(GrB_mxv(delta_, nullptr, nullptr, GxB_PLUS_PAIR_UINT32, b_, fc_, nullptr));
      GRB_CHECK(GrB_Vector_assign(pending_, nullptr, GrB_MINUS_UINT32, delta_, GrB_ALL, nb_, nullptr));
      GRB_CHECK(GrB_Vector_eWiseMult_BinaryOp(tmp_b_, nullptr, nullptr, GrB_FIRST_UINT32, pending_, delta_, nullptr));
      GRB_CHECK(GrB_Vector_select_UINT32(fb_, nullptr, nullptr, GrB_VALUEEQ_UINT32, tmp_b_, 0, nullptr));
    }
  }

  // out<mask or ¬mask, replace> = A ⊕.⊗ u over ANY_PAIR, for the level
  // steps, whose u is a frontier. Written as the product without a mask
  // followed by a masked copy: GrB_mxv with the full valued mask costs a few
  // ms per call whatever the frontier (its saxpy reads the mask's whole
  // length, measured with the burble on the grid N=100 M=6: 80% of the
  // time), while the product alone and the masked copy cost the frontier.
  // GR1X_GRAPHBLAS_MASKED_MXV=1 runs the single masked product instead.
  void level_product(GrB_Vector out, GrB_Vector mask, bool complement, GrB_Matrix a, GrB_Vector u,
                     GrB_Vector scratch) {
    if (masked_mxv_) {
      GRB_CHECK(GrB_mxv(out, mask, nullptr, GxB_ANY_PAIR_BOOL, a, u, complement ? level_rc_ : level_r_));
      return;
    }
    GRB_CHECK(GrB_mxv(scratch, nullptr, nullptr, GxB_ANY_PAIR_BOOL, a, u, product_));
    // scratch .* mask keeps the frontier's pattern, with the mask's values
    // (SECOND) or their negation (true > mask); select keeps the true ones.
    GRB_CHECK(GrB_Vector_eWiseMult_BinaryOp(out, nullptr, nullptr, complement ? GrB_GT_BOOL : GrB_SECOND_BOOL,
                                            scratch, mask, nullptr));
    GRB_CHECK(GrB_Vector_select_BOOL(out, nullptr, nullptr, GrB_VALUEEQ_BOOL, out, true, nullptr));
  }

  void count_columns(const Bitset& states) {
    states.for_each([&](std::size_t t) { stats_.edge_visits += in_degree(g_, static_cast<StateId>(t)); });
  }

  // E_j: the edges on which sys goal j holds; V_i: those on which env goal i
  // fails. Built on first use, kept for the solve.
  const EdgeMatrix& sys_edge_matrix(const Goal& goal) { return edge_matrix_for(goal, true, sys_matrices_); }
  const EdgeMatrix& env_edge_matrix(const Goal& goal) { return edge_matrix_for(goal, false, env_matrices_); }
  const EdgeMatrix& edge_matrix_for(const Goal& goal, bool holds, std::deque<EdgeMatrix>& cache) {
    for (const EdgeMatrix& m : cache)
      if (m.goal == &goal) return m;
    EdgeMatrix m;
    m.goal = &goal;
    m.matrix = edge_matrix(g_, pred_edges_, [&](EdgeId e) { return goal.edges.test(e) == holds; }, &m.col_begin);
    cache.push_back(std::move(m));
    return cache.back();
  }

  const GameGraph& g_;
  SolveStats& stats_;
  // Descriptors of the level products (replace; with ¬mask).
  GrB_Descriptor level_r_ = nullptr, level_rc_ = nullptr, product_ = nullptr;
  bool masked_mxv_ = false;
  const std::size_t ns_, nb_, nc_;
  Bitset reached_, remaining_;
  Matrix e_, b_, s_, p_, bt_;
  std::vector<EdgeId> pred_edges_;
  std::deque<EdgeMatrix> sys_matrices_, env_matrices_;
  // Full vectors: Y, good choices, pending counts, degrees, X, bundles in X,
  // live counts.
  Vector y_, good_, pending_, degree_, x_, in_, live_;
  // Sparse frontiers and temporaries.
  Vector fy_, fc_, fb_, delta_, tmp_b_, xs_, xall_, open_b_, open_c_, live_c_, dead_, dec_, tmp_c_;
  Vector scratch_s_, scratch_b_, scratch_c_;  // level products before their mask
};

class GraphBlasEngine final : public Engine {
 public:
  Solution compute(const GameGraph& game, const SolveOptions& options) override {
    init_graphblas();
    GRB_CHECK(GxB_Global_Option_set(GxB_GLOBAL_NTHREADS, static_cast<int>(resolve_threads(options.threads))));
    Solution out;
    GraphBlasKernel kernel(game, out.stats);
    out.winning = winning_region(game, kernel, out.stats,
                                 detail::ThrottledProgress(options.progress, options.progress_interval));
    return out;
  }
  // One thread (or a small game): GraphBLAS on one OpenMP thread, and no TBB
  // arena, which this engine never uses (its first costs about 1.4 ms).
  Solution solve_on_one_thread(const GameGraph& game, const SolveOptions& options) override {
    return compute(game, options);
  }
};

}  // namespace

}  // namespace gr1x

// The plugin's entry points (engine_plugin.hpp): this file is the shared
// object gr1x_engine_graphblas.so, which the registry dlopens the first time
// the engine is asked for, so that no other process maps GraphBLAS.
extern "C" __attribute__((visibility("default"))) const char* gr1x_engine_plugin_abi() {
  return gr1x::engine_plugin_abi();
}
extern "C" __attribute__((visibility("default"))) gr1x::Engine* gr1x_engine_plugin_make() {
  return new gr1x::GraphBlasEngine();
}
