#pragma once
// what the policy tests share: the testbed's maze spec, and a walk over every reachable state.

#include <deque>
#include <functional>
#include <set>
#include <tuple>

#include "policy/qlearning.h"

namespace tacksim {

/// The testbed: 8 m × 10 m, 11 × 11, the 0.4 m box at the centre, start (1.8, 0.8), goal (4, 9.5).
inline MazeSpec TestbedSpec(bool c2f = true) {
  MazeSpec s;
  Footprint2 box;
  box.center = {4.0, 5.0};
  box.half_x_m = box.half_y_m = 0.2;
  s.obstacles = {box};
  s.start_m = {1.8, 0.8};
  s.goal_m = {4.0, 9.5};
  s.coarse_to_fine = c2f;
  return s;
}

/// Calls `visit(state, action, transition)` for every allowed action of every state reachable from
/// the start state, each state once.
inline void ForEachReachable(const Maze& m, const std::function<void(const State&, Action, const Transition&)>& visit) {
  std::deque<State> todo{StartState(m)};
  std::set<std::tuple<bool, int, int, int>> seen;
  while (!todo.empty()) {
    const State s = todo.front();
    todo.pop_front();
    if (!seen.insert({s.fine, s.cell.col, s.cell.row, s.counter}).second) continue;
    const std::array<bool, kActionCount> ok = Allowed(s.counter, MaxTacks(m, s));
    for (int a = 0; a < kActionCount; ++a) {
      if (!ok[a]) continue;
      const Transition t = Step(m, s, static_cast<Action>(a));
      visit(s, static_cast<Action>(a), t);
      if (!t.terminal) todo.push_back(t.next);
    }
  }
}

}  // namespace tacksim
