#pragma once
// Running a campaign over several processes with MPI (build option
// CORRIDOR_WITH_MPI), or in this process alone.
//
// Without MPI, or when the process was not started by mpirun/srun (a single
// rank), RunDistributed is RunCampaign.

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

}  // namespace corridor::montecarlo
