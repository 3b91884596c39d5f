#pragma once
// Q-table files: YAML text with a format version, the maze and training parameters, the hash of
// the scene fields the mazes came from, and every Q(s, a). A table trained for another scene is
// refused. See docs/policy.md for the layout.

#include <string>

#include "base/error.h"
#include "policy/qlearning.h"

namespace tacksim {

/// The newest format: 2, a table with obstacle agents (a table without them is still written as 1).
constexpr int kPolicyFormatVersion = 2;

/// The file's text; the same policy always gives the same bytes.
std::string PolicyToYaml(const Policy& p);

/// Reads a table for maze `m` (built from the present scene) from `text`; `name` stands for the
/// file in messages. Throws InputError (one line naming the file and line) when the format,
/// version or maze hash differ or the tables do not fit.
Policy PolicyFromYaml(const std::string& text, const std::string& name, const Maze& m);

/// `stage,col,row,counter,action,q` for every allowed action of every state.
std::string PolicyToCsv(const Policy& p);

/// The maze and the greedy path as text: the coarse maze, then the fine block.
std::string ShowPolicy(const Policy& p, const GreedyPath& path);

}  // namespace tacksim
