#pragma once
// One training run from settings to results: resolve every setting (the trainer's and the
// agent's), write the resolved config.toml, build the method, train. Shared by `train`, `demo`
// and `sweep`.
#include <filesystem>

#include "core/config.h"
#include "core/trainer/off_policy_trainer.h"

namespace skipframe {

struct PreparedRun {
  Config config;             // every key resolved: replaying it with --config gives the same run
  TrainerSettings settings;  // the trainer's part of it
};

// UsageError for unknown keys, bad values or settings that cannot run.
PreparedRun prepare_run(const Config& config);

// Writes DIR/config.toml and trains into DIR (which must exist and hold no earlier run).
TrainingSummary execute_run(const PreparedRun& run, const std::filesystem::path& dir);

}  // namespace skipframe
