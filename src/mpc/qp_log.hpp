#pragma once
// A log of the MPC's QPs from a closed loop, and its replay (docs/mpc.md "Closed-loop QP log").
//
// Each entry is one Mpc::solve as the controller called it: x_0 (12), u_prev (12) N, the
// reference knots x_ref,0..N (12 each), the stance schedule (N × 4), the effort maps and
// limits, and the N affine models A_k, B_k, c_k exactly as the QP used them (after the
// predictor's linearization and the acceleration disturbance), plus whether it was the Mpc's
// first solve and its outcome in the loop (status, QP iterations, wall time of the solve).
// With the MPC settings (stored once) this rebuilds the closed loop's QP bit for bit; replaying
// the entries in order through a fresh Mpc of the same backend reproduces the loop's iterates
// (warm starts and the rate rows of step 0 follow the previous solve), which
// MpcQpLog.SparseReplayReproducesTheLoopsIterations checks.
//
// File (HDF5, `pinnpc sim --record-qps FILE`; layout in docs/mpc.md): attributes `format`
// ("pinnpc-mpc-qp-log"), `version` (1), `source`, the settings; datasets with one row per solve.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mpc/predictor.hpp"
#include "mpc/settings.hpp"

namespace pinnpc::mpc {

class Mpc;
enum class MpcStatus;

class QpLog {
 public:
  // Appends the QP of `mpc`'s solve about to happen (its data() and models; x0, u_prev as
  // passed to solve, `first`: no solve before). The first call fixes the settings and the
  // predictor's structure; Mpc calls it (Mpc::set_recorder).
  void add(const Mpc& mpc, const State& x0, const Input& u_prev, bool first);
  // The outcome of the solve last added: status, QP iterations, wall time (ms) of Mpc::solve.
  void add_outcome(MpcStatus status, int iterations, double ms);

  int size() const { return static_cast<int>(first_.size()); }
  int horizon() const { return settings_.horizon; }
  const MpcSettings& settings() const { return settings_; }
  const ModelStructure& structure() const { return structure_; }
  std::string source;  // what the log is of (e.g. the scenario file and controller)

  // Entry i into an Mpc's data (x_ref, stance, efforts; the rest zero) and its N models.
  void fill(int i, HorizonData& data, std::vector<AffineModel>& models) const;
  State x0(int i) const { return State(&x0_[12 * static_cast<std::size_t>(i)]); }
  Input u_prev(int i) const { return Input(&u_prev_[12 * static_cast<std::size_t>(i)]); }
  bool first(int i) const { return first_[i] != 0; }
  int loop_iterations(int i) const { return static_cast<int>(iterations_[i]); }
  double loop_ms(int i) const { return ms_[i]; }
  int loop_status(int i) const { return static_cast<int>(status_[i]); }  // MpcStatus as int

  // Writes the log (atomically); WriteError on a failed write.
  void write(const std::string& path) const;
  // Reads a log; InputError naming the file and the object for a bad one.
  static QpLog read(const std::string& path);

 private:
  MpcSettings settings_;
  ModelStructure structure_;
  std::vector<double> x0_, u_prev_, x_ref_, A_, B_, c_, eff_M_, eff_tau0_, eff_tau_max_, ms_;
  std::vector<std::int64_t> stance_, first_, status_, iterations_;
};

// Replays a log's QPs through an Mpc of the log's settings with `backend` (and, if given, other
// QP solver settings): solve(i) in order i = 0, 1, … gives each logged QP, starting a fresh Mpc
// where the logged solve was a first one.
class QpLogReplay {
 public:
  // admm_iterations, ipm_iterations ≥ 0: the condensed backend's budgets instead of the log's.
  // active_set_iterations ≥ 0: MpcSettings::condensed_active_set_iterations instead of the log's.
  QpLogReplay(const QpLog& log, QpBackend backend, const qp::Settings* qp_settings = nullptr, int admm_iterations = -1,
              int ipm_iterations = -1, int active_set_iterations = -1);
  ~QpLogReplay();
  MpcStatus solve(int i);
  const Mpc& mpc() const { return *mpc_; }
  double last_ms() const { return last_ms_; }  // wall time of the last Mpc::solve, ms

 private:
  class Predictor;
  const QpLog& log_;
  MpcSettings settings_;
  std::shared_ptr<Predictor> predictor_;
  std::unique_ptr<Mpc> mpc_;
  double last_ms_ = 0.0;
};

}  // namespace pinnpc::mpc
