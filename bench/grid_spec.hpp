// gr1x benchmark family: a mail-delivery robot on a grid of N regions.
//
// make_grid_spec() builds, through the public IR (gr1x::Spec, FormulaStore),
// the GR(1) specification of a robot that moves on a rows × cols grid
// (4-neighbour moves plus staying) and delivers M kinds of letters:
//
//   inputs   letter_0 .. letter_{M-1}   a letter for office i is sensed
//            blocked                    (option) the robot cannot move now
//   outputs  the region, one-hot (r0 .. r{N-1}) or binary (rbit0 .. rbit{K-1},
//            K = max(1, ⌈log2 N⌉), bit 0 least significant)
//            pending_0 .. pending_{M-1} a letter for office i is on board
//
//   θe   all letter_i false, ¬blocked
//   θs   the robot is at home (region 0), nothing pending
//   ρe   pending_i → ¬letter_i'          (option `letter_waits_for_delivery`,
//                                         default on; see "Sensors" below)
//   ρs   adjacency: at(r) → ∨_{q ∈ adj(r) ∪ {r}} at'(q)
//        one-hot: exactly one region bit next, in one of two styles:
//                 Clauses (default): at(r) is r_r, adjacency is the clause
//                   r_r → ∨_q r'_q, the mutual exclusion is (∨_q r'_q) ∧
//                   ∧_{p<q} (¬r'_p ∨ ¬r'_q) — the usual CNF of one-hot;
//                 Ltlmop: what LTLMoP emits without bit encoding: the
//                   adjacency targets and the mutual exclusion `∨_q only'(q)`
//                   are written with only'(q) = r'_q ∧ ∧_{p≠q} ¬r'_p.
//                 Both give the same game.
//        binary:  unused codes forbidden: code' < N
//        pending_i' ↔ (pending_i ∨ letter_i') ∧ ¬at'(office_i)
//        (option) blocked' ∧ at(r) → at'(r): the robot stays while blocked
//   Je   (option) []<>(¬blocked): the way is eventually released
//   Js   []<>(¬pending_i) for every letter i, and []<>(at(home))
//
// One-hot: where the exactly-one constraint makes it equivalent, at(r) is
// written as the single bit r_r (premise of the topology rule, the pending
// rule, the home goal), as LTLMoP writes `s.r5`.
//
// Home is region 0 (a corner); office i is region 1 + ⌊i(N−1)/M⌋, so the
// offices are distinct and spread over the grid whenever M < N. Regions are
// numbered row-major; the last row may be partial (N need not be rows×cols).
//
// Sensors. docs/design.md §1: every input that ρe leaves free doubles the
// environment's choices. With `letter_waits_for_delivery` (the default) a
// new letter for office i is only sensed while none is pending for it — the
// mailroom hands the robot one letter per office at a time — which is the
// graph a real mailbot has. The reachable *states* are the same either way
// (letter_i' only matters through pending_i'), but the choices per state
// drop from 2^M to 2^(letters not pending): at N = 200, M = 8, about
// 1.3·10^6 choices instead of 1.3·10^7. Turn the option off to benchmark the
// free-sensor case.
//
// Everything in this family is realizable (the robot can tour every office
// and home, waiting while blocked), in both initial-condition modes (θe and
// θs fix one initial state). The one-hot and binary encodings give
// isomorphic reachable games: the same verdict and the same counts.
//
// Reachable counts, exactly (under the game.hpp definitions: a bundle is
// keyed by the current values ρe and ρs read, here (region, pending);
// a choice is (bundle, x')), with L(r) = ∏_i (r = office_i ? 2 : 3), or
// ∏_i (r = office_i ? 2 : 4) for free sensors, and b = 2 with `blocked`:
//   states  = b · ∑_r ∏_i (r = office_i ? 2 : 3)
//   choices = b · ∑_r L(r)
//   edges   = ∑_r L(r) · (deg(r) + 1 + [blocked])
// expected_counts() computes them (tests compare them with build_game).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "gr1x/spec.hpp"

namespace gr1x::bench {

enum class RegionEncoding { OneHot, Binary };
enum class OneHotStyle { Clauses, Ltlmop };  // see above
const char* to_string(RegionEncoding e);  // "onehot" / "binary"

struct GridSpecOptions {
  std::size_t regions = 16;  // N ≥ 1
  std::size_t letters = 2;   // M ≥ 0
  RegionEncoding encoding = RegionEncoding::OneHot;
  bool blocked = false;      // add the `blocked` input, its assumption and the stay rule
  bool letter_waits_for_delivery = true;  // ρe: pending_i → ¬letter_i'
  std::size_t columns = 0;   // 0: ⌈√N⌉
  OneHotStyle one_hot_style = OneHotStyle::Clauses;  // one-hot only
};

// The grid the spec describes.
struct GridLayout {
  std::size_t regions = 0, rows = 0, columns = 0;
  std::size_t home = 0;
  std::vector<std::size_t> offices;                 // one per letter
  std::vector<std::vector<std::size_t>> neighbours;  // 4-neighbours, without the region itself
};
// Throws gr1x::Error (Usage) when regions == 0.
GridLayout grid_layout(const GridSpecOptions& options);

// The specification; its name is grid_spec_name(options).
Spec make_grid_spec(const GridSpecOptions& options);

// E.g. "grid-onehot-N200-M8", with "-blocked", "-free", "-ltlmop" suffixes.
std::string grid_spec_name(const GridSpecOptions& options);

struct GridCounts {
  std::uint64_t states = 0, bundles = 0, choices = 0, edges = 0;
};
// The exact reachable counts (see above), without building anything.
GridCounts expected_counts(const GridSpecOptions& options);

}  // namespace gr1x::bench
