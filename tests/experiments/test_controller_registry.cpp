// The controller registry: every name resolves, the lists other files ask for, the scenario
// parser's checks from its entries, and that each gain an entry lists is one its build scales.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "control/acql_controller.hpp"
#include "control/cmpc_controller.hpp"
#include "control/l1_mpc_controller.hpp"
#include "control/opi_pinnpc_controller.hpp"
#include "experiments/scenario/controller_factory.hpp"
#include "experiments/scenario/controller_registry.hpp"
#include "sim/simulator.hpp"

using namespace pinnpc;
using namespace pinnpc::experiments;

namespace {

const std::string kKirinPinn = std::string(PINNPC_SOURCE_DIR) + "/models/pinn/kirin-default.h5";

ControllerConfig parse(const std::string& value) {
  return parse_controller(ConfigNode::from_string(value, "c.yaml"), kKirinPinn);
}

std::string registry_error_of(const std::string& value) {
  try {
    parse(value);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const sim::Simulator& kirin() {
  static const sim::Simulator s(std::string(PINNPC_SOURCE_DIR) + "/models/kirin/kirin.xml");
  return s;
}

// The settings every gain multiplier scales, in control::GainMultipliers order (0 where the
// controller has no such part): Q's pose and twist rows, R, the PID's kp, kd, ki, the L1 cut-offs
// and poles.
std::vector<double> gain_targets(const control::Controller& c) {
  std::vector<double> t(8, 0.0);
  const auto mpc = [&](const mpc::MpcSettings& s) {
    t[0] = s.q_weights.head<6>().sum(), t[1] = s.q_weights.tail<6>().sum(), t[2] = s.r_weights.sum();
  };
  const auto pid = [&](const control::PosePidSettings& p) {
    t[3] = p.kp_position.sum() + p.kp_orientation.sum(), t[4] = p.kd_position.sum() + p.kd_orientation.sum();
    t[5] = p.ki_position.sum() + p.ki_orientation.sum();
  };
  if (const auto* k = dynamic_cast<const control::CmpcController*>(&c)) mpc(k->settings().mpc);
  if (const auto* k = dynamic_cast<const control::AcqlController*>(&c)) pid(k->settings().pid);
  if (const auto* k = dynamic_cast<const control::OpiPinnpcController*>(&c)) mpc(k->settings().mpc), pid(k->settings().pid);
  if (const auto* k = dynamic_cast<const control::L1MpcController*>(&c)) {
    mpc(k->settings().mpc);
    t[6] = k->settings().adaptation.cutoff.sum(), t[7] = k->settings().adaptation.predictor_poles.sum();
  }
  return t;
}

const std::vector<std::string> kGainNames = {"q_pose", "q_twist", "r", "kp", "kd", "ki", "omega_c", "a_m"};

}  // namespace

TEST(ControllerRegistry, EveryControllerResolves) {
  const std::vector<std::string> names = {"stand", "cmpc", "acql", "opi-pinnpc", "l1-mpc"};
  ASSERT_EQ(controllers().size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    const ControllerEntry* e = find_controller(names[i]);
    ASSERT_NE(e, nullptr) << names[i];
    EXPECT_EQ(static_cast<std::size_t>(e->id), i);
    EXPECT_EQ(&controller_entry(e->id), e);
    EXPECT_EQ(controller_name(e->id), names[i]);
    EXPECT_NE(e->recipe, nullptr);
    EXPECT_TRUE(e->takes_payload_model == (e->name != "stand" && e->name != "l1-mpc")) << names[i];
    EXPECT_EQ(parse(names[i]).name, names[i]);
    EXPECT_EQ(parse(names[i]).mass_model, e->default_mass_model);
  }
  EXPECT_EQ(find_controller("pid9000"), nullptr);
  EXPECT_EQ(find_controller("opi-cmpc"), nullptr);  // a variant, not a controller
  EXPECT_EQ(controller_names(" | "), "stand | cmpc | acql | opi-pinnpc | l1-mpc");
  EXPECT_EQ(payload_model_controllers(), "cmpc, acql and opi-pinnpc");
  EXPECT_EQ(ControllerConfig{}.name, "stand");
}

TEST(ControllerRegistry, EveryVariantResolvesAndRoundTripsThroughTheParser) {
  const std::vector<std::pair<std::string, std::string>> variants = {
      {"acql", "{name: acql}"},
      {"acql-opi-phase", "{name: acql, update_law: opi-phase}"},
      {"cmpc", "{name: cmpc, mass_model: nominal}"},
      {"opi-cmpc", "{name: cmpc, mass_model: identified}"},
      {"cmpc-true", "{name: cmpc, mass_model: true}"},
      {"opi-pinnpc", "{name: opi-pinnpc, predictor: pinn}"},
      {"opi-srb", "{name: opi-pinnpc, predictor: srb-rk4}"},
      {"l1-mpc", "{name: l1-mpc}"},
  };
  ASSERT_EQ(controller_variants().size(), variants.size());
  for (std::size_t i = 0; i < variants.size(); ++i) {
    const ControllerVariant* v = find_variant(variants[i].first);
    ASSERT_NE(v, nullptr) << variants[i].first;
    EXPECT_EQ(static_cast<std::size_t>(v->id), i);
    EXPECT_EQ(variant_name(v->id), variants[i].first);
    EXPECT_EQ(scenario_yaml(*v), variants[i].second);
    const ControllerConfig c = parse(scenario_yaml(*v));
    EXPECT_EQ(variant_of(c), v) << variants[i].first;
    EXPECT_EQ(c.mass_model, mass_model_of(*v)) << variants[i].first;
    EXPECT_EQ(uses_pinn(c), variants[i].first == "opi-pinnpc");
    EXPECT_EQ(v->uses_pinn, variants[i].first == "opi-pinnpc");
  }
  EXPECT_EQ(find_variant("stand"), nullptr);  // stand has no gains, so no variant
  EXPECT_EQ(variant_of(parse("stand")), nullptr);
  EXPECT_EQ(variant_of(parse("{name: acql, mass_model: true}"))->name, "acql");  // any payload knowledge
  EXPECT_EQ(variant_of(parse("{name: opi-pinnpc, predictor: srb-rk4, mass_model: true}"))->name, "opi-srb");
}

TEST(ControllerRegistry, TheParserTakesEachEntrysMassModelsAndGains) {
  for (const ControllerEntry& e : controllers()) {
    for (const MassModel m : {MassModel::Nominal, MassModel::Identified, MassModel::True}) {
      const std::string value = "{name: " + e.name + ", mass_model: " + to_string(m) + "}";
      const bool taken = std::find(e.mass_models.begin(), e.mass_models.end(), m) != e.mass_models.end();
      EXPECT_EQ(registry_error_of(value).empty(), taken) << value;
      if (!taken)
        EXPECT_EQ(registry_error_of(value), "c.yaml: mass_model: expected " + e.mass_model_choices() + ", got '" + to_string(m) + "'");
    }
    for (const std::string& g : kGainNames) {
      const std::string value = "{name: " + e.name + ", gains: {" + g + ": 2}}";
      EXPECT_EQ(registry_error_of(value).empty(), e.takes_gain(g)) << value;
    }
  }
  EXPECT_EQ(controller_entry(ControllerId::l1_mpc).mass_model_choices(),
            "nominal (l1-mpc adapts to a payload it is not told)");
  EXPECT_EQ(controller_entry(ControllerId::stand).mass_model_choices(), "nominal or true");
  EXPECT_EQ(controller_entry(ControllerId::cmpc).mass_model_choices(), "nominal, identified or true");
}

TEST(ControllerRegistry, UnknownNamesKeepTheirErrors) {
  EXPECT_EQ(registry_error_of("pid9000"), "c.yaml: expected one of stand | cmpc | acql | opi-pinnpc | l1-mpc, got 'pid9000'");
  EXPECT_EQ(registry_error_of("{name: opi-cmpc}"),
            "c.yaml: name: expected one of stand | cmpc | acql | opi-pinnpc | l1-mpc, got 'opi-cmpc'");
  Scenario sc;
  sc.file = "s.yaml";
  sc.controller.name = "pid9000";
  try {
    make_controller(sc, kirin().description(), sim::PayloadSpec{});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "s.yaml: controller: controller 'pid9000' is not available in this build");
  }
}

TEST(ControllerRegistry, TunedGainsKeysAreVariantsWithTheirControllersGains) {
  RobotDescription robot;
  robot.map_file = "r.robot.yaml";
  const auto error = [&](std::map<std::string, std::map<std::string, double>> g) {
    robot.tuned_gains = std::move(g);
    try {
      check_tuned_gains(robot);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error({{"acql", {{"kp", 2.0}}}, {"opi-srb", {{"q_pose", 2.0}, {"ki", 0.5}}}, {"cmpc-true", {{"r", 2.0}}}}), "");
  EXPECT_EQ(error({{"pid9000", {{"kp", 2.0}}}}),
            "r.robot.yaml: tuned_gains.pid9000: expected a controller variant (acql, acql-opi-phase, cmpc, opi-cmpc, "
            "cmpc-true, opi-pinnpc, opi-srb, l1-mpc), got 'pid9000'");
  EXPECT_EQ(error({{"stand", {}}}).find("r.robot.yaml: tuned_gains.stand: expected a controller variant"), 0u);
  EXPECT_EQ(error({{"l1-mpc", {{"ki", 2.0}}}}),
            "r.robot.yaml: tuned_gains.l1-mpc.ki: expected no 'ki' gain for controller l1-mpc (l1-mpc)");
  EXPECT_EQ(error({{"opi-cmpc", {{"kp", 2.0}}}}),
            "r.robot.yaml: tuned_gains.opi-cmpc.kp: expected no 'kp' gain for controller cmpc (opi-cmpc)");
}

// A gain an entry lists is one its build scales (that setting alone), and no other.
TEST(ControllerRegistry, EveryListedGainIsScaledByTheBuild) {
  const RobotDescription& robot = kirin().description();
  for (const ControllerEntry& e : controllers()) {
    Scenario sc;
    sc.file = "s.yaml";
    sc.robot = robot.model_file;
    sc.controller.name = e.name;
    sc.controller.predictor = "srb-rk4";  // no PINN file needed
    const std::vector<double> base = gain_targets(*make_controller(sc, robot, sim::PayloadSpec{}));
    for (std::size_t i = 0; i < kGainNames.size(); ++i) {
      if (!e.takes_gain(kGainNames[i])) continue;
      Scenario scaled = sc;
      *control::gain_field(scaled.controller.gains, kGainNames[i]) = 2.0;
      const std::vector<double> t = gain_targets(*make_controller(scaled, robot, sim::PayloadSpec{}));
      for (std::size_t j = 0; j < t.size(); ++j)
        EXPECT_NEAR(t[j], j == i ? 2.0 * base[j] : base[j], 1e-12 * std::abs(base[j])) << e.name << " " << kGainNames[i];
      EXPECT_GT(base[i], 0.0) << e.name << " " << kGainNames[i];
    }
  }
}
