// the tacksim command: one subcommand per job, each with its own --help. Bad input (file, flag,
// value) prints one line and exits 2; anything else that fails exits 1. Nothing is written
// until a run has finished, and then all-or-nothing.

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/temps.h"
#include "base/suggest.h"
#include "cli/commands.h"
#include "cli/flags.h"
#include "sim/scene_io.h"
#include "tacksim_version.h"

#ifdef TACKSIM_WITH_MPI
#include <mpi.h>
#endif

namespace tacksim {
namespace {

// a parse error's line: an unknown command named as such, anything else as CLI11 says it.
int ParseFailure(const CLI::App& app, const CLI::ParseError& e, int argc, char** argv) {
  const std::string first = argc > 1 ? argv[1] : "";
  bool known = false;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    known |= sub->get_name() == first;
  if (!first.empty() && first[0] != '-' && !known) {
    std::fprintf(stderr, "tacksim: unknown command '%s' (see tacksim --help)\n", first.c_str());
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
  std::fprintf(stderr, "tacksim: %s%s (see %s)\n", e.what(), hint.c_str(), help.c_str());
  return kExitBadInput;
}

int Main(int argc, char** argv, const MpiContext& mpi) {
  CLI::App app{"tacksim: an indoor autonomous-sailboat testbed on Bullet physics.\n"
               "Scenes are YAML files (see scenes/ and docs/); outputs are CSV and JSON, pictures PNG, videos MP4.\n"
               "Every subcommand has --help; bad input exits 2 naming the file, line and key.",
               "tacksim"};
  app.set_version_flag("--version", std::string("tacksim ") + TACKSIM_VERSION);
  app.require_subcommand(1);
  app.failure_message(CLI::FailureMessage::simple);
  const std::vector<Command> commands = {
      AddHoldCommand(app),  AddTrainCommand(app), AddRunCommand(app),   AddRenderCommand(app),
      AddPolarCommand(app), AddBatchCommand(app), AddSweepCommand(app), AddMergeCommand(app),
      AddPlotCommand(app),  AddCompareCommand(app), AddReplayCommand(app), AddValidateCommand(app),
      AddFitCommand(app), AddKeysCommand(app)};
  std::vector<std::string> search_path;
  for (const Command& c : commands) {
    AddFlagRanges(c.app);
    AddSearchPathOption(c.app, &search_path);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return ParseFailure(app, e, argc, argv);
  }
  SetSceneSearchPath(search_path);
  for (const Command& c : commands) {
    if (!c.app->parsed()) continue;
    // only batch is split across ranks; the others run on rank 0.
    if (mpi.rank != 0 && !c.every_rank) return 0;
    return c.run(mpi);
  }
  return kExitBadInput;
}

// errors end the whole MPI job, or the ranks still running would wait for the one that failed.
int Fail(const MpiContext& mpi, int code) {
#ifdef TACKSIM_WITH_MPI
  if (mpi.size > 1) MPI_Abort(MPI_COMM_WORLD, code);
#else
  (void)mpi;
#endif
  return code;
}

}  // namespace
}  // namespace tacksim

int main(int argc, char** argv) {
  // first, before MPI or any thread starts: SIGINT and SIGTERM remove this run's temporary files.
  tacksim::RemoveTempsOnSignal();
  tacksim::MpiContext mpi;
#ifdef TACKSIM_WITH_MPI
  // under mpirun (or any launcher that sets the Open MPI or PMI environment) join the job;
  // a plain start stays a single process.
  const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
  if (launched) {
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &mpi.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &mpi.size);
  }
#endif
  int code;
  try {
    code = tacksim::Main(argc, argv, mpi);
  } catch (const tacksim::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    code = tacksim::Fail(mpi, tacksim::kExitBadInput);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tacksim: %s\n", e.what());
    code = tacksim::Fail(mpi, tacksim::kExitFailure);
  }
#ifdef TACKSIM_WITH_MPI
  if (launched) MPI_Finalize();
#endif
  return code;
}
