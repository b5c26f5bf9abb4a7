#pragma once
// The input and output layout of the PINN (docs/pinn.md, docs/model.md), shared by the
// trainer (libtorch) and the inference kernel (PinnModel, Eigen).
//
// The network is PINC style: x(t) = Φ(x₀, u, r_c, t, ω̂) for t ∈ [0, T_max], u, r_c, ω̂
// held constant. The SRB dynamics (and the simulated robot on flat ground) do not depend
// on the position p nor on the heading ψ (yaw): translating the robot or turning it about
// the vertical maps solutions to solutions. The network is therefore given the arguments
// in the heading frame H of x₀ (world frame turned by −ψ₀ about z), which makes Φ exactly
// invariant and keeps yaw values near ±π (the paper's 2.95 rad) out of the inputs:
//
//   features (37) = [roll₀, pitch₀, Rzᵀ v₀ (3), Rzᵀ ω₀ (3), Rzᵀ F_i (12), Rzᵀ r_ci (12),
//                    t, m̂_p, Rzᵀ p̂ (3)]                         Rz = Rz(ψ₀)
//
// The outputs are the mean rates of change over [0, t] in that frame, and the state is
// reconstructed with the initial condition built in (x(0) = x₀ exactly, any weights):
//
//   Δ_H(t) = t · (μ_out + σ_out ⊙ N((features − μ_in) / σ_in))      (12)
//   x(t)   = x₀ + Q(ψ₀) Δ_H(t),   Q = blockdiag(Rz, I₃, Rz, Rz)
//
// so p(t) = p₀ + Rz Δp_H, Θ(t) = Θ₀ + ΔΘ (yaw not wrapped: continuous along a horizon),
// v(t) = v₀ + Rz Δv_H, ω(t) = ω₀ + Rz Δω_H. N is the MLP; μ, σ come from the training split.
//
// Model options (docs/model.md, docs/pinn.md):
//   contact inputs: 4 more features, the planned stance flags s_leg ∈ {0, 1} of the step
//                   (LF, RF, LH, RH), appended after the 37 above (41 features);
//   residual form:  x(t) = RK4_SRB(x₀, u, r_c, ω̂, t) + Q(ψ₀) Δ_H(t): the network learns what one
//                   RK4 step of the physics loss's SRB model (over the whole window t) leaves,
//                   with the same hard initial condition (both terms vanish at t = 0).
#include <array>
#include <string>
#include <string_view>

namespace pinnpc::pinn {

inline constexpr int kNumFeatures = 37;          // the paper's inputs (every model)
inline constexpr int kNumStanceFeatures = 4;     // planned stance flags (contact inputs)
inline constexpr int kMaxFeatures = kNumFeatures + kNumStanceFeatures;
inline constexpr int kNumOutputs = 12;

// Offsets into the feature vector.
namespace feat {
inline constexpr int roll = 0, pitch = 1, v = 2, w = 5, F = 8, r = 20, t = 32, m_p = 33, p = 34;
inline constexpr int stance = 37;  // contact inputs only: s_LF, s_RF, s_LH, s_RH (0 swing, 1 stance)
}  // namespace feat

// Names in order, as stored in the model file (attribute `input_names`, comma separated).
inline constexpr std::array<std::string_view, kNumFeatures> kFeatureNames = {
    "roll0", "pitch0", "vH0_x", "vH0_y", "vH0_z", "wH0_x", "wH0_y", "wH0_z",
    "FH_LF_x", "FH_LF_y", "FH_LF_z", "FH_RF_x", "FH_RF_y", "FH_RF_z",
    "FH_LH_x", "FH_LH_y", "FH_LH_z", "FH_RH_x", "FH_RH_y", "FH_RH_z",
    "rH_LF_x", "rH_LF_y", "rH_LF_z", "rH_RF_x", "rH_RF_y", "rH_RF_z",
    "rH_LH_x", "rH_LH_y", "rH_LH_z", "rH_RH_x", "rH_RH_y", "rH_RH_z",
    "t", "m_p", "pH_x", "pH_y", "pH_z"};

// Names of the contact-input features (after kFeatureNames).
inline constexpr std::array<std::string_view, kNumStanceFeatures> kStanceFeatureNames = {
    "stance_LF", "stance_RF", "stance_LH", "stance_RH"};

// Output i is the mean rate of the i-th component of Δ_H over [0, t] (units of x per s).
inline constexpr std::array<std::string_view, kNumOutputs> kOutputNames = {
    "rate_pH_x", "rate_pH_y", "rate_pH_z", "rate_roll", "rate_pitch", "rate_yaw",
    "rate_vH_x", "rate_vH_y", "rate_vH_z", "rate_wH_x", "rate_wH_y", "rate_wH_z"};

// Comma-joined names (the form stored in the model file).
template <std::size_t N>
std::string join_names(const std::array<std::string_view, N>& names) {
  std::string s;
  for (std::size_t i = 0; i < N; ++i) {
    if (i) s += ',';
    s += names[i];
  }
  return s;
}

// The feature names of a model with or without contact inputs, comma joined.
inline std::string feature_names(bool contact_inputs) {
  std::string s = join_names(kFeatureNames);
  if (contact_inputs) s += ',' + join_names(kStanceFeatureNames);
  return s;
}

// How the network's output becomes the prediction (header comment).
enum class ModelForm {
  direct,    // x(t) = x₀ + Q Δ_H(t) (the paper's PINN)
  residual,  // x(t) = RK4_SRB(x₀, u, r_c, ω̂, t) + Q Δ_H(t)
};
// "direct" | "residual".
const char* model_form_name(ModelForm f);
// Parses a form name; returns false for an unknown one.
bool parse_model_form(const std::string& name, ModelForm& out);

// Hidden-layer activation.
enum class Activation { relu, tanh, silu };

// "relu" | "tanh" | "silu".
const char* activation_name(Activation a);
// Parses an activation name; returns false for an unknown one.
bool parse_activation(const std::string& name, Activation& out);

}  // namespace pinnpc::pinn
