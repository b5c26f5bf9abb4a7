#pragma once
// `pinnpc adopt --robot R.xml --out DIR` (docs/adopt.md): from a model file to a robot a user can
// run. Stages, each resumable (a stage whose result file exists is kept; a run folder is complete
// or absent, as in `pinnpc reproduce`):
//
//   1 survey     DIR/survey.json        the robot measured: mass, legs, keyframe, foot compliance,
//                                       torque headroom standing, the largest standing payload
//   2 calibrate  DIR/calibration.json   the estimator's contact model and covariances from its own
//                                       stance data                          → map `estimator`
//   3 bound      DIR/bound.json         the largest payload it trots with under its motor limits
//                                       (OPI + cMPC, payloads stepped up until a run falls)
//   4 data       DIR/data/              robot-scaled datagen config, dataset.h5, labels.json (the
//                                       identified payloads against the truth; a biased dataset is
//                                       refused with its figures)
//   5 train      DIR/data/model.h5      the PINN (configs/pinn/trot.yaml's recipe, the robot's
//                                       payload box) → <stem>.pinn.h5 beside the MJCF, map `pinn`
//   6 tune       DIR/tune.json          every controller, the same budget, on the robot-scaled
//                                       tuning cases (docs/tuning.md's protocol) → map `tuned_gains`
//   7 evaluate   DIR/evaluation.json    every controller on the 13 evaluation cases (disjoint from
//                                       the tuning cases), the default estimator kf and the truth;
//                                       with --seeds N, seeds 2…N with kf too (their PINNs trained
//                                       in stage 5 as <stem>.pinn-seedK.h5) and the intervals
//   8 report     DIR/metrics.json, report.md, report.html, figures/, video/
//
// The robot's map `<stem>.robot.yaml` beside the MJCF is where the results go: the first stage
// keeps the old map as `<stem>.robot.yaml.bak` (`.bak.1`, … if one exists) and writes a fresh map
// with the old one's names and payload box (no tuned gains, calibration or PINN, so that nothing
// of an earlier adoption biases this one); every later stage adds its result. Afterwards a scenario
// that names the robot gets its calibration, tuned gains and PINN by default.
//
// Bad input (the robot, options) throws InputError before any stage; a failed stage throws
// std::runtime_error naming the stage (the CLI's exit code 1) and leaves the completed stages.
#include <filesystem>
#include <string>
#include <vector>

#include "common/shard.hpp"

namespace pinnpc::experiments {

struct AdoptOptions {
  std::string robot;                 // MJCF of the robot
  std::filesystem::path out;         // DIR
  int jobs = 1;                      // runs (and datagen threads) at a time, in [1, 256]
  int budget = 12;                   // tuning evaluations (each: every tuning case) per controller, ≥ 1
  bool quick = false;                // a small dataset and training, budget 3 unless given, trots of 6 s
  int seeds = 1;                     // evaluation seeds, in [1, 20]: seed K ≥ 2 trains the chosen PINN recipe with
                                     // training seed K and evaluates every controller with kf and scenario seed K
  Shard shard;                       // tune and evaluate the controllers i, i + n, … only (docs/adopt.md)
  std::string stop_after;            // "": every stage; else the last stage to run (survey … evaluate)
  std::string pinnpc;                // the binary the runs execute (this one)
  bool trainer_available = false;    // this build has `pinnpc train`
  std::string python = "/usr/bin/python3";
  std::string report_script;         // scripts/adopt_report.py as found
  std::string command;               // the command line, quoted in the report
  bool progress = true;              // progress lines on stderr
  bool video = true;                 // render the report's video
};

// The stages' names in order.
const std::vector<std::string>& adopt_stages();

// Runs the stages not done yet (of this shard) and returns 0.
int adopt(const AdoptOptions& options);

}  // namespace pinnpc::experiments
