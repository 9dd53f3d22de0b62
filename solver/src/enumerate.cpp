#include "gr1x/game.hpp"
namespace gr1x {
std::size_t GameGraph::memory_bytes() const { return 0; }
std::size_t default_memory_budget() { return std::size_t(1) << 33; }
GameGraph build_game(const Spec&, const BuildOptions&, BuildStats*) {
  throw Error(ErrorKind::Internal, "build_game: not implemented yet");
}
}  // namespace gr1x
