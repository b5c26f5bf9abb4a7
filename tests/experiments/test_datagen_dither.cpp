// The datagen force dither (experiments/datagen/datagen.hpp, docs/data.md "Force dither"): off, the
// stored configuration and the files are those of before the dither existed; on, the
// recorded u_cmd minus the controller's own command has the configured σ and a band-limited
// spectrum, acts on the feet (the contact forces follow it), is absent on swing legs, and
// keeps the determinism contract (threads, shards); bad settings are one-line errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "common/yaml_util.hpp"
#include "dither_test_util.hpp"
#include "experiments/datagen/datagen.hpp"
#include "datagen_test_util.hpp"

using namespace pinnpc;
using namespace pinnpc::experiments;

namespace {

const std::string kQuick = std::string(PINNPC_SOURCE_DIR) + "/configs/datagen/quick.yaml";

// The canonical configuration of quick.yaml as stored by datagen before the dither existed
// (commit f59275c, read from its quick dataset's `config` attribute; shortest exact decimals,
// hence 1e+02): a configuration without a dither
// must keep it, so its files keep their bytes.
const std::string kQuickYamlBefore =
    "robot: models/kirin/kirin.xml\n"
    "seed: 1\n"
    "instances: 12\n"
    "duration: 4\n"
    "sample_rate: 1e+02\n"
    "payload: {mass: [25, 1e+02], com_offset_xy: [-0.05, 0.05], com_offset_z: 0}\n"
    "identification: {method: opi, max_time: 3}\n"
    "controller: {name: cmpc, mass_model: estimate}\n"
    "gait: {type: trot, period: 0.4, duty: 0.5}\n"
    "excitation: {yaw: [2.95, 2.95], speed: [0, 0.3], height: [0.36, 0.4], pitch: [-0.1, 0], pushes: 2, "
    "push_force: [4e+01, 1.2e+02], push_duration: [0.1, 0.2], push_margin: 0.5}\n"
    "replacement: {max_attempts: 10}\n"
    "fall: {height_fraction: 0.5, tilt: 0.8}\n"
    "start_timeout: 5\n";

std::string tmp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("pinnpc_test_dither_" + name + "_" + std::to_string(::getpid()) + ".h5"))
      .string();
}

std::string file_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

DatagenOptions options(const std::string& out, int threads) { return pinnpc::testing::quiet_datagen_options(out, threads); }
using pinnpc::testing::error_of;
using pinnpc::testing::remove_with_metrics;

// The stand controller with the payload known (no MPC, no identification phase: fast); all
// four feet stay in stance, so the dither acts on every tick.
DatagenConfig standing(double duration, const Vec3& amplitude, double bandwidth) {
  DatagenConfig c = load_datagen_config(kQuick);
  c.instances = 1;
  c.duration = duration;
  c.controller.name = "stand";
  c.controller.mass_model = pinnpc::control::PayloadKnowledge::oracle;
  c.identification.method = pinnpc::control::PayloadKnowledge::oracle;
  c.payload.mass_kg = {50.0, 50.0};
  c.excitation.pushes = 0;
  c.excitation.force_dither.amplitude_N = amplitude;
  c.excitation.force_dither.bandwidth_hz = bandwidth;
  return c;
}

}  // namespace

TEST(DatagenDither, OffKeepsTheStoredConfigurationAndTheFile) {
  EXPECT_EQ(load_datagen_config(kQuick).to_yaml(), kQuickYamlBefore);
  EXPECT_EQ(load_datagen_config(std::string(PINNPC_SOURCE_DIR) + "/configs/datagen/paper.yaml")
                .excitation.force_dither.enabled(),
            false);
  // The dither keys with amplitude 0 are the configuration without them: same text, same bytes.
  std::string text = file_bytes(kQuick);
  const std::string margin = "push_margin: 0.5";
  ASSERT_NE(text.find(margin), std::string::npos);
  const std::string name = std::filesystem::path(kQuick).parent_path().string() + "/same.yaml";
  DatagenConfig without = parse_datagen_config(ConfigNode::from_string(text, name));
  text.replace(text.find(margin), margin.size(), margin + "\n  force_dither: {amplitude: 0, bandwidth: 25}");
  DatagenConfig with = parse_datagen_config(ConfigNode::from_string(text, name));
  EXPECT_EQ(with.excitation.force_dither.bandwidth_hz, 25.0);
  EXPECT_EQ(with.to_yaml(), without.to_yaml());
  for (DatagenConfig* c : {&without, &with}) {
    c->instances = 2;
    c->duration = 0.5;
    c->controller.name = "stand";
    c->controller.mass_model = pinnpc::control::PayloadKnowledge::oracle;
    c->identification.method = pinnpc::control::PayloadKnowledge::oracle;
    c->excitation.push_margin_s = 0.1;
  }
  const std::string a = tmp_path("off_a"), b = tmp_path("off_b");
  generate_dataset(without, options(a, 1));
  const DatagenResult rb = generate_dataset(with, options(b, 1));
  EXPECT_TRUE(file_bytes(a) == file_bytes(b));
  EXPECT_FALSE(rb.metrics.contains("force_dither"));
  remove_with_metrics(a);
  remove_with_metrics(b);
}

TEST(DatagenDither, RecordedDitherHasTheConfiguredSigmaAndABandLimitedSpectrum) {
  const Vec3 amp(20.0, 20.0, 30.0);
  const double fc = 5.0;
  const DatagenConfig c = standing(20.0, amp, fc);
  sim::Simulator simulator(c.robot_path);
  const InstanceOutcome o = simulate_instance(c, draw_instance(c, 0, 0), simulator);
  ASSERT_FALSE(o.fell);
  const pinn::InstanceRecord& r = o.record;
  const std::size_t n = r.samples();
  ASSERT_EQ(n, 2000u);
  ASSERT_EQ(o.u_dither.size(), 12 * n);
  for (std::int64_t f : r.contact) ASSERT_EQ(f, 1);  // every foot dithered on every tick
  for (std::int64_t f : r.stance) ASSERT_EQ(f, 1);

  // σ of the recorded (10-tick mean) dither: amplitude × sqrt(∫S|A|²/∫S). Tolerance: 4 standard
  // deviations of σ̂ for the 4 legs' 20 s at 1 kHz (the 100 Hz means carry the same
  // information about σ for f_c ≪ 50 Hz), from the filter's spectrum (dither_test_util.hpp).
  const ForceDither filter(c.excitation.force_dither, simulator.timestep());
  const double ratio = std::sqrt(test::boxcar_variance_ratio(filter, simulator.timestep(), 10));
  const double rel = test::sigma_rel_std(test::spectrum_integrals(filter, simulator.timestep()), 4.0 * 20000.0);
  Vec3 sq = Vec3::Zero();
  for (std::size_t k = 0; k < n; ++k)
    for (int i = 0; i < 12; ++i) sq[i % 3] += o.u_dither[12 * k + i] * o.u_dither[12 * k + i];
  for (int a = 0; a < 3; ++a) {
    const double sigma = std::sqrt(sq[a] / (4.0 * n));
    std::printf("axis %d: recorded dither sigma %.3f N (expected %.3f, tolerance %.1f %%)\n", a, sigma,
                amp[a] * ratio, 400.0 * rel);
    EXPECT_NEAR(sigma, amp[a] * ratio, 4.0 * rel * amp[a] * ratio) << "axis " << a;
  }

  // Band-limited: the power of the recorded series above 2 f_c is small, and no more than the
  // filter and the 10-tick mean give (everything above 2 f_c at 1 kHz, aliases included).
  double above = 0.0, total = 0.0;
  for (int i = 0; i < 12; ++i) {
    std::vector<double> x(n);
    for (std::size_t k = 0; k < n; ++k) x[k] = o.u_dither[12 * k + i];
    const test::WelchPower w = test::welch_power_above(x, 100.0, 2.0 * fc, 128);
    above += w.above;
    total += w.total;
  }
  const double bound = test::power_fraction_above(filter, simulator.timestep(), 2.0 * fc, 10);
  std::printf("recorded dither: power above %.0f Hz %.2e of the total (filter bound %.2e)\n", 2.0 * fc, above / total,
              bound);
  EXPECT_LT(above / total, 0.01);
  EXPECT_LT(above / total, 3.0 * bound + 1e-3);

  // The share statistics count every leg-interval (each fully dithered). The stand
  // controller's own command is its constant weight feedforward (its joint PD is not a force
  // command), so all of the commanded force variation is the dither's.
  const nlohmann::json s = o.dither.to_json();
  EXPECT_EQ(s["intervals"].get<std::int64_t>(), static_cast<std::int64_t>(4 * n));
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(s["sigma_dither_N"][a].get<double>(), std::sqrt(sq[a] / (4.0 * n)), 0.02 * amp[a]);
    EXPECT_LT(s["sigma_controller_N"][a].get<double>(), 1e-9);
    EXPECT_NEAR(s["variance_share"][a].get<double>(), 1.0, 1e-12);
  }
}

TEST(DatagenDither, TrotDithersStanceLegsOnlyActsOnTheFeetAndIsDeterministic) {
  DatagenConfig c = load_datagen_config(kQuick);
  c.instances = 1;
  c.duration = 4.0;
  c.identification.method = pinnpc::control::PayloadKnowledge::oracle;
  c.excitation.push_margin_s = 0.5;
  c.excitation.force_dither.amplitude_N = Vec3::Constant(30.0);
  c.excitation.force_dither.bandwidth_hz = 10.0;
  sim::Simulator simulator(c.robot_path);
  const InstanceDraw draw = draw_instance(c, 0, 0);
  const InstanceOutcome o = simulate_instance(c, draw, simulator);
  ASSERT_FALSE(o.fell);
  const pinn::InstanceRecord& r = o.record;
  const std::size_t n = r.samples();
  std::size_t swing = 0, dithered = 0;
  Vec3 cross = Vec3::Zero(), dd = Vec3::Zero();
  for (std::size_t k = 0; k + 1 < n; ++k)
    for (int l = 0; l < 4; ++l) {
      const Vec3 d = Eigen::Map<const Vec3>(&o.u_dither[12 * k + 3 * l]);
      const bool loaded = r.stance[4 * k + l] && r.stance[4 * (k + 1) + l] && r.contact[4 * k + l] &&
                          r.contact[4 * (k + 1) + l];
      if (loaded) {
        // The contact forces follow the dither (the stance law is −J_Fᵀ F, no joint PD):
        // F_meas − own = β d + what the legs' dynamics and the tracking add.
        const Vec3 own = Eigen::Map<const Vec3>(&r.u_cmd[12 * k + 3 * l]) - d;
        cross += (Eigen::Map<const Vec3>(&r.F_meas[12 * k + 3 * l]) - own).cwiseProduct(d);
        dd += d.cwiseAbs2();
      }
      const bool in_air = !r.stance[4 * k + l] && !r.stance[4 * (k + 1) + l] && !r.contact[4 * k + l] &&
                          !r.contact[4 * (k + 1) + l];
      if (in_air) {
        ++swing;
        EXPECT_EQ(d, Vec3::Zero()) << "sample " << k << " leg " << l;
        EXPECT_EQ(r.u_cmd[12 * k + 3 * l + 2], 0.0);
      }
      if (d != Vec3::Zero()) ++dithered;
    }
  EXPECT_GT(swing, n / 2);      // two legs swing half of the time
  EXPECT_GT(dithered, n);       // and two stand
  EXPECT_EQ(o.dither.saturated_ticks, 0);
  for (int a = 0; a < 3; ++a) {
    const double beta = cross[a] / dd[a];
    std::printf("axis %d: slope of F_meas - own command on the dither %.3f\n", a, beta);
    EXPECT_GT(beta, 0.7) << "axis " << a;  // applied, with the sign of a force on the robot
    EXPECT_LT(beta, 1.3) << "axis " << a;
  }

  // Same (config, index, attempt): the same dither and record; another attempt: another dither.
  sim::Simulator other(c.robot_path);
  const InstanceOutcome again = simulate_instance(c, draw, other);
  EXPECT_TRUE(again.u_dither == o.u_dither);
  EXPECT_TRUE(again.record.u_cmd == r.u_cmd);
  EXPECT_TRUE(again.record.x == r.x);
  const InstanceOutcome next = simulate_instance(c, draw_instance(c, 0, 1), other);
  EXPECT_FALSE(next.u_dither == o.u_dither);
}

TEST(DatagenDither, ByteIdenticalForAnyThreadCountAndShardsMerge) {
  DatagenConfig c = standing(1.0, Vec3(10.0, 10.0, 20.0), 10.0);
  c.instances = 3;
  c.payload.mass_kg = {25.0, 100.0};
  const std::string one = tmp_path("t1"), two = tmp_path("t2"), s0 = tmp_path("s0"), s1 = tmp_path("s1"),
                    merged = tmp_path("merged");
  const DatagenResult res = generate_dataset(c, options(one, 1));
  generate_dataset(c, options(two, 2));
  const std::string bytes = file_bytes(one);
  EXPECT_TRUE(bytes == file_bytes(two)) << "1 and 2 threads gave different files";
  DatagenOptions o0 = options(s0, 2), o1 = options(s1, 1);
  o0.shard = parse_shard("0/2");
  o1.shard = parse_shard("1/2");
  generate_dataset(c, o0);
  generate_dataset(c, o1);
  merge_datasets({s1, s0}, merged);
  EXPECT_TRUE(file_bytes(merged) == bytes) << "merged shards differ from the unsharded file";
  // The stored configuration names the dither; the metrics give its share.
  EXPECT_NE(pinn::DatasetReader(one).header().config_yaml.find("force_dither: {amplitude: [1e+01, 1e+01, 2e+01], bandwidth: 1e+01}"),
            std::string::npos);
  ASSERT_TRUE(res.metrics.contains("force_dither"));
  EXPECT_EQ(res.metrics["force_dither"]["intervals"].get<std::int64_t>(), 3 * 4 * 100);
  for (const auto& f : {one, two, s0, s1, merged}) remove_with_metrics(f);
}

TEST(DatagenDither, BadSettingsNameTheFileAndKey) {
  const std::string base = file_bytes(kQuick);
  const std::string dir = std::filesystem::path(kQuick).parent_path().string();
  const auto parse = [&](const std::string& dither) {
    std::string text = base;
    const std::string margin = "push_margin: 0.5";
    text.replace(text.find(margin), margin.size(), margin + "\n  force_dither: " + dither);
    return error_of([&] { parse_datagen_config(ConfigNode::from_string(text, dir + "/bad.yaml")); });
  };
  const std::string f = dir + "/bad.yaml: excitation.force_dither.";
  EXPECT_EQ(parse("{amplitude: 30, bandwidth: 10}"), "(no error)");
  EXPECT_EQ(parse("{amplitude: [10, 20, 30]}"), "(no error)");
  EXPECT_EQ(parse("{amplitude: -5}"), f + "amplitude: expected amplitudes in [0, 1000] N, got -5");
  EXPECT_EQ(parse("{amplitude: [10, -1, 30]}"), f + "amplitude: expected amplitudes in [0, 1000] N, got -1");
  EXPECT_NE(parse("{amplitude: [10, 20]}").find(f + "amplitude: "), std::string::npos);
  const std::string nyquist = "expected a bandwidth in (0, 500) Hz (below the Nyquist frequency of the 1000 Hz "
                              "control rate), got ";
  EXPECT_EQ(parse("{amplitude: 30, bandwidth: 0}"), f + "bandwidth: " + nyquist + "0");
  EXPECT_EQ(parse("{amplitude: 30, bandwidth: -2}"), f + "bandwidth: " + nyquist + "-2");
  EXPECT_EQ(parse("{amplitude: 30, bandwidth: 500}"), f + "bandwidth: " + nyquist + "500");
  EXPECT_EQ(parse("{amplitude: 0, bandwidth: 800}"), f + "bandwidth: " + nyquist + "800");
  EXPECT_EQ(parse("{amplitude: 30, colour: red}"), f + "colour: unknown key");
  // The same checks for a configuration built in code.
  DatagenConfig c = load_datagen_config(kQuick);
  c.excitation.force_dither.bandwidth_hz = 0.0;
  EXPECT_EQ(error_of([&] { c.validate(); }), kQuick + ": excitation.force_dither.bandwidth: " + nyquist + "0");
}
