#pragma once
// The controller registry: every controller a scenario can name, declared once in
// controller_registry.cpp — its scenario name, its variants (the robot map's `tuned_gains`
// keys), its payload knowledge options, the gain multipliers it takes, its further scenario
// options, its settings construction (tuned defaults or the recording settings), how they fit
// to a robot and its build function (a ControllerRecipe, experiments/scenario/controller_recipe.hpp).
// Every other file asks the registry for a controller's name (controller_name, variant_name)
// and for the lists (scenario validation, the robot map's keys, adopt's variants, `pinnpc
// controllers`, scripts/cases.py through it).
//
// One resolution order for a controller's settings (make_controller, controller_factory.cpp):
//   1. defaults     the controller's tuned defaults (control/tuned_defaults.hpp; with
//                   ControllerDefaults::recording its untuned in-class settings), the scenario's
//                   gait (control::set_gait) and its payload phase
//   2. robot scale  every dimensional default fitted to the robot (control/robot_scale.hpp;
//                   nothing changes on Kirin); then the scenario's own options as given (opi-pinnpc's
//                   step_weight in the robot's units), the estimator and the reference
//   3. robot map    the multipliers tuned on the robot for the scenario's variant (`tuned_gains`)
//   4. scenario     the scenario's `gains:` multipliers
// Multipliers compose by multiplication: robot map first, then the scenario.
//
// Light on purpose (no control headers): scenario.hpp includes it.
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pinnpc {
class ConfigNode;
struct RobotDescription;
}  // namespace pinnpc

namespace pinnpc::experiments {

struct ControllerConfig;  // experiments/scenario/scenario.hpp
class ControllerRecipe;   // experiments/scenario/controller_recipe.hpp

// What a controller's model knows of the payload (control::PayloadKnowledge), as scenarios
// spell it (`mass_model:`; experiments::to_string): nominal (the payload is unknown), identified
// (the OPI phase, then ω̂) or true (the simulator's payload, an oracle for comparisons).
enum class MassModel { Nominal, Identified, True };

// The settings a controller starts from:
//   tuned      each controller's tuned defaults (control/tuned_defaults.hpp, docs/tuning.md):
//              every comparison, `pinnpc sim`
//   recording  the settings the paper-style datasets are recorded with (datagen `defaults:
//              recording`: configs/datagen/paper.yaml, excited.yaml; docs/data.md): each
//              controller's untuned in-class settings, and cmpc's footholds not shifted under the
//              payload — so that retuning a comparison does not change those datasets (the
//              shipped PINN's on-policy data records with `tuned`)
enum class ControllerDefaults { tuned, recording };

// The controllers, in the registry's order (that of every listing and error message).
enum class ControllerId { stand, cmpc, acql, opi_pinnpc, l1_mpc };
// The variants (a controller with one payload knowledge or predictor: what the tuning protocol
// tunes and a robot map's `tuned_gains` keys), in the registry's order.
enum class VariantId { acql, acql_opi_phase, cmpc, opi_cmpc, cmpc_true, opi_pinnpc, opi_srb, l1_mpc };

// A scenario option of a controller mapping beyond name, mass_model, payload_model and gains.
struct ControllerOption {
  std::string name;                 // the key, e.g. "predictor"
  std::vector<std::string> values;  // its choices; empty: a number or a file
  std::string description;          // what it sets, its default and range (one line)
};

struct ControllerVariant {
  VariantId id;
  std::string name;                     // the tuned_gains key, e.g. "opi-cmpc"
  ControllerId controller;
  std::optional<MassModel> mass_model;  // set: the variant is the controller with this payload knowledge
  std::string predictor;                // non-empty: the variant is the controller with this predictor
  std::string update_law;               // non-empty: the variant is acql with this update law
  bool uses_pinn = false;               // predicts with a PINN (controller.model)
};

struct ControllerEntry {
  ControllerId id;
  std::string name;                     // the scenario's `controller:` name
  std::string summary;                  // one line: what it is
  std::vector<MassModel> mass_models;   // its payload knowledge options (nominal, identified, true order)
  MassModel default_mass_model = MassModel::Nominal;
  std::string mass_model_note;          // why the options are limited ("" : nothing to say)
  bool takes_payload_model = false;     // takes `payload_model:` (paper | composite)
  bool has_mpc = false;                 // has an MPC: takes `qp_backend:` (sparse | condensed)
  std::vector<std::string> gains;       // the control::GainMultipliers names it takes (`gains:`, tuned_gains)
  std::vector<ControllerOption> options;  // further keys of its controller mapping
  // Reads `options` from the controller mapping into `c` (nullptr: none); throws InputError
  // naming the key.
  void (*parse_options)(const ConfigNode& mapping, ControllerConfig& c) = nullptr;
  // Its settings (tuned defaults or the recording ones) for make_controller to resolve and build.
  std::unique_ptr<ControllerRecipe> (*recipe)(ControllerDefaults defaults, const ControllerConfig& c) = nullptr;

  bool takes_gain(std::string_view gain) const;
  // Its payload knowledge options as a scenario spells them, e.g. "nominal, identified or true",
  // with the note in parentheses.
  std::string mass_model_choices() const;
};

// Every controller, in ControllerId order.
const std::vector<ControllerEntry>& controllers();
const ControllerEntry& controller_entry(ControllerId id);
// The controller a scenario names `name`, nullptr for another name.
const ControllerEntry* find_controller(std::string_view name);
const std::string& controller_name(ControllerId id);
// The controllers' names joined by `separator`, e.g. "stand | cmpc | acql | opi-pinnpc | l1-mpc".
std::string controller_names(std::string_view separator);

// The controllers that take `payload_model:`, e.g. "cmpc, acql and opi-pinnpc".
std::string payload_model_controllers();

// Every variant, in VariantId order; those of one controller.
const std::vector<ControllerVariant>& controller_variants();
std::vector<const ControllerVariant*> variants_of(ControllerId id);
const ControllerVariant& variant_entry(VariantId id);
const ControllerVariant* find_variant(std::string_view name);  // nullptr for another name
const std::string& variant_name(VariantId id);
// The variant's payload knowledge: its own, else its controller's default.
MassModel mass_model_of(const ControllerVariant& v);
// The variant as a scenario's `controller:` value, flow YAML without gains, e.g.
// "{name: cmpc, mass_model: nominal}", "{name: acql}".
std::string scenario_yaml(const ControllerVariant& v);

// The variant a parsed `controller:` value is (nullptr: stand, which has none).
const ControllerVariant* variant_of(const ControllerConfig& c);
// Whether the controller predicts with a PINN (opi-pinnpc with predictor pinn).
bool uses_pinn(const ControllerConfig& c);

// A robot map's `tuned_gains` (RobotDescription::tuned_gains): each key a variant, each of its
// multipliers one its controller takes. Throws InputError(map file, "tuned_gains.VARIANT[.GAIN]", …).
void check_tuned_gains(const RobotDescription& robot);

}  // namespace pinnpc::experiments
