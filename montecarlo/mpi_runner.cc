#include "montecarlo/mpi_runner.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>

#include "core/common/error.h"

#ifdef CORRIDOR_WITH_MPI
// OpenMPI's handle macros (MPI_COMM_WORLD, MPI_BYTE, ...) are C casts.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wold-style-cast"
#pragma GCC diagnostic ignored "-Wcast-qual"
// Only the C API: the deprecated C++ bindings need another library.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#pragma GCC diagnostic pop

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstring>
#include <exception>
#include <iostream>

#include "core/common/error.h"
#include "montecarlo/nominal.h"
#include "montecarlo/writer.h"
#endif

namespace corridor::montecarlo {

int LauncherRanks(const EnvironmentLookup& lookup) {
  auto read = [&lookup](const char* name) -> long long {
    const char* text = lookup(name);
    if (text == nullptr || *text == '\0') return 0;
    char* end = nullptr;
    const long long v = std::strtoll(text, &end, 10);
    return (end != nullptr && *end == '\0' && v > 0) ? v : 0;
  };
  long long ranks = 1;
  for (const char* size :
       {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "MPI_LOCALNRANKS", "MV2_COMM_WORLD_SIZE"}) {
    ranks = std::max(ranks, read(size));
  }
  for (const char* rank :
       {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK", "MV2_COMM_WORLD_RANK"}) {
    ranks = std::max(ranks, read(rank) + 1);
  }
  return static_cast<int>(std::min<long long>(ranks, 1 << 30));
}

void RefuseRanksWithoutMpi(int launcher_ranks, bool mpi_available) {
  if (launcher_ranks <= 1 || mpi_available) return;
  throw InputError(
      "command line", 0, "",
      fmt::format("this process is one of {} ranks started by a parallel launcher (mpirun, srun), "
                  "but this corridor was built without MPI, so every rank would run the whole "
                  "campaign into the same store; build with MPI (scripts/build.sh "
                  "-DCORRIDOR_WITH_MPI=ON) or run a single process",
                  launcher_ranks));
}

#ifndef CORRIDOR_WITH_MPI

bool MpiAvailable() { return false; }

DistributedResult RunDistributed(const CampaignConfig& config, const RunOptions& options) {
  RefuseRanksWithoutMpi(LauncherRanks(std::getenv), MpiAvailable());
  DistributedResult d;
  d.result = RunCampaign(config, options);
  return d;
}

#else

bool MpiAvailable() { return true; }

namespace {

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wold-style-cast"
MPI_Comm World() { return MPI_COMM_WORLD; }
MPI_Datatype Bytes() { return MPI_BYTE; }
MPI_Datatype Int64() { return MPI_INT64_T; }
MPI_Datatype Int32() { return MPI_INT; }
#pragma GCC diagnostic pop

// Finalizes MPI when the runner initialized it.
struct MpiSession {
  MpiSession() {
    int initialized = 0;
    MPI_Initialized(&initialized);
    if (!initialized) {
      int provided = 0;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
      owned = true;
    }
    MPI_Comm_rank(World(), &rank);
    MPI_Comm_size(World(), &size);
  }
  ~MpiSession() {
    if (owned) MPI_Finalize();
  }
  bool owned = false;
  int rank = 0;
  int size = 1;
};

// What rank 0 tells every rank before the trials start.
struct Start {
  std::int64_t code = 0;  // 0 go; 1 nothing to do; 2 bad input; 3 failure
  std::int64_t planned = 0;
  std::int64_t first = 0;  // first trial to fly
};

// Appends a record as (u64 length, payload).
void AppendRecord(std::string& out, const TrialRecord& r) {
  const std::string payload = EncodeRecord(r);
  const std::uint64_t n = payload.size();
  out.append(reinterpret_cast<const char*>(&n), sizeof n);
  out += payload;
}

std::vector<TrialRecord> SplitRecords(const char* data, std::size_t size) {
  std::vector<TrialRecord> out;
  std::size_t pos = 0;
  while (pos + sizeof(std::uint64_t) <= size) {
    std::uint64_t n = 0;
    std::memcpy(&n, data + pos, sizeof n);
    pos += sizeof n;
    out.push_back(DecodeRecord(std::string(data + pos, n)));
    pos += n;
  }
  return out;
}

}  // namespace

// Trials are flown in rounds of `ranks x per_rank` consecutive indices.
// Within a round, trial k belongs to rank k mod P (round-robin, so every
// rank gets a similar mix); each rank flies its share with TBB, encodes the
// records and MPI_Gatherv sends them to rank 0, which commits the round in
// trial order through the same CampaignWriter as a single-process run. So
// memory is bounded by one round on every rank, rank 0 is the only process
// touching HDF5, and the store is identical to a single-process run's. At the
// start of each round rank 0 broadcasts whether to stop (it alone reads the
// signal flag, so every rank stops at the same round).
DistributedResult RunDistributed(const CampaignConfig& config, const RunOptions& options) {
  MpiSession mpi;
  DistributedResult d;
  d.ranks = mpi.size;
  if (mpi.size == 1) {
    d.result = RunCampaign(config, options);
    return d;
  }
  d.report = mpi.rank == 0;

  // Rank 0 validates and prepares; every rank learns the outcome.
  Start start;
  std::optional<CampaignWriter> writer;
  // Built once per process: by rank 0 before it writes anything (so that bad
  // guidance settings are an InputError before any file), by the other ranks
  // once rank 0 says the run goes ahead.
  std::unique_ptr<guidance::Guidance> guidance;
  std::exception_ptr error;
  if (mpi.rank == 0) {
    try {
      RunPlan plan = CampaignWriter::Plan(config, options);
      start.planned = plan.header.trials_planned;
      if (plan.nothing_to_do) {
        start.code = 1;
        d.result.trials_planned = plan.header.trials_planned;
        d.result.trials_stored = plan.stored_when_complete;
        d.result.complete = true;
        d.result.nothing_to_do = true;
      } else {
        // Validation before files; rank 0 also stores the nominal trajectory.
        guidance = MakeGuidance(config, config.mission);
        writer.emplace(config, options, std::move(plan));
        writer->SetNominal(NominalOf(config, *guidance));
        start.first = writer->committed();
      }
    } catch (const InputError&) {
      error = std::current_exception();
      start.code = 2;
    } catch (...) {
      error = std::current_exception();
      start.code = 3;
    }
  }
  MPI_Bcast(&start, 3, Int64(), 0, World());
  if (start.code != 0) {
    if (error) std::rethrow_exception(error);
    d.exit_code_hint = start.code == 1 ? 0 : static_cast<int>(start.code);
    return d;
  }

  if (!guidance) guidance = MakeGuidance(config, config.mission);
  const int threads = ThreadCount(options);
  const auto per_rank = static_cast<std::int64_t>(WindowOf(options, threads));
  const std::int64_t round = per_rank * mpi.size;
  tbb::task_arena arena(threads);

  std::int64_t stop = 0;
  bool stop_from_callback = false;  // rank 0: options.stop_after_commit asked to stop
  try {
    for (std::int64_t first = start.first; first < start.planned; first += round) {
      if (mpi.rank == 0) {
        stop = (stop_from_callback || (options.stop != nullptr && *options.stop != 0)) ? 1 : 0;
      }
      MPI_Bcast(&stop, 1, Int64(), 0, World());
      if (stop != 0) break;
      const std::int64_t last = std::min(start.planned, first + round);
      std::vector<std::int64_t> mine;
      for (std::int64_t k = first; k < last; ++k) {
        if (k % mpi.size == mpi.rank) mine.push_back(k);
      }
      std::vector<TrialRecord> records(mine.size());
      arena.execute([&]() {
        tbb::parallel_for(std::size_t{0}, mine.size(), [&](std::size_t i) {
          const std::int64_t k = mine[i];
          FlownTrial f = FlyTrial(config, *guidance, k, start.planned);
          const bool keep = config.retention.MayRetain(k, f.outcome.status);
          records[i] = MakeRecord(k, std::move(f.inputs), std::move(f.outcome), keep);
        });
      });
      std::string bytes;
      for (const TrialRecord& r : records) AppendRecord(bytes, r);
      records.clear();

      const int my_size = static_cast<int>(bytes.size());
      std::vector<int> sizes(static_cast<std::size_t>(mpi.size), 0);
      MPI_Gather(&my_size, 1, Int32(), sizes.data(), 1, Int32(), 0, World());
      std::vector<int> offsets(sizes.size(), 0);
      std::string all;
      if (mpi.rank == 0) {
        int total = 0;
        for (std::size_t r = 0; r < sizes.size(); ++r) {
          offsets[r] = total;
          total += sizes[r];
        }
        all.resize(static_cast<std::size_t>(total));
      }
      MPI_Gatherv(bytes.data(), my_size, Bytes(), all.data(), sizes.data(), offsets.data(), Bytes(),
                  0, World());
      if (mpi.rank == 0) {
        std::vector<TrialRecord> batch = SplitRecords(all.data(), all.size());
        std::sort(batch.begin(), batch.end(), [](const TrialRecord& a, const TrialRecord& b) {
          return a.trial_index < b.trial_index;
        });
        if (options.stop_after_commit && !stop_from_callback) {
          for (const TrialRecord& record : batch) {
            if (options.stop_after_commit(record)) {
              stop_from_callback = true;
              break;
            }
          }
        }
        writer->Commit(batch);
        writer->ShowProgress();
        writer->MaybeCheckpoint();
      }
    }
  } catch (const std::exception& e) {
    // Another rank would wait forever in the next collective: end the job.
    // Every committed trial is in the journal; --resume continues.
    std::cerr << "corridor: rank " << mpi.rank << ": run-time failure: " << e.what() << "\n";
    MPI_Abort(World(), 3);
  }

  std::int64_t code = 0;
  if (mpi.rank == 0) {
    d.result = writer->Finish(stop != 0);
    d.result.threads = threads;
    code = d.result.complete ? 0 : 1;
  }
  MPI_Bcast(&code, 1, Int64(), 0, World());
  d.exit_code_hint = code == 0 ? 0 : 3;
  return d;
}

#endif

}  // namespace corridor::montecarlo
