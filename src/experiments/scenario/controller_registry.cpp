#include "experiments/scenario/controller_registry.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/error.hpp"
#include "common/yaml_util.hpp"
#include "control/acql_controller.hpp"
#include "control/cmpc_controller.hpp"
#include "control/l1_mpc_controller.hpp"
#include "control/opi_pinnpc_controller.hpp"
#include "control/stand_controller.hpp"
#include "control/tuned_defaults.hpp"
#include "dynamics/srb_params.hpp"
#include "experiments/scenario/controller_recipe.hpp"
#include "experiments/scenario/scenario.hpp"
#include "mpc/pinn_predictor.hpp"
#include "mpc/srb_rk4_predictor.hpp"
#include "pinn/pinn_model.hpp"

namespace pinnpc::experiments {

namespace {

// "a, b or c" (`last` " or "), "a, b and c" (`last` " and ").
std::string join_list(const std::vector<std::string>& v, const char* last) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i == 0 ? "" : i + 1 == v.size() ? last : ", ") + v[i];
  return s;
}

// The value of `option` in a controller mapping (`fallback` when it is not given), one of
// option.values; InputError "expected a, b or c, got 'x'" for another.
std::string choice(const ConfigNode& n, const ControllerOption& option, const std::string& fallback) {
  const std::string v = n.get_string(option.name, fallback);
  if (std::find(option.values.begin(), option.values.end(), v) == option.values.end())
    n.fail(option.name, "expected " + join_list(option.values, " or ") + ", got '" + v + "'");
  return v;
}

// The groups of gain multipliers (control::GainMultipliers) a controller takes, each the gains
// of one part of its settings: the MPC's Q and R weights, the pose PID's gains, the L1 adaptation's.
enum GainGroup : unsigned { kNoGains = 0, kMpcWeights = 1, kPidGains = 2, kL1Gains = 4, kQpWeights = 8 };

std::vector<std::string> gain_names(unsigned groups) {
  std::vector<std::string> g;
  if (groups & kMpcWeights) g.insert(g.end(), {"q_pose", "q_twist", "r"});
  if (groups & kPidGains) g.insert(g.end(), {"kp", "kd", "ki"});
  if (groups & kL1Gains) g.insert(g.end(), {"omega_c", "a_m"});
  if (groups & kQpWeights) g.insert(g.end(), {"qp_force", "qp_moment", "qp_reg"});
  return g;
}

// A trotting controller's recipe: settings S with `locomotion` and `reference` (and `payload`,
// the identify-then-trot phase, where S has one); the gain groups Gains scale S's `mpc`, `pid`,
// `adaptation` and `qp`, in that order.
template <class S, unsigned Gains>
class TrotRecipe : public ControllerRecipe {
 public:
  static constexpr unsigned kGains = Gains;
  static constexpr bool kPayloadPhase = requires(S s) { s.payload; };
  static constexpr bool kHasMpc = requires(S s) { s.mpc; };

  control::LocomotionAssemblySettings* locomotion() noexcept override { return &s_.locomotion; }
  pinnpc::locomotion::ReferenceSettings* reference() noexcept override { return &s_.reference; }
  control::IdentifyThenTrotSettings* payload() noexcept override {
    if constexpr (kPayloadPhase) return &s_.payload;
    return nullptr;
  }
  mpc::MpcSettings* mpc() noexcept override {
    if constexpr (kHasMpc) return &s_.mpc;
    return nullptr;
  }
  void set_friction(double mu) noexcept override {
    if constexpr (kHasMpc) s_.mpc.mu = mu;
    if constexpr (requires(S s) { s.qp.mu; }) s_.qp.mu = mu;
  }
  void scale(const control::GainMultipliers& g) noexcept override {
    if constexpr ((Gains & kMpcWeights) != 0) control::scale_mpc_weights(s_.mpc, g);
    if constexpr ((Gains & kPidGains) != 0) control::scale_pid_gains(s_.pid, g);
    if constexpr ((Gains & kL1Gains) != 0) control::scale_l1_gains(s_.adaptation, g);
    if constexpr ((Gains & kQpWeights) != 0) control::scale_qp_weights(s_.qp, g);
  }

 protected:
  // `c` told the oracle's payload, if any.
  template <class C>
  static std::unique_ptr<control::Controller> told(std::unique_ptr<C> c, const sim::PayloadSpec* oracle) {
    if (oracle) c->set_payload({oracle->mass_kg, oracle->com_offset_B});
    return c;
  }

  S s_;
};

template <class R>
std::unique_ptr<ControllerRecipe> make_recipe(ControllerDefaults defaults, const ControllerConfig& c) {
  return std::make_unique<R>(defaults, c);
}

// ---------------------------------------------------------------------------------------------
// stand: joint PID about the standing posture (control/stand_controller.hpp)

class StandRecipe final : public ControllerRecipe {
 public:
  static constexpr unsigned kGains = kNoGains;
  static constexpr bool kPayloadPhase = false;
  static constexpr bool kHasMpc = false;
  StandRecipe(ControllerDefaults, const ControllerConfig&) {}
  void fit(const control::RobotScale& k) noexcept override { control::fit_to_robot(s_, k); }
  void configure(const ControllerConfig& c) override { s_.mass_model = c.mass_model == MassModel::True; }
  std::unique_ptr<control::Controller> build(const Scenario&, const RobotDescription& robot,
                                             const sim::PayloadSpec* oracle) override {
    auto c = std::make_unique<control::StandController>(robot, s_);
    if (oracle) c->set_payload_mass(oracle->mass_kg);
    return c;
  }

 private:
  control::StandSettings s_;
};

// ---------------------------------------------------------------------------------------------
// cmpc: the convex MPC trot (docs/cmpc.md)

class CmpcRecipe final : public TrotRecipe<control::CmpcSettings, kMpcWeights> {
 public:
  CmpcRecipe(ControllerDefaults d, const ControllerConfig& c) {
    if (d == ControllerDefaults::tuned) s_ = control::default_cmpc_settings(knowledge_of(c.mass_model));
    else s_.locomotion.com_footholds = false;  // as the shipped dataset was recorded
  }
  void fit(const control::RobotScale& k) noexcept override { control::fit_to_robot(s_.mpc, k); }
  std::unique_ptr<control::Controller> build(const Scenario&, const RobotDescription& robot,
                                             const sim::PayloadSpec* oracle) override {
    return told(std::make_unique<control::CmpcController>(robot, s_), oracle);
  }
};

// ---------------------------------------------------------------------------------------------
// acql: OPI, then the pose PID and the inverse-dynamics force QP (docs/acql.md); or, with
// update_law paper, ACQL's published update law concurrent with the stand and the trot

constexpr const char* kUpdateLawDefault = "paper";

const ControllerOption& acql_update_law_option() {
  static const ControllerOption o = {
      "update_law", {kUpdateLawDefault, "opi-phase"},
      "how acql identifies the payload: paper (ACQL's published recursive law of the payload's wrench, concurrent "
      "with the stand and the trot; default) or opi-phase (the OPI standing phase, then the estimate)"};
  return o;
}

void parse_acql_options(const ConfigNode& n, ControllerConfig& c) {
  c.update_law = choice(n, acql_update_law_option(), c.update_law);
}

control::AcqlUpdateLaw update_law_of(const ControllerConfig& c) noexcept {
  return c.update_law == "paper" ? control::AcqlUpdateLaw::paper : control::AcqlUpdateLaw::opi_phase;
}

class AcqlRecipe final : public TrotRecipe<control::AcqlSettings, kPidGains | kQpWeights> {
 public:
  AcqlRecipe(ControllerDefaults d, const ControllerConfig& c) {
    if (d == ControllerDefaults::tuned) s_ = control::default_acql_settings(update_law_of(c));
  }
  void fit(const control::RobotScale& k) noexcept override {
    control::fit_to_robot(s_.pid, k);
    control::fit_to_robot(s_.qp, k);
  }
  void configure(const ControllerConfig& c) override { s_.update_law = update_law_of(c); }
  std::unique_ptr<control::Controller> build(const Scenario&, const RobotDescription& robot,
                                             const sim::PayloadSpec* oracle) override {
    return told(std::make_unique<control::AcqlController>(robot, s_), oracle);
  }
};

// ---------------------------------------------------------------------------------------------
// opi-pinnpc: OPI, then the NMPC (PINN or SRB-RK4) and the PID into the force QP (docs/opi-pinnpc.md)

const std::vector<ControllerOption>& opi_pinnpc_options() {
  static const std::vector<ControllerOption> o = {
      {"predictor", {"pinn", "srb-rk4"}, "the NMPC's prediction model (default pinn)"},
      {"model", {}, "predictor pinn: the PINN file (default the robot map's pinn, else models/pinn/kirin-default.h5)"},
      {"step_weight", {}, "the MPC's proximal step weight >= 0, 1/N² (default: the predictor's tuned value)"},
      {"jacobians", {"network", "rigid_body"},
       "predictor pinn: the affine models' Jacobians (default rigid_body for a residual model, network for a direct one)"},
      {"precision", {"float64", "float32"}, "predictor pinn, rigid_body Jacobians: the network's arithmetic (default float64)"},
      {"sqp_iterations", {}, "SQP iterations per MPC update, an integer in [1, 10] (default 1, the real-time iteration)"},
      {"composite", {"nmpc", "nmpc+qp", "nmpc+pid+qp"}, "the composite's parts (default nmpc+pid+qp)"},
      {"pid_target", {"reference", "plan"},
       "what the composite's PID tracks: the NMPC's plan (default, round 7) or the reference"},
      {"adaptation", {"none", "rls"},
       "online adaptation of the NMPC's model (default none); or {type: rls, ...} with mpc::OnlineResidualSettings' fields"},
  };
  return o;
}

const ControllerOption& opi_option(std::string_view name) {
  const auto& o = opi_pinnpc_options();
  return *std::find_if(o.begin(), o.end(), [&](const ControllerOption& x) { return x.name == name; });
}

// opi-pinnpc's `adaptation:` — a scalar (none | rls) or a mapping {type, and the
// OnlineResidualSettings fields}; the settings are validated here so that the message names
// the scenario's field.
void parse_adaptation(const ConfigNode& a, ControllerConfig& c) {
  const bool map = a.is_map();
  c.adaptation = map ? a.get_string("type") : a.as_string();
  const std::vector<std::string>& kinds = opi_option("adaptation").values;
  if (std::find(kinds.begin(), kinds.end(), c.adaptation) == kinds.end())
    a.fail(map ? "type" : "", "expected " + join_list(kinds, " or ") + ", got '" + c.adaptation + "'");
  if (!map) return;
  mpc::OnlineResidualSettings& r = c.residual;
  r.features = a.get_int("features", r.features);
  r.length_scale = a.get_double("length_scale", r.length_scale);
  r.forgetting = a.get_double("forgetting", r.forgetting);
  r.prior_variance = a.get_double("prior_variance", r.prior_variance);
  r.trace_max = a.get_double("trace_max", r.trace_max);
  r.innovation_clip = a.get_double("innovation_clip", r.innovation_clip);
  r.max_linear = a.get_double("max_linear", r.max_linear);
  r.max_angular = a.get_double("max_angular", r.max_angular);
  r.warmup = a.get_int("warmup", r.warmup);
  r.reset_ratio = a.get_double("reset_ratio", r.reset_ratio);
  r.seed = static_cast<unsigned>(a.get_int("seed", static_cast<int>(r.seed)));
  a.finish();
  try {
    r.validate();
  } catch (const InputError& e) {  // "online residual: FIELD: MESSAGE" → the scenario's field
    const std::string prefix = e.file() + ": " + e.field() + ": ", what = e.what();
    a.fail(e.field(), what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what);
  }
}

void parse_opi_pinnpc_options(const ConfigNode& n, ControllerConfig& c) {
  c.predictor = choice(n, opi_option("predictor"), c.predictor);
  if (c.predictor == "pinn") c.model = n.get_string("model", c.model);
  else if (n.has("model"))
    n.fail("model", "expected no model file with predictor srb-rk4 (it is the rigid-body model)");
  c.sqp_iterations = n.get_int("sqp_iterations", c.sqp_iterations);
  if (c.sqp_iterations < 1 || c.sqp_iterations > 10)
    n.fail("sqp_iterations", "expected an integer in [1, 10], got " + std::to_string(c.sqp_iterations));
  if (n.has("jacobians")) {
    if (c.predictor != "pinn") n.fail("jacobians", "expected no jacobians option with predictor srb-rk4");
    c.jacobians = choice(n, opi_option("jacobians"), "");
  }
  if (n.has("precision")) {
    if (c.predictor != "pinn") n.fail("precision", "expected no precision option with predictor srb-rk4");
    c.precision = choice(n, opi_option("precision"), "");
  }
  c.composite = choice(n, opi_option("composite"), c.composite);
  if (n.has("pid_target") && c.composite != "nmpc+pid+qp")
    n.fail("pid_target", "expected no pid_target with composite " + c.composite + " (it has no PID)");
  c.pid_target = choice(n, opi_option("pid_target"), c.pid_target);
  if (auto a = n.node_opt("adaptation")) parse_adaptation(*a, c);
  if (n.has("step_weight")) {
    const double w = n.get_double("step_weight");
    if (!(std::isfinite(w) && w >= 0.0)) {
      std::ostringstream v;
      v << w;
      n.fail("step_weight", "expected a weight >= 0, got " + v.str());
    }
    c.step_weight = w;
  }
}

// The model's physics is its robot's: another robot's PINN (its SRB mass more than 1 % off the
// robot's) would predict another body.
void require_robots_model(const Scenario& sc, const RobotDescription& robot, const pinn::PinnModel& model) {
  const double robot_mass = dynamics::srb_params_from_robot(robot).mass, model_mass = model.file().srb.mass;
  if (!(std::abs(model_mass - robot_mass) <= 0.01 * robot_mass))
    throw InputError(sc.file, "controller.model",
                     "expected a PINN of the robot " + sc.robot + " (SRB mass " + format_value(robot_mass) +
                         " kg), got one trained for a robot of " + format_value(model_mass) + " kg (" +
                         sc.controller.model + ")");
}

// The NMPC's predictor: the rigid body (srb-rk4) or the scenario's PINN, checked against the
// robot and the MPC step `dt` (s).
std::shared_ptr<const mpc::Predictor> opi_predictor(const Scenario& sc, const RobotDescription& robot, double dt) {
  if (sc.controller.predictor == "srb-rk4")
    return std::make_shared<const mpc::SrbRk4Predictor>(dynamics::srb_params_from_robot(robot), sc.robot);
  auto model = std::make_shared<const pinn::PinnModel>(pinn::PinnModel::load(sc.controller.model));
  if (dt > model->t_max() + 1e-12)
    throw InputError(sc.file, "controller.model",
                     "expected a PINN trained for the MPC step " + format_value(dt) + " s, got t_max " +
                         format_value(model->t_max()) + " s");
  require_robots_model(sc, robot, *model);
  const bool residual = model->form() == pinn::ModelForm::residual;
  const std::string jac = sc.controller.jacobians.value_or(residual ? "rigid_body" : "network");
  if (jac == "rigid_body" && !residual)
    throw InputError(sc.file, "controller.jacobians",
                     "expected network for the direct-form model " + sc.controller.model +
                         " (rigid_body needs a residual model), got rigid_body");
  const bool float32 = sc.controller.precision == "float32";
  if (float32 && jac != "rigid_body")
    throw InputError(sc.file, "controller.precision",
                     "expected float64 with the network's Jacobians (float32 is the rigid_body path's), got float32");
  return std::make_shared<const mpc::PinnPredictor>(
      std::move(model), jac == "rigid_body" ? mpc::JacobianSource::rigid_body : mpc::JacobianSource::network,
      float32 ? pinn::Precision::float32 : pinn::Precision::float64);
}

class OpiPinnpcRecipe final : public TrotRecipe<control::OpiPinnpcSettings, kMpcWeights | kPidGains | kQpWeights> {
 public:
  OpiPinnpcRecipe(ControllerDefaults d, const ControllerConfig& c) {
    if (d == ControllerDefaults::tuned)
      s_ = control::default_opi_pinnpc_settings(c.predictor == "srb-rk4" ? control::NmpcModel::srb_rk4
                                                                         : control::NmpcModel::pinn);
  }
  void fit(const control::RobotScale& k) noexcept override {
    control::fit_to_robot(s_.mpc, k);
    control::fit_to_robot(s_.pid, k);
    control::fit_to_robot(s_.qp, k);
  }
  void configure(const ControllerConfig& c) override {
    s_.sqp_iterations = c.sqp_iterations;
    s_.adaptation = c.adaptation == "rls" ? control::Adaptation::rls : control::Adaptation::none;
    s_.residual = c.residual;
    s_.composite = c.composite == "nmpc"      ? control::Composite::nmpc
                   : c.composite == "nmpc+qp" ? control::Composite::nmpc_qp
                                              : control::Composite::nmpc_pid_qp;
    s_.pid_target = c.pid_target == "plan" ? control::PidTarget::plan : control::PidTarget::reference;
    if (c.step_weight) s_.mpc.step_weight = *c.step_weight;  // as given, the robot's units
  }
  std::unique_ptr<control::Controller> build(const Scenario& sc, const RobotDescription& robot,
                                             const sim::PayloadSpec* oracle) override {
    auto predictor = opi_predictor(sc, robot, s_.mpc.dt);
    return told(std::make_unique<control::OpiPinnpcController>(robot, s_, std::move(predictor)), oracle);
  }
};

// ---------------------------------------------------------------------------------------------
// l1-mpc: the convex MPC with L1 adaptation, no identification (docs/l1-mpc.md)

class L1MpcRecipe final : public TrotRecipe<control::L1MpcSettings, kMpcWeights | kL1Gains> {
 public:
  L1MpcRecipe(ControllerDefaults d, const ControllerConfig&) {
    if (d == ControllerDefaults::tuned) s_ = control::default_l1_mpc_settings();
  }
  void fit(const control::RobotScale& k) noexcept override { control::fit_to_robot(s_.mpc, k); }
  std::unique_ptr<control::Controller> build(const Scenario&, const RobotDescription& robot,
                                             const sim::PayloadSpec*) override {
    return std::make_unique<control::L1MpcController>(robot, s_);
  }
};

// ---------------------------------------------------------------------------------------------

// An entry's gains, payload phase and recipe from its recipe class R.
template <class R>
ControllerEntry entry(ControllerId id, std::string name, std::string summary, std::vector<MassModel> mass_models,
                      MassModel default_mass_model) {
  ControllerEntry e;
  e.id = id;
  e.name = std::move(name);
  e.summary = std::move(summary);
  e.mass_models = std::move(mass_models);
  e.default_mass_model = default_mass_model;
  e.takes_payload_model = R::kPayloadPhase;
  e.has_mpc = R::kHasMpc;
  e.gains = gain_names(R::kGains);
  e.recipe = &make_recipe<R>;
  return e;
}

std::vector<ControllerEntry> make_controllers() {
  using M = MassModel;
  std::vector<ControllerEntry> v = {
      entry<StandRecipe>(ControllerId::stand, "stand",
                         "stands: joint PID about the standing posture with the weight's feed-forward",
                         {M::Nominal, M::True}, M::Nominal),
      entry<CmpcRecipe>(ControllerId::cmpc, "cmpc", "the convex MPC trot (docs/cmpc.md)",
                        {M::Nominal, M::Identified, M::True}, M::Nominal),
      entry<AcqlRecipe>(ControllerId::acql, "acql",
                        "the paper's baseline ACQL: its update law of the payload's wrench, the pose PID and the "
                        "inverse-dynamics force QP (docs/acql.md)",
                        {M::Nominal, M::Identified, M::True}, M::Identified),
      entry<OpiPinnpcRecipe>(ControllerId::opi_pinnpc, "opi-pinnpc",
                             "the paper's method: OPI, then the NMPC (PINN or SRB-RK4) and the PID into the force QP "
                             "(docs/opi-pinnpc.md)",
                             {M::Nominal, M::Identified, M::True}, M::Identified),
      entry<L1MpcRecipe>(ControllerId::l1_mpc, "l1-mpc",
                         "the convex MPC with L1 adaptation, no identification (docs/l1-mpc.md)", {M::Nominal},
                         M::Nominal),
  };
  ControllerEntry& acql = v[static_cast<std::size_t>(ControllerId::acql)];
  acql.options = {acql_update_law_option()};
  acql.parse_options = &parse_acql_options;
  ControllerEntry& opi = v[static_cast<std::size_t>(ControllerId::opi_pinnpc)];
  opi.options = opi_pinnpc_options();
  opi.parse_options = &parse_opi_pinnpc_options;
  ControllerEntry& l1 = v[static_cast<std::size_t>(ControllerId::l1_mpc)];
  l1.mass_model_note = l1.name + " adapts to a payload it is not told";
  return v;
}

std::vector<ControllerVariant> make_variants() {
  using M = MassModel;
  using C = ControllerId;
  return {
      {VariantId::acql, "acql", C::acql, std::nullopt, "", "", false},
      {VariantId::acql_opi_phase, "acql-opi-phase", C::acql, std::nullopt, "", "opi-phase", false},
      {VariantId::cmpc, "cmpc", C::cmpc, M::Nominal, "", "", false},
      {VariantId::opi_cmpc, "opi-cmpc", C::cmpc, M::Identified, "", "", false},
      {VariantId::cmpc_true, "cmpc-true", C::cmpc, M::True, "", "", false},
      {VariantId::opi_pinnpc, "opi-pinnpc", C::opi_pinnpc, std::nullopt, "pinn", "", true},
      {VariantId::opi_srb, "opi-srb", C::opi_pinnpc, std::nullopt, "srb-rk4", "", false},
      {VariantId::l1_mpc, "l1-mpc", C::l1_mpc, std::nullopt, "", "", false},
  };
}

}  // namespace

bool ControllerEntry::takes_gain(std::string_view gain) const {
  return std::find(gains.begin(), gains.end(), gain) != gains.end();
}

std::string ControllerEntry::mass_model_choices() const {
  std::vector<std::string> v;
  for (const MassModel m : mass_models) v.push_back(to_string(m));
  return join_list(v, " or ") + (mass_model_note.empty() ? "" : " (" + mass_model_note + ")");
}

const std::vector<ControllerEntry>& controllers() {
  static const std::vector<ControllerEntry> v = make_controllers();
  return v;
}

const ControllerEntry& controller_entry(ControllerId id) { return controllers()[static_cast<std::size_t>(id)]; }

const ControllerEntry* find_controller(std::string_view name) {
  for (const ControllerEntry& e : controllers())
    if (e.name == name) return &e;
  return nullptr;
}

const std::string& controller_name(ControllerId id) { return controller_entry(id).name; }

std::string controller_names(std::string_view separator) {
  std::string s;
  for (const ControllerEntry& e : controllers()) s += (s.empty() ? "" : std::string(separator)) + e.name;
  return s;
}

std::string payload_model_controllers() {
  std::vector<std::string> v;
  for (const ControllerEntry& e : controllers())
    if (e.takes_payload_model) v.push_back(e.name);
  return join_list(v, " and ");
}

const std::vector<ControllerVariant>& controller_variants() {
  static const std::vector<ControllerVariant> v = make_variants();
  return v;
}

std::vector<const ControllerVariant*> variants_of(ControllerId id) {
  std::vector<const ControllerVariant*> out;
  for (const ControllerVariant& v : controller_variants())
    if (v.controller == id) out.push_back(&v);
  return out;
}

const ControllerVariant& variant_entry(VariantId id) { return controller_variants()[static_cast<std::size_t>(id)]; }

const ControllerVariant* find_variant(std::string_view name) {
  for (const ControllerVariant& v : controller_variants())
    if (v.name == name) return &v;
  return nullptr;
}

const std::string& variant_name(VariantId id) { return variant_entry(id).name; }

MassModel mass_model_of(const ControllerVariant& v) {
  return v.mass_model.value_or(controller_entry(v.controller).default_mass_model);
}

std::string scenario_yaml(const ControllerVariant& v) {
  std::string s = "{name: " + controller_name(v.controller);
  if (v.mass_model) s += std::string(", mass_model: ") + to_string(*v.mass_model);
  if (!v.predictor.empty()) s += ", predictor: " + v.predictor;
  if (!v.update_law.empty()) s += ", update_law: " + v.update_law;
  return s + "}";
}

const ControllerVariant* variant_of(const ControllerConfig& c) {
  const ControllerEntry* e = find_controller(c.name);
  if (!e) return nullptr;
  for (const ControllerVariant* v : variants_of(e->id)) {
    if (v->mass_model && *v->mass_model != c.mass_model) continue;
    if (!v->predictor.empty() && v->predictor != c.predictor) continue;
    if (v->controller == ControllerId::acql && v->update_law != (c.update_law == kUpdateLawDefault ? "" : c.update_law))
      continue;
    return v;
  }
  return nullptr;
}

bool uses_pinn(const ControllerConfig& c) {
  const ControllerVariant* v = variant_of(c);
  return v && v->uses_pinn;
}

void check_tuned_gains(const RobotDescription& robot) {
  std::vector<std::string> names;
  for (const ControllerVariant& v : controller_variants()) names.push_back(v.name);
  for (const auto& [variant, gains] : robot.tuned_gains) {
    const ControllerVariant* v = find_variant(variant);
    if (!v)
      throw InputError(robot.map_file, "tuned_gains." + variant,
                       "expected a controller variant (" + join_list(names, ", ") + "), got '" + variant + "'");
    const ControllerEntry& e = controller_entry(v->controller);
    for (const auto& [name, value] : gains)
      if (!e.takes_gain(name))
        throw InputError(robot.map_file, "tuned_gains." + variant + "." + name,
                         "expected no '" + name + "' gain for controller " + e.name + " (" + variant + ")");
  }
}

control::PayloadKnowledge knowledge_of(MassModel m) noexcept {
  switch (m) {
    case MassModel::Identified: return control::PayloadKnowledge::identified;
    case MassModel::True: return control::PayloadKnowledge::oracle;
    default: return control::PayloadKnowledge::none;
  }
}

}  // namespace pinnpc::experiments
