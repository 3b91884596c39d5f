#include "cli/app.h"

#include <algorithm>
#include <string>
#include <vector>

#include "base/format.h"
#include "base/suggest.h"
#include "cli/flags.h"
#include "tacksim_version.h"

namespace tacksim {
namespace {

// a parse error's line: an unknown command named as such, anything else as CLI11 says it.
int ParseFailure(const CLI::App& app, const CLI::ParseError& e, int argc, const char* const* argv, std::ostream& err) {
  const std::string first = argc > 1 ? argv[1] : "";
  bool known = false;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    known |= sub->get_name() == first;
  if (!first.empty() && first[0] != '-' && !known) {
    err << OneLine("tacksim: unknown command '" + first + "' (see tacksim --help)") << "\n";
    return kExitBadInput;
  }
  // a mistyped flag: the nearest the subcommand has.
  std::string hint;
  std::vector<std::string> flags;
  if (known)
    for (const CLI::Option* o : app.get_subcommand(first)->get_options())
      for (const std::string& n : o->get_lnames()) flags.push_back("--" + n);
  for (int i = 2; i < argc && !flags.empty() && hint.empty(); ++i) {
    const std::string arg = std::string(argv[i]).substr(0, std::string(argv[i]).find('='));
    if (arg.rfind("--", 0) != 0 || std::find(flags.begin(), flags.end(), arg) != flags.end()) continue;
    const std::string near = ClosestMatch(arg, flags);
    if (!near.empty()) hint = "; did you mean " + near + " for " + arg + "?";
  }
  const std::string help = known ? "tacksim " + first + " --help" : "tacksim --help";
  err << OneLine("tacksim: " + std::string(e.what()) + hint + " (see " + help + ")") << "\n";
  return kExitBadInput;
}

}  // namespace

std::unique_ptr<CommandLine> MakeCommandLine() {
  auto cl = std::make_unique<CommandLine>();
  CLI::App& app = cl->app;
  app.set_version_flag("--version", std::string("tacksim ") + TACKSIM_VERSION);
  app.require_subcommand(1);
  app.failure_message(CLI::FailureMessage::simple);
  cl->commands = {AddHoldCommand(app),  AddTrainCommand(app), AddRunCommand(app),   AddRenderCommand(app),
                  AddPolarCommand(app), AddBatchCommand(app), AddSweepCommand(app), AddSuiteCommand(app), AddFleetCommand(app), AddMergeCommand(app),
                  AddPlotCommand(app),  AddCompareCommand(app), AddReplayCommand(app), AddValidateCommand(app),
                  AddFitCommand(app), AddKeysCommand(app), AddServeCommand(app)};
  for (const Command& c : cl->commands) {
    AddFlagRanges(c.app);
    AddSearchPathOption(c.app, &cl->search_path);
  }
  return cl;
}

int ParseCommandLine(CommandLine& cl, int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  try {
    cl.app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return cl.app.exit(e, out, err);
  } catch (const CLI::CallForAllHelp& e) {
    return cl.app.exit(e, out, err);
  } catch (const CLI::CallForVersion& e) {
    return cl.app.exit(e, out, err);
  } catch (const CLI::ParseError& e) {
    return ParseFailure(cl.app, e, argc, argv, err);
  }
  return -1;
}

}  // namespace tacksim
