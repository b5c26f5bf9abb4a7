#pragma once
// `pinnpc reproduce` and `pinnpc reproduce merge` (docs/reproduce.md): the paper's experiments
// of a campaign file, resumable and shardable, and the report built from their runs.
//
//   DIR/campaign.yaml, DIR/campaign.json   the campaign file's text; its name, the PINN model used
//   DIR/model/                             --retrain: dataset.h5, model.h5 (+ logs of datagen, train)
//   DIR/runs/NAME/                         one run each (seed K ≥ 2: DIR/runs/seedK/LABEL/CASE) (scenario.yaml, log.csv | identification.csv,
//                                          metrics.json, pinnpc.log; the video run's video.mp4)
//   DIR/metrics.json                       campaign, runs, claims (docs/outputs.md); `complete`
//   DIR/report.md, report.html, figures/   by the report script, once every run is present
//   DIR/video/FILE.mp4                     the rendered run
//
// Every file is written atomically; a run folder appears complete or not at all. Bad input
// (the campaign file, options, shard folders) throws InputError before any run; a run that
// fails does not stop the others, and the command then returns 1 without a report.
#include <filesystem>
#include <string>
#include <vector>

#include "common/shard.hpp"

namespace pinnpc::experiments {

struct ReportTools {
  std::string python = "/usr/bin/python3";  // runs the report script (needs matplotlib, h5py)
  std::string script;                       // scripts/reproduce_report.py
  std::string command;                      // the command line, quoted in the report
  bool progress = true;                     // progress line of the runs on stderr
};

struct ReproduceOptions {
  std::string config;                 // the campaign file
  std::filesystem::path out;          // DIR
  int jobs = 1;                       // runs at a time, in [1, 256] (the CLI's default: the hardware's concurrency)
  Shard shard;                        // this invocation runs every count-th run from index on
  int seeds = 1;                      // --seeds: runs per controller × case, in [1, 100] (docs/reproduce.md "Seeds")
  bool retrain = false;               // datagen + train (the campaign's `retrain` configs) first; with
                                      // seeds, one model per seed (`pinnpc train --seed K`)
  std::string model;                  // --model: the PINN of opi-pinnpc controllers that name none; empty:
                                      // the campaign robot's, else default_model (campaign_default_model)
  std::string default_model;          // models/pinn/kirin-default.h5 as found
  std::string pinnpc;                 // the binary the runs execute (this one)
  bool trainer_available = false;     // this build has `pinnpc train`
  ReportTools tools;
};

// Runs the campaign's runs of the shard that are not done, then — if every run of the campaign
// is in DIR/runs — DIR/metrics.json and the report; otherwise a partial DIR/metrics.json
// (`complete: false`). Returns 0, or 1 if a run failed.
int reproduce(const ReproduceOptions& options);

struct MergeOptions {
  std::filesystem::path out;                  // DIR (may also be one of the shards)
  std::vector<std::filesystem::path> shards;  // DIR of each shard; none: DIR holds the runs already
  ReportTools tools;
};

// Copies the shards' runs into DIR/runs (each shard's campaign.yaml must be the same text) and
// builds metrics.json and the report. Throws InputError when a run of the campaign is in none of
// them or a shard's run is not the campaign's.
int merge_campaign(const MergeOptions& options);

}  // namespace pinnpc::experiments
