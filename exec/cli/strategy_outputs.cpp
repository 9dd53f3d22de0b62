// STUB: being written (helper: strategies).
#include "commands.hpp"

namespace gr1x::cli {

void write_strategy_outputs(const LoadedSpec&, const GameGraph&, const Solution&, const Verdict&,
                            const std::string&, const StrategyOutputs&) {
  throw Error(ErrorKind::Usage, "strategy output is not implemented yet");
}

}  // namespace gr1x::cli
