#include "policy/table_file.h"

#include "base/format.h"
#include "policy/moving.h"

#include <cmath>
#include <yaml-cpp/yaml.h>

#include <set>

namespace tacksim {
namespace {

// every Q row of one table: "- [col, row, counter, q_left, q_right, q_up]"; with obstacle
// agents "- [col, row, counter, obstacle, q_left, q_right, q_up]" for the states with a value
// that is not 0 (most of their 78,650 states are never met).
void WriteTable(const QTable& t, std::string* out) {
  const bool agents = t.obstacles() > 1;
  for (int r = 0; r < t.rows(); ++r) {
    for (int c = 0; c < t.cols(); ++c) {
      for (int k = 0; k < t.counters(); ++k) {
        for (int o = 0; o < t.obstacles(); ++o) {
          bool any = !agents;
          for (int a = 0; a < kActionCount; ++a) any = any || t.at({c, r}, k, o, static_cast<Action>(a)) != 0.0;
          if (!any) continue;
          *out += "    - [" + std::to_string(c) + ", " + std::to_string(r) + ", " + std::to_string(k);
          if (agents) *out += ", " + std::to_string(o);
          for (int a = 0; a < kActionCount; ++a) *out += ", " + FormatDouble(t.at({c, r}, k, o, static_cast<Action>(a)));
          *out += "]\n";
        }
      }
    }
  }
}

[[noreturn]] void Fail(const std::string& name, const YAML::Node& n, const std::string& what) {
  const YAML::Mark m = n.Mark();
  ThrowInputError(m.is_null() ? name : Where(name, m.line + 1, m.column + 1), "", what);
}

void ReadTable(const YAML::Node& node, const std::string& name, const char* key, QTable* t) {
  const YAML::Node stage = node[key];
  if (!stage || !stage.IsMap()) Fail(name, node, std::string("missing ") + key + " table");
  const bool agents = t->obstacles() > 1;
  if (stage["cols"].as<int>(-1) != t->cols() || stage["rows"].as<int>(-1) != t->rows() ||
      stage["counters"].as<int>(-1) != t->counters() || stage["obstacles"].as<int>(1) != t->obstacles())
    Fail(name, stage, std::string(key) + ": table size does not fit this maze");
  const YAML::Node q = stage["q"];
  const size_t states = static_cast<size_t>(t->cols() * t->rows() * t->counters()) * t->obstacles();
  // a table with agents lists only the states it has values for, each once.
  if (!q || !q.IsSequence() || (agents ? q.size() > states : q.size() != states))
    Fail(name, stage, std::string(key) + (agents ? ".q: more rows than states" : ".q: expected one row per state"));
  const size_t lead = agents ? 4 : 3;
  std::vector<bool> seen(agents ? states : 0, false);
  for (const YAML::Node& row : q) {
    if (!row.IsSequence() || row.size() != lead + kActionCount) Fail(name, row, std::string(key) + ".q: bad row");
    const int c = row[0].as<int>(), r = row[1].as<int>(), k = row[2].as<int>(), o = agents ? row[3].as<int>() : 0;
    if (c < 0 || c >= t->cols() || r < 0 || r >= t->rows() || k < 0 || k >= t->counters() || o < 0 || o >= t->obstacles())
      Fail(name, row, std::string(key) + ".q: state out of range");
    if (agents) {
      const size_t i = ((static_cast<size_t>(r) * t->cols() + c) * t->counters() + k) * t->obstacles() + o;
      if (seen[i]) Fail(name, row, std::string(key) + ".q: a state listed twice");
      seen[i] = true;
    }
    for (int a = 0; a < kActionCount; ++a) {
      const double v = row[lead + a].as<double>();
      // a trained value is bounded by the rewards (|r| <= 100) over at most 1e6 steps
      if (!std::isfinite(v) || std::abs(v) > 1e8) Fail(name, row[lead + a], std::string(key) + ".q: not a Q-value");
      t->at({c, r}, k, o, static_cast<Action>(a)) = v;
    }
  }
}

}  // namespace

std::string PolicyToYaml(const Policy& p) {
  const PolicyParams& pp = p.params;
  const MazeParams& mp = pp.maze;
  const bool agents = !p.maze.spec.movers.empty();
  std::string s = agents ? "# tacksim Q-table. Rows: [col, row, counter, obstacle, Q(left), Q(right), Q(up)], the states with a value; see docs/policy.md.\n"
                         : "# tacksim Q-table. Rows: [col, row, counter, Q(left), Q(right), Q(up)]; see docs/policy.md.\n";
  s += "format: tacksim-qtable\nversion: " + std::to_string(agents ? kPolicyFormatVersion : 1) + "\n";
  s += "maze_hash: \"" + p.maze.spec.Hash() + "\"\n";
  s += "mode: " + std::string(agents ? "moving" : p.maze.has_block ? "c2f" : "coarse") + "\n";
  s += "maze:\n  cols: " + std::to_string(mp.cols) + "\n  rows: " + std::to_string(mp.rows) +
       "\n  border_cols: " + std::to_string(mp.border_cols) + "\n  max_tacks: " + std::to_string(mp.max_tacks) +
       "\n  max_tacks_fine: " + std::to_string(mp.max_tacks_fine) + "\n  goal_rewards: [";
  for (size_t i = 0; i < mp.goal_rewards.size(); ++i) s += (i ? ", " : "") + FormatDouble(mp.goal_rewards[i]);
  s += "]\n  start_cell: [" + std::to_string(p.maze.start.col) + ", " + std::to_string(p.maze.start.row) + "]\n";
  s += "  goal_cell: [" + std::to_string(p.maze.goal.col) + ", " + std::to_string(p.maze.goal.row) + "]\n";
  if (p.maze.has_block) {
    s += "  block_origin: [" + std::to_string(p.maze.block_origin.col) + ", " + std::to_string(p.maze.block_origin.row) +
         "]\n  block_size: [" + std::to_string(p.maze.block_cols) + ", " + std::to_string(p.maze.block_rows) + "]\n";
  }
  s += "training: {alpha: " + FormatDouble(pp.alpha) + ", gamma: " + FormatDouble(pp.gamma) + ", greedy: " + FormatDouble(pp.greedy) +
       ", episodes: " + std::to_string(pp.episodes) + ", seed: " + std::to_string(pp.seed) + "}\n";
  s += "coarse:\n  cols: " + std::to_string(p.coarse.cols()) + "\n  rows: " + std::to_string(p.coarse.rows()) +
       "\n  counters: " + std::to_string(p.coarse.counters()) + (agents ? "\n  obstacles: " + std::to_string(p.coarse.obstacles()) : "") +
       "\n  q:\n";
  WriteTable(p.coarse, &s);
  if (!p.fine.empty()) {
    s += "fine:\n  cols: " + std::to_string(p.fine.cols()) + "\n  rows: " + std::to_string(p.fine.rows()) +
         "\n  counters: " + std::to_string(p.fine.counters()) + (agents ? "\n  obstacles: " + std::to_string(p.fine.obstacles()) : "") +
         "\n  q:\n";
    WriteTable(p.fine, &s);
  }
  return s;
}

Policy PolicyFromYaml(const std::string& text, const std::string& name, const Maze& m) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    ThrowInputError(Where(name, e.mark.line + 1, e.mark.column + 1), "", "syntax error: " + e.msg);
  }
  try {
    if (!root.IsMap() || root["format"].as<std::string>("") != "tacksim-qtable")
      Fail(name, root, "not a tacksim Q-table (format: tacksim-qtable)");
    // version 1 holds a table without obstacle agents, version 2 one with them (its rows have
    // the obstacle feature); a maze reads the version its kind is written in.
    const int version = m.spec.movers.empty() ? 1 : kPolicyFormatVersion;
    if (root["version"].as<int>(-1) != version)
      Fail(name, root["version"], "format version " + Quoted(root["version"].as<std::string>("?")) + ", this scene's table is version " +
                                      std::to_string(version) + (version == 1 ? " (no obstacle agents)" : " (obstacle agents)"));
    const std::string hash = root["maze_hash"].as<std::string>("");
    if (hash != m.spec.Hash())
      Fail(name, root["maze_hash"], "trained for another scene (maze hash " + Quoted(hash) + ", this scene's is " +
                                        m.spec.Hash() + "): retrain it with tacksim train");
    PolicyParams pp;
    pp.mode = !m.spec.movers.empty() ? PolicyMode::kMoving : m.has_block ? PolicyMode::kCoarseToFine : PolicyMode::kCoarse;
    pp.cell_time_s = m.spec.cell_time_s;
    pp.cell_time_spread = m.spec.cell_time_spread;
    pp.maze = m.spec.maze;
    const YAML::Node tr = root["training"];
    pp.alpha = tr["alpha"].as<double>(pp.alpha);
    pp.gamma = tr["gamma"].as<double>(pp.gamma);
    pp.greedy = tr["greedy"].as<double>(pp.greedy);
    pp.episodes = tr["episodes"].as<int>(pp.episodes);
    pp.seed = tr["seed"].as<int>(pp.seed);
    Policy p = MakePolicy(m, pp);
    ReadTable(root, name, "coarse", &p.coarse);
    if (m.has_block) ReadTable(root, name, "fine", &p.fine);
    return p;
  } catch (const YAML::Exception& e) {
    throw InputError(name + ": malformed Q-table: " + e.what());
  }
}

std::string PolicyToCsv(const Policy& p) {
  const bool agents = !p.maze.spec.movers.empty();
  // with agents: the nearest one's offset in coarse cells (empty when far) and motion, for the
  // states with a value.
  std::string s = agents ? "stage,col,row,counter,obstacle_dx,obstacle_dy,obstacle_motion,action,q\n" : "stage,col,row,counter,action,q\n";
  for (const bool fine : {false, true}) {
    const QTable& t = fine ? p.fine : p.coarse;
    if (t.empty()) continue;
    const int max_tacks = fine ? p.params.maze.max_tacks_fine : p.params.maze.max_tacks;
    for (int r = 0; r < t.rows(); ++r) {
      for (int c = 0; c < t.cols(); ++c) {
        for (int k = 0; k < t.counters(); ++k) {
          const std::array<bool, kActionCount> ok = Allowed(k, max_tacks);
          for (int o = 0; o < t.obstacles(); ++o) {
            std::string obstacle;
            if (agents) {
              bool any = false;
              for (int a = 0; a < kActionCount; ++a) any = any || (ok[a] && t.at({c, r}, k, o, static_cast<Action>(a)) != 0.0);
              if (!any) continue;
              int dx = 0, dy = 0;
              obstacle = FeatureOffset(o, &dx, &dy) ? std::to_string(dx) + "," + std::to_string(dy) + "," : ",,";
              obstacle += std::string(DirectionName(FeatureDirection(o))) + ",";
            }
            for (int a = 0; a < kActionCount; ++a) {
              if (!ok[a]) continue;
              s += std::string(fine ? "fine," : "coarse,") + std::to_string(c) + "," + std::to_string(r) + "," +
                   std::to_string(k) + "," + obstacle + ActionName(static_cast<Action>(a)) + "," +
                   FormatDouble(t.at({c, r}, k, o, static_cast<Action>(a))) + "\n";
            }
          }
        }
      }
    }
  }
  return s;
}

std::string ShowPolicy(const Policy& p, const GreedyPath& path) {
  const Maze& m = p.maze;
  std::set<std::pair<int, int>> coarse_path, fine_path;
  for (const State& s : path.states) (s.fine ? fine_path : coarse_path).insert({s.cell.col, s.cell.row});
  // one character a cell, the goal row on top.
  const auto glyph = [&](const CellInfo& info, bool on_path, bool is_start, bool is_goal) {
    if (is_start) return 'S';
    if (on_path) return info.terminal ? (info.kind == CellKind::kGoalRow ? '@' : '!') : '*';
    switch (info.kind) {
      case CellKind::kBoundary: return '|';
      case CellKind::kObstacle: return 'X';
      case CellKind::kGoalRow: return is_goal ? 'G' : 'g';
      case CellKind::kFree: break;
    }
    return '.';
  };
  std::string s = "coarse maze (" + std::to_string(m.coarse.cols) + " x " + std::to_string(m.coarse.rows) +
                  ", goal row on top; the fine block is drawn as #):\n";
  const State start = StartState(m);
  for (int r = m.coarse.rows - 1; r >= 0; --r) {
    s += r < 10 ? " " : "";
    s += std::to_string(r) + " ";
    for (int c = 0; c < m.coarse.cols; ++c) {
      const Cell cell{c, r};
      char g = glyph(m.CoarseInfo(cell), coarse_path.count({c, r}) > 0, !start.fine && start.cell == cell, cell == m.goal);
      if (m.InBlock(cell) && g == '.') g = '#';
      s += g;
      s += ' ';
    }
    s += "\n";
  }
  if (m.has_block) {
    s += "fine block (" + std::to_string(m.fine.cols) + " x " + std::to_string(m.fine.rows) + ", coarse cells " +
         std::to_string(m.block_origin.col) + ".." + std::to_string(m.block_origin.col + m.block_cols - 1) + " x " +
         std::to_string(m.block_origin.row) + ".." + std::to_string(m.block_origin.row + m.block_rows - 1) + "):\n";
    for (int r = m.fine.rows - 1; r >= 0; --r) {
      s += "   ";
      for (int c = 0; c < m.fine.cols; ++c) {
        s += glyph(m.FineInfo({c, r}), fine_path.count({c, r}) > 0, false, false);
        s += ' ';
      }
      s += "\n";
    }
  }
  s += "greedy path: " + std::to_string(path.actions.size()) + " moves, ends " + MazeOutcomeName(path.outcome) + ":";
  for (Action a : path.actions) s += std::string(" ") + ActionName(a)[0];
  s += "\nlegend: S start, * path, @ path ends in the goal row, ! path ends on a -1 cell, X obstacle, | border,\n"
       "        G goal cell, g goal row, # fine block\n";
  return s;
}

}  // namespace tacksim
