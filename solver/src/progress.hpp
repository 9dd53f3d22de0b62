// A ProgressFn called at most once per interval (kProgressInterval unless
// given), for loops that would otherwise report on every step (a νZ round, a
// bundle expanded). The first call can come one interval after construction:
// a run shorter than that reports nothing.
#pragma once

#include <chrono>
#include <cstdint>
#include <utility>

#include "gr1x/game.hpp"

namespace gr1x::detail {

class ThrottledProgress {
 public:
  explicit ThrottledProgress(ProgressFn fn = {}, std::chrono::milliseconds interval = kProgressInterval)
      : fn_(std::move(fn)), interval_(interval), last_(std::chrono::steady_clock::now()) {}
  bool enabled() const { return static_cast<bool>(fn_); }
  void operator()(const char* phase, std::uint64_t done, std::uint64_t total) {
    if (!fn_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < interval_) return;
    last_ = now;
    fn_(phase, done, total);
  }

 private:
  ProgressFn fn_;
  std::chrono::milliseconds interval_;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace gr1x::detail
