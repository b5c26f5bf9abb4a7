// The dataset generator (experiments/datagen/datagen.hpp) end to end: the quick config's layout and
// records, identified payloads against the truth, pairs against the logged transitions,
// recorded forces against the motion (SRB model), determinism over thread counts and
// shards, falls, and configuration errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>

#include "common/yaml_util.hpp"
#include "dynamics/srb_params.hpp"
#include "experiments/datagen/datagen.hpp"
#include "datagen_test_util.hpp"

using namespace pinnpc;
using namespace pinnpc::experiments;

namespace {

const std::string kQuick = std::string(PINNPC_SOURCE_DIR) + "/configs/datagen/quick.yaml";

// OPI's tolerances without sensor noise (docs/ident.md's acceptance): mass within
// 2 %, the CoM offset across gravity within 1 cm.
constexpr double kMassTolRel = 0.02;
constexpr double kOffsetTolM = 0.01;

std::string tmp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("pinnpc_test_datagen_" + name + "_" + std::to_string(::getpid()) + ".h5"))
      .string();
}

std::string file_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream f(path);
  return nlohmann::json::parse(f);
}

DatagenOptions options(const std::string& out, int threads) { return pinnpc::testing::quiet_datagen_options(out, threads); }
using pinnpc::testing::error_of;
using pinnpc::testing::remove_with_metrics;

// A standing robot (stand controller, ω̂ = truth) that the pushes excite: no MPC, fast.
DatagenConfig standing_config(double payload_kg) {
  DatagenConfig c = load_datagen_config(kQuick);
  c.instances = 3;
  c.duration = 2.0;
  c.controller.name = "stand";
  c.controller.mass_model = pinnpc::control::PayloadKnowledge::oracle;
  c.identification.method = pinnpc::control::PayloadKnowledge::oracle;
  c.payload.mass_kg = {payload_kg, payload_kg};
  c.excitation.push_force_N = {150.0, 300.0};
  c.excitation.push_margin_s = 0.3;
  return c;
}

}  // namespace

TEST(Datagen, QuickConfigLayoutRecordsPayloadEstimatesAndPairs) {
  const DatagenConfig c = load_datagen_config(kQuick);
  ASSERT_EQ(c.instances, 12);
  ASSERT_EQ(c.duration, 4.0);
  const std::string out = tmp_path("quick");
  const DatagenResult res = generate_dataset(c, options(out, 2));
  EXPECT_EQ(res.instances, 12);

  const pinn::DatasetReader rd(out);
  const pinn::DatasetHeader& h = rd.header();
  EXPECT_EQ(h.instances_total, 12);
  EXPECT_EQ(h.shard_count, 1);
  EXPECT_EQ(h.sample_rate_hz, 100.0);
  EXPECT_EQ(h.controller, "cmpc");
  EXPECT_EQ(h.identification, "opi");
  EXPECT_EQ(h.config_yaml, c.to_yaml());
  ASSERT_EQ(rd.size(), 12u);

  std::vector<std::int64_t> all;
  std::map<std::int64_t, pinn::InstanceRecord> recs;
  for (std::size_t i = 0; i < rd.size(); ++i) {
    const pinn::InstanceSummary& s = rd.summaries()[i];
    EXPECT_EQ(s.index, static_cast<std::int64_t>(i));
    EXPECT_EQ(s.samples, 400);
    // Payload truth inside the drawn ranges, ω̂ within OPI's accuracy of it.
    EXPECT_GE(s.payload_mass_kg, 25.0);
    EXPECT_LE(s.payload_mass_kg, 100.0);
    EXPECT_LE(s.payload_com_offset_m.head<2>().cwiseAbs().maxCoeff(), 0.05);
    EXPECT_EQ(s.payload_com_offset_m.z(), 0.0);
    EXPECT_NEAR(s.mass_est_kg, s.payload_mass_kg, kMassTolRel * s.payload_mass_kg) << "instance " << s.index;
    EXPECT_LT((s.offset_est_m - s.payload_com_offset_m).head<2>().norm(), kOffsetTolM) << "instance " << s.index;

    const pinn::InstanceRecord r = rd.read(i);  // read() checks sizes and finiteness
    EXPECT_GT(r.identification_time_s, 0.0);
    EXPECT_LE(r.identification_time_s, c.identification.max_time + 1e-9);
    for (std::size_t k = 1; k < r.samples(); ++k) EXPECT_NEAR(r.t[k] - r.t[k - 1], 0.01, 1e-9);
    EXPECT_NEAR(r.t[0], r.record_start_s, 1e-12);
    EXPECT_GE(r.speed_mps, 0.0);
    EXPECT_LE(r.speed_mps, 0.3);
    ASSERT_EQ(r.pushes.size(), 2u);
    for (const pinn::PushRecord& p : r.pushes) {
      EXPECT_GE(p.time_s, r.record_start_s + 0.5 - 1e-9);
      EXPECT_LE(p.time_s + p.duration_s, r.record_start_s + 3.5 + 1e-9);
      EXPECT_GE(p.force_W.norm(), 40.0 - 1e-9);
      EXPECT_LE(p.force_W.norm(), 120.0 + 1e-9);
    }
    for (std::size_t k = 0; k < r.samples(); ++k) {
      // ω̂ and ω columns: the masses; the trot's reference speed is the command.
      EXPECT_EQ(r.w_est[4 * k], r.mass_est_kg);
      EXPECT_EQ(r.w_true[4 * k], r.payload_mass_kg);
      EXPECT_NEAR(std::hypot(r.x_ref[12 * k + 6], r.x_ref[12 * k + 7]), r.speed_mps, 1e-9);
      // Planned stance: all four feet or a diagonal pair (trot).
      const auto* st = &r.stance[4 * k];
      const bool all4 = st[0] && st[1] && st[2] && st[3];
      const bool diag = (st[0] == st[3]) && (st[1] == st[2]) && (st[0] != st[1]);
      EXPECT_TRUE(all4 || diag) << "sample " << k;
      // The robot stays near its commanded height (a safe trot).
      EXPECT_NEAR(r.x[12 * k + 2], r.height_m, 0.05) << "instance " << s.index << " sample " << k;
      // Stance feet are below the base by about the height; a leg in swing at both ends of
      // an interval has no commanded force over it (a touchdown inside the interval, up to a
      // control tick off the sample grid, shows in the mean).
      for (int l = 0; l < 4; ++l) {
        const bool swing_after = k + 1 == r.samples() || r.stance[4 * (k + 1) + l] == 0;
        if (st[l]) {
          EXPECT_LT(r.r_c[12 * k + 3 * l + 2], -0.25);
        } else if (swing_after) {
          EXPECT_EQ(r.u_cmd[12 * k + 3 * l + 2], 0.0);
        }
      }
    }
    all.push_back(s.index);
    recs.emplace(s.index, r);
  }

  // Pairs reproduce the logged transitions: x(T) of pair k is the state T later.
  pinn::PairSettings ps;
  ps.window_samples = {1, 2, 3};
  ps.exclude_pushes = false;
  const pinn::TrainingPairs p = pinn::read_pairs(rd, all, ps);
  ASSERT_EQ(p.size(), 12u * (399u + 398u + 397u));
  for (std::size_t i = 0; i < p.size(); ++i) {
    const pinn::InstanceRecord& r = recs.at(p.instance[i]);
    const auto k0 = static_cast<std::size_t>(p.k0[i]);
    const auto k = static_cast<std::size_t>(std::lround(p.T[i] / 0.01));
    ASSERT_NEAR(r.t[k0 + k] - r.t[k0], p.T[i], 1e-9);
    for (int j = 0; j < 12; ++j) {
      ASSERT_EQ(p.x0[12 * i + j], r.x[12 * k0 + j]);
      ASSERT_EQ(p.xT[12 * i + j], r.x[12 * (k0 + k) + j]);
    }
  }
  // Excluding pushes drops exactly the windows that overlap one.
  ps.exclude_pushes = true;
  const pinn::TrainingPairs q = pinn::read_pairs(rd, all, ps);
  EXPECT_LT(q.size(), p.size());
  EXPECT_GT(q.size(), p.size() * 8 / 10);
  for (std::size_t i = 0; i < q.size(); ++i) {
    const pinn::InstanceRecord& r = recs.at(q.instance[i]);
    const double t0 = r.t[static_cast<std::size_t>(q.k0[i])];
    for (const pinn::PushRecord& push : r.pushes)
      ASSERT_FALSE(t0 < push.time_s + push.duration_s && push.time_s < t0 + q.T[i] - 1e-9);
  }

  // The metrics beside the file.
  const nlohmann::json m = read_json(metrics_path(out, ""));
  EXPECT_EQ(m["instances"], 12);
  EXPECT_EQ(m["samples_per_instance"], 400);
  EXPECT_EQ(m["threads"], 2);
  EXPECT_EQ(m["replaced"].get<std::int64_t>(), res.replaced);
  EXPECT_EQ(m["fallen_attempts"].size(), static_cast<std::size_t>(res.replaced));
  EXPECT_EQ(m["per_instance"].size(), 12u);
  EXPECT_GT(m["instance_realtime_factor"]["median"].get<double>(), 0.0);
  EXPECT_LE(m["max_abs_mass_error_kg"].get<double>(), kMassTolRel * 100.0);
  remove_with_metrics(out);
}

TEST(Datagen, ByteIdenticalForAnyThreadCountAndShardsMergeToTheSameFile) {
  DatagenConfig c = load_datagen_config(kQuick);
  c.instances = 3;
  c.duration = 1.0;
  c.excitation.push_margin_s = 0.25;
  const std::string one = tmp_path("t1"), two = tmp_path("t2"), s0 = tmp_path("s0"), s1 = tmp_path("s1"),
                    merged = tmp_path("merged");
  generate_dataset(c, options(one, 1));
  generate_dataset(c, options(two, 2));
  const std::string bytes = file_bytes(one);
  ASSERT_GT(bytes.size(), 10000u);
  EXPECT_TRUE(bytes == file_bytes(two)) << "1 and 2 threads gave different files";

  DatagenOptions o0 = options(s0, 2), o1 = options(s1, 1);
  o0.shard = parse_shard("0/2");
  o1.shard = parse_shard("1/2");
  generate_dataset(c, o0);
  generate_dataset(c, o1);
  EXPECT_EQ(pinn::DatasetReader(s0).size(), 2u);  // instances 0 and 2
  EXPECT_EQ(pinn::DatasetReader(s1).size(), 1u);  // instance 1
  EXPECT_FALSE(file_bytes(s0) == bytes);
  const nlohmann::json j = merge_datasets({s1, s0}, merged);
  EXPECT_EQ(j["instances"], 3);
  EXPECT_TRUE(file_bytes(merged) == bytes) << "merged shards differ from the unsharded file";

  EXPECT_NE(error_of([&] { merge_datasets({s0}, merged); }).find("expected all 3 instances of the run, missing 1 (1)"),
            std::string::npos);
  EXPECT_NE(error_of([&] { merge_datasets({s0, s0}, merged); }).find("expected each shard once"), std::string::npos);
  DatagenConfig other = c;
  other.seed = 2;
  const std::string foreign = tmp_path("seed2");
  DatagenOptions of = options(foreign, 1);
  of.shard = parse_shard("1/2");
  generate_dataset(other, of);
  EXPECT_NE(error_of([&] { merge_datasets({s0, foreign}, merged); }).find("expected the same config as"),
            std::string::npos);
  EXPECT_TRUE(file_bytes(merged) == bytes);  // failed merges leave the earlier output alone
  for (const auto& f : {one, two, s0, s1, merged, foreign}) remove_with_metrics(f);
}

TEST(Datagen, RecordedForcesExplainTheMotionThroughTheSrbModel) {
  // Standing without payload, pushed: the SRB model (exact rigid body with the gyroscopic
  // term) driven by the recorded contact forces must predict the recorded states. This ties
  // the per-interval means (forces over [t_k, t_k+1)) to the states at the sample ticks.
  const DatagenConfig c = standing_config(0.0);
  const std::string out = tmp_path("srb");
  generate_dataset(c, options(out, 2));
  const pinn::DatasetReader rd(out);
  sim::Simulator simulator(c.robot_path);
  dynamics::SrbParams params = dynamics::srb_params_from_robot(simulator.description());
  params.gyroscopic = true;
  const dynamics::SrbModel model(params);
  const auto residual = [&](pinn::PairHold hold) {
    pinn::PairSettings ps;
    ps.window_samples = {3};
    ps.input = pinn::PairInput::measured;
    ps.hold = hold;
    const pinn::PairResidual r = pinn::pair_model_residual(pinn::read_pairs(rd, {0, 1, 2}, ps), model);
    EXPECT_GT(r.pairs, 3u * 150u);
    return Eigen::Vector2d(r.rms_error[2] / r.rms_change[2], r.rms_error[3] / r.rms_change[3]);  // v, ω relative
  };
  const Eigen::Vector2d mean = residual(pinn::PairHold::mean), start = residual(pinn::PairHold::start);
  std::printf("T = 0.03 s, relative SRB residual: mean hold v %.3f ω %.3f, start hold v %.3f ω %.3f\n", mean[0],
              mean[1], start[0], start[1]);
  EXPECT_LT(mean[0], 0.1);
  EXPECT_LT(mean[1], 0.3);
  EXPECT_LT(mean[0], 0.5 * start[0]);  // the window mean is the impulse-equivalent constant force
  remove_with_metrics(out);
}

// With a heavy payload the paper's model (payload inertia neglected) misses the rotation
// that pushes cause; the composite body of robot and payload (docs/dynamics.md) explains
// most of it.
TEST(Datagen, CompositePayloadModelExplainsTheRotationOfAHeavyPayload) {
  DatagenConfig c = standing_config(100.0);
  c.payload.com_offset_xy_m = {0.04, 0.04};
  const std::string out = tmp_path("srb_heavy");
  generate_dataset(c, options(out, 2));
  const pinn::DatasetReader rd(out);
  sim::Simulator simulator(c.robot_path);
  dynamics::SrbParams params = dynamics::srb_params_from_robot(simulator.description());
  params.gyroscopic = true;  // the rigid body exactly, as the zero-payload test above
  const dynamics::SrbModel model(params);
  dynamics::PayloadPhysics composite;
  composite.model = dynamics::PayloadModel::composite;
  composite.inertia_per_kg = dynamics::box_inertia_per_kg(sim::default_payload_box_size());
  pinn::PairSettings ps;
  ps.window_samples = {3};
  ps.input = pinn::PairInput::measured;
  const auto pairs = pinn::read_pairs(rd, {0, 1, 2}, ps);
  const pinn::PairResidual paper = pinn::pair_model_residual(pairs, model);
  const pinn::PairResidual comp = pinn::pair_model_residual(pairs, model, composite);
  const double rel_paper = paper.rms_error[3] / paper.rms_change[3], rel_comp = comp.rms_error[3] / comp.rms_change[3];
  std::printf("T = 0.03 s, 100 kg payload, relative ω residual: paper %.3f, composite %.3f\n", rel_paper, rel_comp);
  // Measured: paper 1.83 (worse than predicting no change), composite 0.305 (0.139 for the
  // robot without payload in the test above; the rest: legs and feet that still move).
  EXPECT_LT(rel_comp, 0.5 * rel_paper);
  EXPECT_LT(rel_comp, 1.0);
  remove_with_metrics(out);
}

// The payload labels of another robot than Kirin: the identification phase runs with the
// settings fitted to the robot (as `pinnpc identify` and the controllers' phases do), so the
// labels are within OPI's accuracy there too (with Kirin's thresholds and stand gains the
// 12.45 kg revolute robot's labels were 3.4-4.6 kg high).
TEST(Datagen, LabelsOfAnotherRobotAreWithinTheIdentificationsAccuracy) {
  DatagenConfig c = load_datagen_config(std::string(PINNPC_SOURCE_DIR) + "/configs/datagen/robots/revolute.yaml");
  c.instances = 4;
  c.duration = 0.5;
  c.excitation.pushes = 0;
  const std::string out = tmp_path("revolute_labels");
  generate_dataset(c, options(out, 2));
  const pinn::DatasetReader rd(out);
  ASSERT_EQ(rd.size(), 4u);
  const double offset_tol = kOffsetTolM * 0.30 / 0.38;  // the robot's standing height against Kirin's
  for (const pinn::InstanceSummary& s : rd.summaries()) {
    EXPECT_NEAR(s.mass_est_kg, s.payload_mass_kg, kMassTolRel * s.payload_mass_kg) << "instance " << s.index;
    EXPECT_LT((s.offset_est_m - s.payload_com_offset_m).head<2>().norm(), offset_tol) << "instance " << s.index;
  }
  remove_with_metrics(out);
}

TEST(Datagen, FallenAttemptsAreLoggedAndReplacedNeverKept) {
  // Pushes of up to 3 kN for 0.2–0.3 s topple a standing robot for some draws and not others.
  DatagenConfig c = standing_config(50.0);
  c.instances = 6;
  c.duration = 1.0;
  c.excitation.pushes = 1;
  c.excitation.push_force_N = {0.0, 3000.0};
  c.excitation.push_duration_s = {0.2, 0.3};
  c.excitation.push_margin_s = 0.1;
  c.max_attempts = 20;
  const std::string out = tmp_path("falls");
  const DatagenResult res = generate_dataset(c, options(out, 2));
  const nlohmann::json m = read_json(metrics_path(out, ""));
  ASSERT_GT(res.replaced, 0) << "no draw fell: the test does not exercise replacement";
  EXPECT_EQ(m["fallen_attempts"].size(), static_cast<std::size_t>(res.replaced));

  const pinn::DatasetReader rd(out);
  std::int64_t attempts = 0;
  for (std::size_t i = 0; i < rd.size(); ++i) {
    const pinn::InstanceRecord r = rd.read(i);
    attempts += r.attempt;
    std::int64_t fallen_of_this = 0;
    for (const auto& f : m["fallen_attempts"])
      if (f["index"] == r.index) {
        ++fallen_of_this;
        EXPECT_LT(f["attempt"].get<std::int64_t>(), r.attempt);
        EXPECT_EQ(f["phase"], "locomotion");
      }
    EXPECT_EQ(fallen_of_this, r.attempt) << "instance " << r.index;
    // The kept attempt did not fall: its whole record is above the fall height.
    for (std::size_t k = 0; k < r.samples(); ++k)
      EXPECT_GT(r.x[12 * k + 2], c.fall.height_fraction * r.height_m);
    // A replacement keeps the payload draw (uniform payloads), not the excitation.
    EXPECT_EQ(r.payload_mass_kg, 50.0);
  }
  EXPECT_EQ(attempts, res.replaced);

  // An instance that falls in every attempt stops the run; nothing is written.
  c.max_attempts = 1;
  c.excitation.push_force_N = {4000.0, 5000.0};
  const std::string none = tmp_path("allfall");
  EXPECT_NE(error_of([&] { generate_dataset(c, options(none, 2)); }).find("fell in all 1 attempts"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(none));
  EXPECT_FALSE(std::filesystem::exists(metrics_path(none, "")));
  remove_with_metrics(out);
}

TEST(Datagen, DrawsDependOnlyOnSeedIndexAndAttempt) {
  const DatagenConfig c = load_datagen_config(kQuick);
  const InstanceDraw a = draw_instance(c, 5, 0), b = draw_instance(c, 5, 0), r = draw_instance(c, 5, 1),
                     o = draw_instance(c, 6, 0);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.speed, b.speed);
  EXPECT_EQ(a.pushes[1].force_W, b.pushes[1].force_W);
  EXPECT_EQ(r.payload.mass_kg, a.payload.mass_kg);  // replacement: same payload
  EXPECT_EQ(r.payload.com_offset_B, a.payload.com_offset_B);
  EXPECT_NE(r.seed, a.seed);  // new excitation
  EXPECT_NE(r.speed, a.speed);
  EXPECT_NE(o.payload.mass_kg, a.payload.mass_kg);
  // Uniform payloads: over 2000 draws the mean and spread are those of U[25, 100].
  double sum = 0.0, sq = 0.0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const double m = draw_instance(c, i, 0).payload.mass_kg;
    ASSERT_GE(m, 25.0);
    ASSERT_LT(m, 100.0);
    sum += m;
    sq += m * m;
  }
  const double mean = sum / n, var = sq / n - mean * mean;
  EXPECT_NEAR(mean, 62.5, 3.0 * 75.0 / std::sqrt(12.0 * n) + 0.1);
  EXPECT_NEAR(std::sqrt(var), 75.0 / std::sqrt(12.0), 1.0);
}

TEST(Datagen, ConfigAndOptionErrorsNameTheFileAndKey) {
  const std::string base = file_bytes(kQuick);
  const std::string dir = std::filesystem::path(kQuick).parent_path().string();
  const auto parse = [&](const std::string& from, const std::string& to) {
    std::string text = base;
    const auto pos = text.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    text.replace(pos, from.size(), to);
    return error_of([&] { parse_datagen_config(ConfigNode::from_string(text, dir + "/bad.yaml")); });
  };
  const std::string f = dir + "/bad.yaml: ";
  EXPECT_EQ(parse("instances: 12", "instances: 0"), f + "instances: expected a count in [1, 100000], got 0");
  EXPECT_EQ(parse("mass: [25.0, 100.0]", "mass: [100.0, 25.0]"),
            f + "payload.mass: expected [lo, hi] with lo <= hi, got [100, 25]");
  EXPECT_EQ(parse("mass: [25.0, 100.0]", "mass: [25.0, 300.0]"),
            f + "payload.mass: expected a range inside [0, 225], got [25, 300]");
  EXPECT_EQ(parse("method: opi", "method: guess"), f + "identification.method: expected one of opi | truth, got 'guess'");
  EXPECT_EQ(parse("mass_model: estimate", "mass_model: psychic"),
            f + "controller.mass_model: expected one of nominal | estimate | true, got 'psychic'");
  EXPECT_EQ(parse("mass_model: estimate", "mass_model: estimate, defaults: best"),
            f + "controller.defaults: expected one of recording | tuned, got 'best'");
  {
    std::string text = base;
    text.replace(text.find("mass_model: estimate"), 20, "mass_model: estimate, defaults: tuned");
    EXPECT_EQ(parse_datagen_config(ConfigNode::from_string(text, dir + "/ok.yaml")).controller.defaults, ControllerDefaults::tuned);
    EXPECT_EQ(parse_datagen_config(ConfigNode::from_string(base, dir + "/ok.yaml")).controller.defaults, ControllerDefaults::recording);
  }
  EXPECT_EQ(parse("sample_rate: 100.0", "sample_rate: 300.0"),
            f + "sample_rate: expected a rate that divides the 1000 Hz control rate, got 300");
  EXPECT_EQ(parse("pushes: 2", "pushes: 2\n  colour: red"), f + "excitation.colour: unknown key");
  EXPECT_EQ(parse("robot: models/kirin/kirin.xml", "robot: models/kirin/none.xml"),
            f + "robot: file not found: models/kirin/none.xml");
  EXPECT_EQ(error_of([] { load_datagen_config("/nonexistent/datagen.yaml"); }),
            "/nonexistent/datagen.yaml: file not found");
  EXPECT_EQ(error_of([] { parse_shard("2/2"); }), "--shard: expected i/n with 0 <= i < n, got '2/2'");
  EXPECT_EQ(error_of([] { parse_shard("1of3"); }), "--shard: expected i/n with 0 <= i < n, got '1of3'");
  EXPECT_EQ(parse_shard("1/3").count, 3);
  EXPECT_EQ(metrics_path("data/paper.h5", ""), "data/paper.metrics.json");
  EXPECT_EQ(metrics_path("data/paper.h5", "m.json"), "m.json");
}
