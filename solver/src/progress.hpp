// A ProgressFn called at most every quarter of a second, for loops that
// would otherwise report on every step (a νZ round, a bundle expanded).
#pragma once

#include <chrono>
#include <cstdint>

#include "gr1x/game.hpp"

namespace gr1x::detail {

class ThrottledProgress {
 public:
  explicit ThrottledProgress(const ProgressFn& fn) : fn_(fn), last_(std::chrono::steady_clock::now()) {}
  bool enabled() const { return static_cast<bool>(fn_); }
  void operator()(const char* phase, std::uint64_t done, std::uint64_t total) {
    if (!fn_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(250)) return;
    last_ = now;
    fn_(phase, done, total);
  }

 private:
  const ProgressFn& fn_;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace gr1x::detail
