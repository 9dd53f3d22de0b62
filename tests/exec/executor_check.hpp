// Independent checks of an Executor run, step by step, for the executor tests:
//   * a move is a move of the strategy in force (SystemRanks::move_class);
//   * it keeps every sys safety formula of that mission and the map's
//     adjacency, and the readings kept the env safety formulas (gr1x::evaluate
//     on the two valuations, not the game);
//   * after a resynthesis the new state is the old one by name (Eq. 4), the
//     new propositions start as expected, and the state wins in the new game;
//   * a violation is reported with a formula the readings really broke.
#pragma once

#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "gr1x/executor.hpp"

namespace gr1x::test {

inline std::map<std::string, bool> valuation_by_name(const SolvedMission& m, StateId s) {
  std::map<std::string, bool> out;
  for (VarId v = 0; v < m.spec.num_vars(); ++v) out[m.spec.var_name(v)] = m.game().value(s, v);
  return out;
}

class StepChecker {
 public:
  // Values the new propositions of the next resynthesis must start with
  // (others: false for robot propositions; sensors are not checked).
  std::map<std::string, bool> new_values;
  std::size_t moves = 0, resyntheses = 0, violations = 0;

  void before(const Executor& ex) {
    mission_ = ex.mission();
    state_ = ex.state();
    goal_ = ex.goal();
  }

  // Checks the step that led to `r`; fails the current test with a message.
  void after(const Executor& ex, const StepResult& r, const std::vector<AssumptionViolation>& reported = {}) {
    const SolvedMission& m = *mission_;
    const GameGraph& g = m.game();
    if (r.status == StepResult::Status::Moved) {
      const auto& move = ex.last_move();
      ASSERT_TRUE(move.valid) << "step " << r.step;
      if (r.resynthesized && move.mission != m.id) {
        // Background: the new strategy took over at the start of the step,
        // from the state matching the old one, and made the move.
        const auto now = ex.mission();
        ASSERT_EQ(move.mission, now->id) << "step " << r.step;
        check_switch(m, state_, *now, move.from, r.step);
        check_move(*now, move.from, move.goal_before, move.edge, r.step);
        ASSERT_EQ(ex.state(), now->game().successors[move.edge]) << "step " << r.step;
      } else {
        ASSERT_EQ(move.mission, m.id) << "step " << r.step << ": the move was not made on the mission in force";
        ASSERT_EQ(move.from, state_) << "step " << r.step;
        ASSERT_EQ(move.goal_before, goal_) << "step " << r.step;
        check_move(m, state_, goal_, move.edge, r.step);
        const StateId t = g.successors[move.edge];
        if (r.resynthesized) check_switch(m, t, *ex.mission(), ex.state(), r.step);  // blocking: after the move
        else ASSERT_EQ(ex.state(), t) << "step " << r.step;
      }
      ++moves;
    } else {
      ++violations;
      ASSERT_FALSE(reported.empty()) << "step " << r.step << ": a violation that was not reported";
      if (r.status == StepResult::Status::Recovered) {
        ASSERT_TRUE(ex.mission()->winning().test(ex.state())) << "step " << r.step << ": recovered to a losing state";
      } else {
        ASSERT_EQ(ex.state(), state_) << "step " << r.step << ": a stopped robot moved";
      }
      // Every formula named as broken is broken by the readings.
      const auto& v = reported.back();
      for (const auto& b : v.broken) {
        bool found = false;
        for (std::size_t i = 0; i < m.spec.env_safety.size(); ++i)
          if (to_infix(m.spec, m.spec.env_safety[i]) == b.formula) found = true;
        ASSERT_TRUE(found) << b.formula;
      }
    }
    ASSERT_TRUE(ex.mission()->winning().test(ex.state())) << "step " << r.step << ": the robot is in a losing state";
  }

 private:
  static bool adjacent_or_same(const SolvedMission& m, const RegionMap* map, Valuation a, Valuation b) {
    if (!map) return true;
    std::ptrdiff_t ra = -1, rb = -1;
    for (VarId v = 0; v < m.spec.num_vars(); ++v) {
      const auto k = map->find(m.spec.var_name(v));
      if (k < 0) continue;
      if (value_of(a, v)) ra = k;
      if (value_of(b, v)) rb = k;
    }
    return ra >= 0 && rb >= 0 && map->are_adjacent(static_cast<std::size_t>(ra), static_cast<std::size_t>(rb));
  }

  void check_move(const SolvedMission& m, StateId from, std::uint32_t goal, EdgeId e, std::uint64_t step) {
    ASSERT_NE(m.ranks->move_class(from, goal, e), SystemRanks::kBadMove) << "step " << step << ": not a move of the strategy";
    check_formulas(m, m.game().valuation(from), m.game().valuation(m.game().successors[e]), step);
  }

  void check_formulas(const SolvedMission& m, Valuation now, Valuation next, std::uint64_t step) {
    for (std::size_t i = 0; i < m.spec.env_safety.size(); ++i)
      ASSERT_TRUE(evaluate(m.spec.formulas, m.spec.env_safety[i], now, next))
          << "step " << step << ": a move under readings that break " << to_infix(m.spec, m.spec.env_safety[i]);
    for (std::size_t i = 0; i < m.spec.sys_safety.size(); ++i)
      ASSERT_TRUE(evaluate(m.spec.formulas, m.spec.sys_safety[i], now, next))
          << "step " << step << ": the move breaks " << to_infix(m.spec, m.spec.sys_safety[i]);
    ASSERT_TRUE(adjacent_or_same(m, map_, now, next)) << "step " << step << ": a move between regions that are not adjacent";
  }

  // `now` is the next mission (or a later one: wait_idle() may install
  // several, with no move in between).
  void check_switch(const SolvedMission& old, StateId t, const SolvedMission& now, StateId s, std::uint64_t step,
                    bool several = false) {
    ++resyntheses;
    if (several) ASSERT_GT(now.id, old.id);
    else ASSERT_EQ(now.id, old.id + 1);
    const auto before = valuation_by_name(old, t), after = valuation_by_name(now, s);
    for (const auto& [name, v] : after) {
      const auto it = before.find(name);
      if (it != before.end()) {
        ASSERT_EQ(v, it->second) << "step " << step << ": '" << name << "' changed when the mission grew";
      } else if (auto nv = new_values.find(name); nv != new_values.end()) {
        ASSERT_EQ(v, nv->second) << "step " << step << ": new proposition '" << name << "'";
      } else if (!now.spec.is_input(static_cast<VarId>(now.spec.find_var(name)))) {
        ASSERT_FALSE(v) << "step " << step << ": new robot proposition '" << name << "' starts true";
      }
    }
    ASSERT_TRUE(now.winning().test(s));
  }

 public:
  // After poll() or wait_idle() (no step): checks a switch they made.
  void after_poll(const Executor& ex, bool switched) {
    if (!switched) {
      ASSERT_EQ(ex.mission()->id, mission_->id);
      return;
    }
    check_switch(*mission_, state_, *ex.mission(), ex.state(), ex.step_count(), true);
  }

 private:
  std::shared_ptr<const SolvedMission> mission_;
  StateId state_ = 0;
  std::uint32_t goal_ = 0;

 public:
  const RegionMap* map_ = nullptr;  // adjacency to check (the mission's map)
};

}  // namespace gr1x::test
