#pragma once
// Running a campaign over several processes with MPI (build option
// CORRIDOR_WITH_MPI), or in this process alone.
//
// Without MPI, or when the process was not started by mpirun/srun (a single
// rank), RunDistributed is RunCampaign.

#include <functional>

#include "montecarlo/runner.h"

namespace corridor::montecarlo {

struct DistributedResult {
  RunResult result;        // meaningful on the rank that reports (rank 0)
  bool report = true;      // false on ranks other than 0: they print nothing
  int exit_code_hint = 0;  // the exit code for ranks that do not report
  int ranks = 1;
};

DistributedResult RunDistributed(const CampaignConfig& config, const RunOptions& options);

// True when this build has MPI support.
bool MpiAvailable();

// Reads one environment variable (nullptr when unset); std::getenv in use.
using EnvironmentLookup = std::function<const char*(const char*)>;

// The number of processes a parallel launcher (mpirun, mpiexec, srun with
// PMI) says this process is one of, from the variables the launchers set:
// OMPI_COMM_WORLD_SIZE, PMI_SIZE, MPI_LOCALNRANKS, MV2_COMM_WORLD_SIZE
// (sizes) and OMPI_COMM_WORLD_RANK, PMI_RANK, PMIX_RANK, MV2_COMM_WORLD_RANK
// (a rank r says there are at least r + 1). 1 when none says more.
int LauncherRanks(const EnvironmentLookup& lookup);

// Throws InputError when `launcher_ranks` > 1 and this build has no MPI
// (`mpi_available` false): several independent processes would otherwise
// race on one store. The message says how to build with MPI.
void RefuseRanksWithoutMpi(int launcher_ranks, bool mpi_available);

}  // namespace corridor::montecarlo
