#pragma once
// `sweep --slurm`: a Slurm job array with one task per run, instead of running the runs here.
//
//   DIR/slurm/job.sbatch    the array script: task i runs the i-th line of runs.txt, resuming it
//                           when its directory holds an interrupted run, skipping it when finished
//   DIR/slurm/runs.txt      the run names, one per line, in array order
//   DIR/slurm/logs/%A_%a.out  each task's stdout and stderr (job id, array index)
// Resources per task: --cpus-per-task = the runs' run.threads, --mem and --time from the cost
// estimate (the largest run's, with a margin) unless the preset's [slurm] table sets mem or time;
// every --slurm-opt line is passed through as an #SBATCH line (partition, account, ...), and an
// option it names replaces the estimate's.
#include <filesystem>
#include <string>
#include <vector>

#include "experiments/sweep/sweep_plan.h"

namespace skipframe {

struct SlurmJob {
  std::string name;                    // --job-name
  int cpus_per_task = 1;
  std::string mem;                     // e.g. "4096M"
  std::string time;                    // D-HH:MM:SS
  std::vector<std::string> options;    // passed through: "--partition=debug", ...
};

// Resources for `runs` (those that will run): the preset's [slurm] mem/time over the estimate.
SlurmJob slurm_job_for(const std::vector<SweepRun>& runs, const Preset& preset, const std::vector<std::string>& options);

// The script's text (tested as text; see the header comment for what it does).
std::string slurm_script(const SlurmJob& job, const std::vector<SweepRun>& runs, const std::filesystem::path& out,
                         const std::filesystem::path& binary);

// Writes DIR/slurm/{job.sbatch,runs.txt} and creates DIR/slurm/logs/; returns the script's path.
std::filesystem::path write_slurm_job(const SlurmJob& job, const std::vector<SweepRun>& runs,
                                      const std::filesystem::path& out, const std::filesystem::path& binary);

// `sbatch --parsable SCRIPT`; returns the job id. UsageError when sbatch is missing or refuses.
std::string submit_slurm_job(const std::filesystem::path& script);

// Seconds as Slurm's D-HH:MM:SS.
std::string slurm_duration(double seconds);

}  // namespace skipframe
