// interlock: the command-line entry point. Subcommands live in their own files.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>

#include "engine/error.h"
#include "app/commands.h"
#include "app/stop_signals.h"
#include "study/runner/mpi_session.h"
#include "study/store/hdf5_util.h"
#include "study/version.h"

int main(int argc, char** argv) {
  // Before any thread starts (MPI's, OpenMP's, --jobs'): every thread inherits the blocked
  // SIGTERM/SIGINT, and only the stop thread takes them (app/stop_signals.h).
  interlock::cli::BlockStopSignals();
  // No raw HDF5 error stack on any path: the store turns failures into messages.
  interlock::DisableHdf5ErrorPrinting();
  // Under mpirun, ranks above 0 only run the tasks rank 0 sends (study/runner/mpi_session.h).
  interlock::MpiSession mpi(argc, argv);
  if (mpi.active() && mpi.rank() > 0) {
    interlock::cli::UnblockStopSignals();  // a worker holds no store: a signal just ends it
    mpi.ServeTasks();
    return 0;
  }
  interlock::cli::StartStopSignalThread();
  CLI::App app{
      "Interlock: finds the aggregate gradation a triaxial geogrid stabilizes best, with its own "
      "DEM engine, NLopt search and HDF5 results."};
  app.set_version_flag("--version", std::string(interlock::kVersion) + " (" +
                                        interlock::kGitRevision + ")");
  app.require_subcommand(1);
  interlock::cli::AddBenchCommand(app);
  interlock::cli::AddCacheCommand(app);
  interlock::cli::AddDemoCommand(app);
  interlock::cli::AddDescribeCommand(app);
  interlock::cli::AddMorphologyCommand(app);
  interlock::cli::AddStudyCommands(app, &mpi);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int status = app.exit(e);
    // CLI11 returns 0 for --help and --version; any other parse failure is bad input.
    return status == 0 ? 0 : interlock::cli::kExitBadInput;
  } catch (const interlock::cli::ExitCode& code) {
    return code.status;
  } catch (const interlock::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return interlock::cli::kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return interlock::cli::kExitRunFailed;
  }
  return 0;
}
