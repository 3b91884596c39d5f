// the tacksim command: one subcommand per job, each with its own --help. Bad input (file, flag,
// value) prints one line and exits 2; anything else that fails exits 1. Nothing is written
// until a run has finished, and then all-or-nothing.

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "base/error.h"
#include "base/format.h"
#include "base/temps.h"
#include "cli/app.h"
#include "sim/scene_io.h"

#ifdef TACKSIM_WITH_MPI
#include <mpi.h>
#endif

namespace tacksim {
namespace {

int Main(int argc, char** argv, const MpiContext& mpi) {
  const std::unique_ptr<CommandLine> cl = MakeCommandLine();
  if (const int status = ParseCommandLine(*cl, argc, argv, std::cout, std::cerr); status >= 0) return status;
  SetSceneSearchPath(cl->search_path);
  for (const Command& c : cl->commands) {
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
    std::fprintf(stderr, "%s\n", tacksim::OneLine(e.what()).c_str());
    code = tacksim::Fail(mpi, tacksim::kExitBadInput);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", tacksim::OneLine(std::string("tacksim: ") + e.what()).c_str());
    code = tacksim::Fail(mpi, tacksim::kExitFailure);
  }
#ifdef TACKSIM_WITH_MPI
  if (launched) MPI_Finalize();
#endif
  return code;
}
