#pragma once
// the command line of tacksim: every subcommand registered on one CLI11 app, parsed without
// running anything (what main does first, and what the command-line fuzzer does alone).

#include <CLI/CLI.hpp>

#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "cli/commands.h"

namespace tacksim {

/// The app with every subcommand and its flags (ranges and output checks included).
struct CommandLine {
  CLI::App app{"tacksim: an indoor autonomous-sailboat testbed on Bullet physics.\n"
               "Scenes are YAML files (see scenes/ and docs/); outputs are CSV and JSON, pictures PNG, videos MP4.\n"
               "Every subcommand has --help; bad input exits 2 naming the file, line and key.",
               "tacksim"};
  std::vector<Command> commands;
  std::vector<std::string> search_path;  ///< --search-path of the parsed subcommand
};

std::unique_ptr<CommandLine> MakeCommandLine();

/// Parses argv into `cl`. Returns -1 when a subcommand is to run (the one whose app parsed),
/// else the exit status: 0 after --help or --version (printed to `out`), 2 after a parse error
/// (one line on `err`, with the nearest flag or command when one is close).
int ParseCommandLine(CommandLine& cl, int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace tacksim
