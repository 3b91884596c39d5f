#pragma once
// the subcommands of tacksim. Each Add*Command registers its flags on `app` and returns how to
// run it: parse, call one library function with values, print.

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

#include "batch/batch.h"

namespace tacksim {

constexpr int kExitBadInput = 2;
constexpr int kExitFailure = 1;

/// A registered subcommand.
struct Command {
  CLI::App* app = nullptr;
  std::function<int(const MpiContext&)> run;
  bool every_rank = false;  ///< runs on every MPI rank (batch), not on rank 0 alone
};

Command AddHoldCommand(CLI::App& app);
Command AddTrainCommand(CLI::App& app);
Command AddRunCommand(CLI::App& app);
Command AddRenderCommand(CLI::App& app);
Command AddPolarCommand(CLI::App& app);
Command AddBatchCommand(CLI::App& app);
Command AddSweepCommand(CLI::App& app);
Command AddSuiteCommand(CLI::App& app);
Command AddFleetCommand(CLI::App& app);
Command AddMergeCommand(CLI::App& app);
Command AddPlotCommand(CLI::App& app);
Command AddCompareCommand(CLI::App& app);
Command AddReplayCommand(CLI::App& app);
Command AddValidateCommand(CLI::App& app);
Command AddFitCommand(CLI::App& app);
Command AddKeysCommand(CLI::App& app);
Command AddServeCommand(CLI::App& app);

}  // namespace tacksim
