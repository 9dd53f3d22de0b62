// gr1x — slugs' --interactiveStrategy machine protocol, served on the solved
// game (the per-goal ranks of gr1x/strategy.hpp), without materializing a
// Mealy machine.
//
// Line-oriented commands, case-insensitive, each answered after slugs'
// prompt "> " (machine commands first print a newline to end the prompt
// line, as slugs does, so a client that skips one line per command works):
//   XPRINTINPUTS / XPRINTOUTPUTS   the names, one a line, then an empty line
//   XGETNOFLIVENESSPROPERTIES      number of assumptions, then of guarantees
//   XGETINIT                       a winning initial state: "bits,0"
//                                  (bits = inputs then outputs); becomes the
//                                  current position
//   XMAKETRANS <input bits>        the strategy's move for those next inputs:
//                                  "bits,goal", or "ERROR" when the inputs are
//                                  not allowed here (or no position is set)
//   XMAKETRANSRANDOM <input bits>  the same, picking at random (seeded) among
//                                  all moves the strategy allows
//   XCOMPLETEINIT <bits with .>    completes forced initial values as slugs
//                                  does (a/A assumptions, g/G guarantees, s/S
//                                  strategy); FAILASSUMPTIONS, FAILGUARANTEES
//                                  + completion, or FORCEDNONWINNING
//   XSTRATEGYTRANSITION <pre bits> <post bits with .> <i> <j>
//                                  one strategy transition from a given state
//                                  with forced next values, and the updated
//                                  assumption/guarantee counters
//   QUIT / EXIT                    ends the session (so does end of input)
// The input bits after XMAKETRANS etc. are read as slugs reads them: the next
// non-blank characters, on the same line or the following ones. A bad
// character or unknown command gets one error line ("ERROR" for the machine
// commands, "Error: ..." otherwise) and the session goes on. XCOMPLETEINIT
// and XSTRATEGYTRANSITION answer "ERROR" for unrealizable specs and for
// states outside the reachable game, where gr1x has no fixpoint data.
#pragma once

#include <cstdint>
#include <iosfwd>

#include "gr1x/game.hpp"
#include "gr1x/spec.hpp"
#include "gr1x/strategy.hpp"

namespace gr1x {

struct InteractiveOptions {
  std::uint64_t seed = 0;  // XMAKETRANSRANDOM and tie-breaks
};

// Serves the protocol until QUIT or end of input. `ranks` must be for
// `game` and `spec` the spec the game was built from; `realizable` is the
// verdict (slugs answers some commands differently for unrealizable specs).
// Diagnostics for malformed commands also go to `diagnostics`.
void serve_interactive(std::istream& in, std::ostream& out, std::ostream& diagnostics, const Spec& spec,
                       const SystemRanks& ranks, bool realizable, const InteractiveOptions& options = {});

}  // namespace gr1x
