// gr1x_resolve_bench — the global-vs-local re-solve suite (issue 12).
//
//   build/gr1x_resolve_bench [--quick] [--out DIR] [--threads T] [--repeat R]
//                            [--family NAME]… [--budget SECONDS] [--local-first]
//                            [--lifetime fresh|executor] [--pool] [--small-pages]
//
// For each growth sequence (bench/growth.hpp: mailbot, mailbot_memory and
// patrol and mailbot_pickups on generated buildings, grid delivery), step i's mission is
// re-solved from step i−1's solution through the call the executor makes,
// resolve(previous, next, request, mode), once per mode:
//   global  ResolveMode::Global;
//   local   resolve_mode_from_name("local") — when this build has no such
//           mode the column stays empty and "local: not built" is printed:
//           there is no number to report.
// One row per step to DIR/local_vs_global.csv:
//   family,size,step,change,states,choices,edges,global_seconds,local_seconds,same_w,path
// (states/choices/edges of the global game; same_w: the two W's agree state
// by state, each state of one game looked up by its valuation in the other;
// path: what the local call reports it did). Then the growth exponent of
// time against states, per family and mode, by least squares on log–log
// axes (Eigen), to stdout and DIR/local_vs_global_fits.txt.
//
// Why a driver and not Google Benchmark: a step is one instance of a chain
// (the local re-solve of step i needs step i−1's solution, kept alive), each
// row is a different instance, and the row must also say whether the two
// W's agree. Google Benchmark repeats one fixed function and aggregates; it
// has no place for a per-step chain or for a per-row check.
//
// Timing: the wall time of the resolve() call (enumeration, solving and
// deciding; translation of the grown mission is done before and not
// counted). A step runs in rounds of both modes, in the orders A B B A (A:
// global first, or local first with --local-first), so that each mode runs
// as often first as second: two rounds, or `repeat` (default 3) rounded up
// to even when both modes' first runs take under 0.5 s. Each mode's figure
// is the median of its runs.
//
// Memory: every result a family's runs make (both chains' and the repeats')
// is kept until the family ends, so no timed run finds pages another run
// freed: each faults its new game's memory fresh, as a re-solve does in
// use, where the previous game is kept and the one before it was freed
// long before (a VM reports freed pages to its host about 2 s after they
// are freed; touching memory the host has taken back costs 1–5 ms per MiB,
// docs/design.md §10). Freeing results between runs made the order decide
// the ratio: whichever mode ran second in a step (or after a repeat)
// faulted pages the other mode had left warm or had taken, and with the
// memory family at 4.18 M states local took 0.23 s first and 0.59 s
// second, global 1.1 s first and 1.6 s second. With nothing freed, the
// order still moved local's time, less (4 runs of each order at load
// 3.2–4.6, 2026-12-24, median 0.64 s global first against 0.38 s local
// first at 3.51 M states, 0.77 against 0.60 s at 4.18 M): hence the rounds
// in both orders. The cost is the memory: the memory family held 2.2 GB
// at its end. The small first steps of the family after it may still meet
// the pages it freed warm.
//
// --lifetime executor mirrors instead what the executor's open world keeps
// (exec/, run_job): the previous game until the new one is complete, so the
// game two re-solves back is the one released. Each run of a step is its
// own chain (a step's k-th run of a mode continues that mode's k-th chain,
// so every step runs the same number of rounds, `repeat` rounded up to
// even, at least 2), and just before a chain's run at step i its game of
// step i−2 is released. Before that, whatever an earlier run left in the
// pool of released buffers is unmapped, so that no run is served by
// another chain's memory (the other mode's above all); the order effects
// that remain (a just-unmapped page is cheap to fault again for a second,
// docs/design.md §10) are balanced by the A B B A rounds. --pool keeps
// released big buffers mapped (keep_released_buffers, large_array.hpp, as
// the executor does): the released game's pages then serve the new one.
// Without --pool the released game is unmapped just before the run, which
// is kinder to that case than the executor is, whose re-solves are seconds
// apart (the host has taken the pages back by then). --small-pages maps
// the big arrays on 4 KiB pages instead of huge pages (advise_huge_pages,
// large_array.hpp): on this VM a huge page the host must back again costs
// several times what its 4 KiB pages cost (docs/design.md §10).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

// The fit is over a handful of points, so Eigen's vector code buys nothing
// here; with -march=native on an AVX-512 machine GCC 12 warns inside it
// (-Wmaybe-uninitialized on _mm512_extractf64x4_pd, a false positive).
#define EIGEN_DONT_VECTORIZE
#include <Eigen/Dense>

#include "building_map.hpp"
#include "gr1x/error.hpp"
#include "gr1x/executor.hpp"
#include "gr1x/large_array.hpp"
#include "gr1x/resolve.hpp"
#include "growth.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using gr1x::bench::GrowthSequence;

struct Options {
  bool quick = false;
  std::string out = "out";
  unsigned threads = 0;
  int repeat = 3;
  bool local_first = false;
  bool executor_lifetime = false;  // --lifetime executor (the header says what it changes)
  bool pool = false;               // --pool
  double budget = 0;  // seconds per family; 0 = the configuration's
  std::set<std::string> families;
};

struct Row {
  std::string family;
  std::size_t size = 0, step = 0;
  std::string change;
  std::size_t states = 0, choices = 0, edges = 0;
  double global_seconds = 0;
  std::optional<double> local_seconds;
  std::optional<bool> same_w;
  std::string path;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

// W of `a` and W of `b` agree state by state, states matched by valuation.
bool same_winning(const gr1x::SolveResult& a, const gr1x::SolveResult& b) {
  if (a.game.num_states() != b.game.num_states() || a.game.words_per_state != b.game.words_per_state) return false;
  const gr1x::StateIndex index(b.game);
  for (gr1x::StateId s = 0; s < a.game.num_states(); ++s) {
    const auto t = index.find(a.game.valuation(s));
    if (!t || a.solution.winning.test(s) != b.solution.winning.test(*t)) return false;
  }
  return true;
}

using Previous = std::shared_ptr<const gr1x::SolveResult>;

// resolve() with the previous solution shared when the library takes it so
// (a reused graph is then borrowed, not copied, as the executor does), else
// as a plain pointer. A template so that the test is made where it is used.
template <class P>
gr1x::Resynthesis resolve_from(const P& previous, const gr1x::Spec& next, const gr1x::SolveRequest& request,
                               gr1x::ResolveMode mode) {
  if constexpr (requires { gr1x::resolve(previous, next, request, mode); })
    return gr1x::resolve(previous, next, request, mode);
  else
    return gr1x::resolve(previous.get(), next, request, mode);
}

// What the call says it did: ResolveStats::path ("local",
// "local-fallback-global", …) where the library reports it, else the mode.
template <class R>
std::string path_of(const R& r) {
  if constexpr (requires { r.stats.path; }) return gr1x::to_string(r.stats.path);
  else return gr1x::to_string(r.path);
}

struct Timed {
  gr1x::Resynthesis r;
  double seconds = 0;
};

Timed timed_resolve(const Previous& previous, const gr1x::Spec& next, const gr1x::SolveRequest& request,
                    gr1x::ResolveMode mode) {
  const auto t0 = Clock::now();
  Timed t{resolve_from(previous, next, request, mode), 0};
  t.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return t;
}

// A mode's chain under --lifetime executor: the game the next run re-solves
// from, and the one before it, released just before that run.
struct Chain {
  Previous previous, older;
};

// What --pool keeps: at most a quarter of physical memory.
std::size_t pool_limit() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? static_cast<std::size_t>(pages) / 4 * static_cast<std::size_t>(page) : 0;
}

// Releases the chain's game two re-solves back, into a pool that holds
// nothing else (see the header).
void release_older(Chain& c, const Options& o) {
  gr1x::keep_released_buffers(0);
  if (o.pool) gr1x::keep_released_buffers(pool_limit());
  c.older.reset();
}

// One family: base solve (not recorded), then each step in both modes.
void run_sequence(const GrowthSequence& seq, const Options& o, double budget, std::optional<gr1x::ResolveMode> local,
                  std::vector<Row>& rows, std::ostream& csv) {
  gr1x::SolveRequest request;
  request.semantics = seq.semantics;
  request.threads = o.threads;
  const gr1x::Spec base = seq.spec(0);
  Previous previous_global = resolve_from(Previous{}, base, request, gr1x::ResolveMode::Global).result;
  Previous previous_local;
  if (local) previous_local = resolve_from(Previous{}, base, request, *local).result;
  // Every result of the family, kept until it ends (the header says why);
  // under --lifetime executor, the chains instead.
  std::vector<Previous> kept;
  std::printf("%s size %zu: base %zu states, %s\n", seq.family.c_str(), seq.size, previous_global->game.num_states(),
              previous_global->verdict.realizable ? "realizable" : "unrealizable");
  const int executor_rounds = std::max(2, (o.repeat + 1) / 2 * 2);
  std::vector<Chain> global_chains, local_chains;
  if (o.executor_lifetime) {
    global_chains.assign(static_cast<std::size_t>(executor_rounds), Chain{previous_global, nullptr});
    if (local) local_chains.assign(static_cast<std::size_t>(executor_rounds), Chain{previous_local, nullptr});
    previous_global.reset();
    previous_local.reset();
  }
  double spent = 0, last_step_seconds = 0;
  for (std::size_t step = 1; step <= seq.steps; ++step) {
    const gr1x::Spec next = seq.spec(step);
    std::vector<double> global_times, local_times;
    // The first run of each mode gives the row's game, W and path, and the
    // chain's next previous solution; the others are kept (the header says why).
    std::optional<Timed> g, l;
    auto keep = [&](std::optional<Timed>& first, Timed t) {
      if (!first) first = std::move(t);
      else kept.push_back(std::move(t.r.result));
    };
    // Under --lifetime executor the k-th run of a mode continues its k-th chain.
    auto run_chained = [&](std::vector<Chain>& chains, std::size_t k, gr1x::ResolveMode mode,
                           std::optional<Timed>& first) {
      Chain& c = chains[k];
      release_older(c, o);
      Timed t = timed_resolve(c.previous, next, request, mode);
      const double seconds = t.seconds;
      c.older = std::exchange(c.previous, Previous(std::move(t.r.result)));
      if (!first) first = std::move(t);  // its stats; the result is the chain's
      return seconds;
    };
    auto run_global = [&] {
      if (o.executor_lifetime) {
        global_times.push_back(run_chained(global_chains, global_times.size(), gr1x::ResolveMode::Global, g));
        return;
      }
      Timed t = timed_resolve(previous_global, next, request, gr1x::ResolveMode::Global);
      global_times.push_back(t.seconds);
      keep(g, std::move(t));
    };
    auto run_local = [&] {
      if (!local) return;
      if (o.executor_lifetime) {
        local_times.push_back(run_chained(local_chains, local_times.size(), *local, l));
        return;
      }
      Timed t = timed_resolve(previous_local, next, request, *local);
      local_times.push_back(t.seconds);
      keep(l, std::move(t));
    };
    auto round = [&](bool local_first) {
      if (local_first) run_local();
      run_global();
      if (!local_first) run_local();
    };
    // Rounds in the orders A B B A (A: global first, or local first with
    // --local-first): each mode runs as often first as second. Two rounds,
    // or `repeat` rounded up to even when both modes take under 0.5 s.
    round(o.local_first);
    const bool short_step = g->seconds < 0.5 && (!l || l->seconds < 0.5);
    const int rounds = o.executor_lifetime ? executor_rounds : short_step ? std::max(2, (o.repeat + 1) / 2 * 2) : 2;
    for (int r = 1; r < rounds; ++r) round(o.local_first != (r % 4 == 1 || r % 4 == 2));
    Row row;
    row.family = seq.family;
    row.size = seq.size;
    row.step = step;
    row.change = seq.change(step);
    // The row's game: the first run's (under --lifetime executor, chain 0's).
    const gr1x::SolveResult& global_result = o.executor_lifetime ? *global_chains[0].previous : *g->r.result;
    const gr1x::SolveResult* local_result =
        !l ? nullptr : o.executor_lifetime ? local_chains[0].previous.get() : l->r.result.get();
    const gr1x::GameGraph& game = global_result.game;
    row.states = game.num_states();
    row.choices = game.num_choices();
    row.edges = game.num_edges();
    row.global_seconds = median(global_times);
    if (l) {
      row.local_seconds = median(local_times);
      row.same_w = same_winning(global_result, *local_result);
      row.path = path_of(l->r);
    }
    csv << row.family << ',' << row.size << ',' << row.step << ',' << row.change << ',' << row.states << ','
        << row.choices << ',' << row.edges << ',' << row.global_seconds << ',';
    if (row.local_seconds) csv << *row.local_seconds;
    csv << ',';
    if (row.same_w) csv << (*row.same_w ? "yes" : "no");
    csv << ',' << row.path << '\n';
    csv.flush();
    std::printf("  step %2zu %-13s %9zu states %10zu choices %11zu edges  global %.4f s (%zu run%s)", step,
                row.change.c_str(), row.states, row.choices, row.edges, row.global_seconds, global_times.size(),
                global_times.size() == 1 ? "" : "s");
    if (row.local_seconds)
      std::printf("  local %.4f s (%zu)  x%.1f  same_w %s  path %s  (first local run: labels %.4f s, of them "
                  "product %.4f s; solve %.4f s)",
                  *row.local_seconds, local_times.size(), row.global_seconds / std::max(*row.local_seconds, 1e-9),
                  *row.same_w ? "yes" : "NO", row.path.c_str(), l->r.stats.label_seconds, l->r.stats.product_seconds,
                  l->r.stats.solve_seconds);
    else
      std::printf("  local: not built");
    std::printf("%s\n", global_result.verdict.realizable ? "" : "  (unrealizable)");
    std::fflush(stdout);
    rows.push_back(row);
    if (!o.executor_lifetime) {
      kept.push_back(std::exchange(previous_global, std::move(g->r.result)));
      if (l) kept.push_back(std::exchange(previous_local, std::move(l->r.result)));
    }
    const double step_seconds = row.global_seconds * static_cast<double>(global_times.size()) +
                                (row.local_seconds ? *row.local_seconds * static_cast<double>(local_times.size()) : 0);
    spent += step_seconds;
    // The next step costs about this one times the last step's growth
    // factor (states double or quadruple per step): stop before it would
    // pass the family's budget.
    const double growth = last_step_seconds > 0 ? std::max(1.0, step_seconds / last_step_seconds) : 1.0;
    const double predicted = step_seconds * growth;
    last_step_seconds = step_seconds;
    if (budget > 0 && step < seq.steps && spent + predicted > budget) {
      std::printf("  (stopped after step %zu: %.1f s spent, the next step would take about %.0f s more; budget %.0f s)\n",
                  step, spent, predicted, budget);
      break;
    }
  }
}

// Least squares on log–log axes: log t = a + b log states. Returns b and R².
struct Fit {
  double exponent = 0, r2 = 0;
  std::size_t points = 0;
};
std::optional<Fit> fit_exponent(const std::vector<std::pair<double, double>>& points) {
  std::vector<std::pair<double, double>> p;
  for (const auto& [x, y] : points)
    if (x > 0 && y > 0) p.push_back({std::log(x), std::log(y)});
  std::set<double> xs;
  for (const auto& q : p) xs.insert(q.first);
  if (xs.size() < 2) return std::nullopt;
  Eigen::MatrixXd a(static_cast<Eigen::Index>(p.size()), 2);
  Eigen::VectorXd y(static_cast<Eigen::Index>(p.size()));
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    a(k, 0) = 1;
    a(k, 1) = p[i].first;
    y(k) = p[i].second;
  }
  const Eigen::VectorXd coef = a.colPivHouseholderQr().solve(y);
  const Eigen::VectorXd residual = y - a * coef;
  const double mean = y.mean();
  const double total = (y.array() - mean).square().sum();
  Fit f;
  f.exponent = coef(1);
  f.r2 = total > 0 ? 1 - residual.squaredNorm() / total : 1;
  f.points = p.size();
  return f;
}

std::string fits_text(const std::vector<Row>& rows) {
  std::map<std::string, std::vector<const Row*>> by_family;
  // A family's points over all its maps: the patrol family keeps its states
  // within a map (a region member changes goals only), so its curve runs
  // across map sizes.
  for (const auto& r : rows) by_family[r.family].push_back(&r);
  std::ostringstream s;
  s << "Growth exponent b in seconds ~ states^b (least squares on log-log axes, Eigen), per family\n"
       "(every step of every map of the family; b < 1 where fixed costs dominate the small steps):\n";
  auto line = [&](const std::string& name, const std::vector<const Row*>& rs) {
    std::vector<std::pair<double, double>> global, local;
    for (const Row* r : rs) {
      global.push_back({static_cast<double>(r->states), r->global_seconds});
      if (r->local_seconds) local.push_back({static_cast<double>(r->states), *r->local_seconds});
    }
    char buf[256];
    const auto g = fit_exponent(global);
    if (g) std::snprintf(buf, sizeof buf, "  %-28s global b = %.2f (R^2 %.2f, %zu steps)", name.c_str(), g->exponent, g->r2, g->points);
    else std::snprintf(buf, sizeof buf, "  %-28s global: too few sizes to fit", name.c_str());
    s << buf;
    const auto l = fit_exponent(local);
    if (l) std::snprintf(buf, sizeof buf, "   local b = %.2f (R^2 %.2f, %zu steps)\n", l->exponent, l->r2, l->points);
    else if (local.empty()) std::snprintf(buf, sizeof buf, "   local: not built\n");
    else std::snprintf(buf, sizeof buf, "   local: too few sizes to fit\n");
    s << buf;
  };
  for (const auto& [name, rs] : by_family) line(name, rs);
  std::vector<const Row*> all;
  for (const auto& r : rows) all.push_back(&r);
  line("all families", all);
  return s.str();
}

// Rows of a CSV this program wrote (for --fits).
std::vector<Row> read_rows(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw gr1x::Error(gr1x::ErrorKind::Usage, "cannot read " + path);
  std::vector<Row> rows;
  std::string line;
  std::getline(in, line);  // header
  for (int number = 2; std::getline(in, line); ++number) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string field;
    while (std::getline(ss, field, ',')) f.push_back(field);
    while (f.size() < 11) f.push_back("");
    try {
      Row r;
      r.family = f[0];
      r.size = std::stoul(f[1]);
      r.step = std::stoul(f[2]);
      r.change = f[3];
      r.states = std::stoul(f[4]);
      r.choices = std::stoul(f[5]);
      r.edges = std::stoul(f[6]);
      r.global_seconds = std::stod(f[7]);
      if (!f[8].empty()) r.local_seconds = std::stod(f[8]);
      if (!f[9].empty()) r.same_w = f[9] == "yes";
      r.path = f[10];
      rows.push_back(r);
    } catch (const std::exception&) {
      throw gr1x::Error(gr1x::ErrorKind::Input, "not a row of the suite's CSV", {path, number, 1});
    }
  }
  return rows;
}

constexpr const char* kFamilies[] = {"mailbot", "mailbot_memory", "patrol", "mailbot_pickups", "grid"};

void print_usage(std::FILE* to) {
  std::fprintf(to,
               "usage: gr1x_resolve_bench [--quick] [--out DIR] [--threads T] [--repeat R] [--family NAME]... "
               "[--budget SECONDS] [--local-first] [--lifetime fresh|executor] [--pool] [--small-pages]\n"
               "       gr1x_resolve_bench --fits CSV...   (the fits of rows written before, e.g. of several runs)\n"
               "  every run's result is kept until its family ends, so each run faults its game's memory\n"
               "  fresh, as in use; --local-first runs local before global in each step (the order\n"
               "  should not matter: a check of that)\n"
               "  --lifetime executor: each run's chain releases its game two re-solves back just before\n"
               "  the run, as the executor does (default: fresh, nothing released); --pool keeps released\n"
               "  big buffers mapped for the next allocations, as the executor does; --small-pages maps\n"
               "  the big arrays on 4 KiB pages instead of huge pages\n"
               "  families (default: all):");
  for (const char* f : kFamilies) std::fprintf(to, " %s", f);
  std::fprintf(to, "\n");
}

int usage(const std::string& why) {
  std::fprintf(stderr, "gr1x_resolve_bench: %s\n", why.c_str());
  print_usage(stderr);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (argc > 2 && std::string(argv[1]) == "--fits") {
    try {
      std::vector<Row> rows;
      for (int i = 2; i < argc; ++i)
        for (auto& r : read_rows(argv[i])) rows.push_back(std::move(r));
      std::printf("%s", fits_text(rows).c_str());
    } catch (const gr1x::Error& e) {
      std::fprintf(stderr, "gr1x_resolve_bench: %s\n", e.what());
      return 2;
    }
    return 0;
  }
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::optional<std::string> {
      if (i + 1 >= argc) return std::nullopt;
      return std::string(argv[++i]);
    };
    if (a == "--help" || a == "-h") {
      print_usage(stdout);
      return 0;
    }
    if (a == "--quick") o.quick = true;
    else if (a == "--local-first") o.local_first = true;
    else if (a == "--pool") o.pool = true;
    else if (a == "--small-pages") gr1x::advise_huge_pages(false);
    else if (a == "--out" || a == "--threads" || a == "--repeat" || a == "--family" || a == "--budget" ||
             a == "--lifetime") {
      const auto v = value();
      if (!v) return usage(a + " needs a value");
      char* end = nullptr;
      if (a == "--out") o.out = *v;
      else if (a == "--lifetime") {
        if (*v != "fresh" && *v != "executor") return usage("--lifetime takes fresh or executor, not " + *v);
        o.executor_lifetime = *v == "executor";
      }
      else if (a == "--family") {
        if (std::find(std::begin(kFamilies), std::end(kFamilies), *v) == std::end(kFamilies))
          return usage("unknown family " + *v);
        o.families.insert(*v);
      }
      else if (a == "--threads") o.threads = static_cast<unsigned>(std::strtoul(v->c_str(), &end, 10));
      else if (a == "--repeat") o.repeat = std::max(1, static_cast<int>(std::strtol(v->c_str(), &end, 10)));
      else o.budget = std::strtod(v->c_str(), &end);
      if (end && *end) return usage("bad number for " + a + ": " + *v);
    } else {
      return usage("unknown argument " + a);
    }
  }
  // As the CLI does, unless --small-pages turned huge pages off before.
  gr1x::place_heap_on_huge_pages();
  if (o.pool) gr1x::keep_released_buffers(pool_limit());
  const std::optional<gr1x::ResolveMode> local = gr1x::resolve_mode_from_name("local");
  if (!local) std::printf("local: not built (resolve_mode_from_name(\"local\") has no mode); local column left empty\n");

  using gr1x::bench::BuildingMapOptions;
  using gr1x::bench::make_building_map;
  // What each configuration runs: (sequence, budget in seconds). Sizes are
  // chosen so that --quick stays under two minutes on 2 shared cores and its
  // grid steps pass 10^6 states.
  struct Planned {
    std::function<GrowthSequence()> make;
    double budget;
  };
  std::vector<Planned> plan;
  auto building = [](std::size_t n) { return make_building_map(BuildingMapOptions{n, 1}); };
  gr1x::bench::GridSpecOptions grid;
  grid.regions = 200;
  grid.letters = 0;
  if (o.quick) {
    plan.push_back({[&] { return gr1x::bench::mailbot_growth(building(12), 12, false); }, 15});
    plan.push_back({[&] { return gr1x::bench::mailbot_growth(building(12), 9, true); }, 15});
    plan.push_back({[&] { return gr1x::bench::pickup_growth(building(12), 3, 11); }, 30});
    plan.push_back({[&] { return gr1x::bench::patrol_growth(building(12), 4, 8); }, 10});
    plan.push_back({[&] { return gr1x::bench::patrol_growth(building(100), 4, 11); }, 40});
    plan.push_back({[grid] { return gr1x::bench::grid_growth(grid, 8); }, 30});
  } else {
    for (std::size_t n : {12, 100, 300})
      plan.push_back({[&, n] { return gr1x::bench::mailbot_growth(building(n), 16, false); }, 120});
    for (std::size_t n : {12, 100})
      plan.push_back({[&, n] { return gr1x::bench::mailbot_growth(building(n), 8, true); }, 120});
    for (const auto& [n, letters] : {std::pair<std::size_t, std::size_t>{12, 12}, {100, 11}, {300, 8}})
      plan.push_back({[&, n, letters] { return gr1x::bench::patrol_growth(building(n), 8, letters); }, 120});
    for (const auto& [n, letters] : {std::pair<std::size_t, std::size_t>{12, 12}, {100, 9}})
      plan.push_back({[&, n, letters] { return gr1x::bench::pickup_growth(building(n), 4, letters); }, 150});
    plan.push_back({[grid] { return gr1x::bench::grid_growth(grid, 9); }, 200});
  }

  std::filesystem::create_directories(o.out);
  const std::string csv_path = o.out + "/local_vs_global.csv";
  std::ofstream csv(csv_path);
  csv << "family,size,step,change,states,choices,edges,global_seconds,local_seconds,same_w,path\n";
  std::vector<Row> rows;
  const auto t0 = Clock::now();
  int failures = 0;
  for (const auto& p : plan) {
    // A family that fails is reported and the others still run; the exit
    // status says that one failed.
    try {
      const GrowthSequence seq = p.make();
      if (!o.families.empty() && !o.families.count(seq.family)) continue;
      run_sequence(seq, o, o.budget > 0 ? o.budget : p.budget, local, rows, csv);
    } catch (const gr1x::Error& e) {
      std::fprintf(stderr, "gr1x_resolve_bench: %s\n", e.what());
      ++failures;
    }
  }
  const std::string fits = fits_text(rows);
  std::printf("\n%s", fits.c_str());
  std::ofstream(o.out + "/local_vs_global_fits.txt") << fits;
  std::printf("wrote %s and %s/local_vs_global_fits.txt (%zu rows, %.1f s)\n", csv_path.c_str(), o.out.c_str(),
              rows.size(), std::chrono::duration<double>(Clock::now() - t0).count());
  return failures ? 4 : 0;
}
