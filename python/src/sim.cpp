// _pinnpc: step-level access (docs/python.md "Step level"). The simulator (sim::Simulator) set
// up from a scenario as `pinnpc sim` sets it up (experiments::prepare_simulator), its
// measurement as read-only numpy views of the simulator's own RobotMeasurement (no copy), the
// truth, the events; every shipped controller built by the registry's factory
// (experiments::make_controller) with its telemetry; the fall check and the C++ loop
// (closed_loop::run_loop) for comparison.
//
// Hot path of a Python loop (measure → controller.step → simulator.step): measure() returns a
// view object over the simulator's measurement, Controller.step writes the efforts into the
// controller's own buffer and returns a numpy view of it (overwritten by the next step),
// Simulator.step reads a (12,) float64 array in place. Nothing is copied but the 12 efforts.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>

#include "bindings.hpp"
#include "closed_loop/loop.hpp"
#include "control/controller.hpp"
#include "experiments/scenario/controller_factory.hpp"
#include "experiments/scenario/scenario.hpp"
#include "experiments/scenario/setup.hpp"
#include "sim/simulator.hpp"

namespace py = pybind11;

namespace pinnpc::python {

namespace {

using experiments::Scenario;

// A simulator with the scenario it was set up from (reset() returns to its initial condition).
struct SimHandle {
  Scenario scenario;
  sim::Simulator sim;
  explicit SimHandle(const Scenario& sc) : scenario(sc), sim(sc.robot, experiments::sim_settings(sc)) {
    experiments::prepare_simulator(scenario, sim);
  }
};

// The measurement of a simulator, viewed (valid while the simulator lives; updated in place by
// the next measure()).
struct MeasurementView {
  const RobotMeasurement* m = nullptr;
};

// A read-only numpy view of `n` doubles of `owner` with the given shape and strides (bytes).
py::array view(const double* data, std::vector<py::ssize_t> shape, std::vector<py::ssize_t> strides,
               py::handle owner) {
  py::array a(py::dtype::of<double>(), std::move(shape), std::move(strides), data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}
py::array vec_view(const double* data, py::ssize_t n, py::handle owner) { return view(data, {n}, {8}, owner); }
// std::array<Vec3, 4> → (4, 3); std::array<Mat3, 4> (column-major) → (4, 3, 3) [leg, row, col].
py::array legs3_view(const std::array<Vec3, kNumLegs>& v, py::handle owner) {
  return view(v[0].data(), {kNumLegs, 3}, {static_cast<py::ssize_t>(sizeof(Vec3)), 8}, owner);
}
py::array legs33_view(const std::array<Mat3, kNumLegs>& v, py::handle owner) {
  return view(v[0].data(), {kNumLegs, 3, 3}, {static_cast<py::ssize_t>(sizeof(Mat3)), 8, 24}, owner);
}
Eigen::Vector4d wxyz(const Quat& q) { return {q.w(), q.x(), q.y(), q.z()}; }

void bind_measurement(py::module_& m) {
  using MV = MeasurementView;
  py::class_<MV>(m, "Measurement", "RobotMeasurement (src/common/robot_measurement.hpp), viewed")
      .def_property_readonly("t", [](const MV& v) { return v.m->t; })
      .def_property_readonly("q", [](py::object s) { return vec_view(s.cast<MV&>().m->q.data(), 12, s); })
      .def_property_readonly("qd", [](py::object s) { return vec_view(s.cast<MV&>().m->qd.data(), 12, s); })
      .def_property_readonly("tau", [](py::object s) { return vec_view(s.cast<MV&>().m->tau.data(), 12, s); })
      .def_property_readonly("imu_quat_wxyz", [](const MV& v) { return wxyz(v.m->imu_quat); })
      .def_property_readonly("imu_gyro", [](py::object s) { return vec_view(s.cast<MV&>().m->imu_gyro.data(), 3, s); })
      .def_property_readonly("imu_acc", [](py::object s) { return vec_view(s.cast<MV&>().m->imu_acc.data(), 3, s); })
      .def_property_readonly("p_WB", [](py::object s) { return vec_view(s.cast<MV&>().m->p_WB.data(), 3, s); })
      .def_property_readonly("quat_WB_wxyz", [](const MV& v) { return wxyz(v.m->quat_WB); })
      .def_property_readonly("v_WB", [](py::object s) { return vec_view(s.cast<MV&>().m->v_WB.data(), 3, s); })
      .def_property_readonly("omega_W", [](py::object s) { return vec_view(s.cast<MV&>().m->omega_W.data(), 3, s); })
      .def_property_readonly("omega_B", [](py::object s) { return vec_view(s.cast<MV&>().m->omega_B.data(), 3, s); })
      .def_property_readonly("p_WF", [](py::object s) { return legs3_view(s.cast<MV&>().m->p_WF, s); })
      .def_property_readonly("v_WF", [](py::object s) { return legs3_view(s.cast<MV&>().m->v_WF, s); })
      .def_property_readonly("J_F", [](py::object s) { return legs33_view(s.cast<MV&>().m->J_F, s); })
      .def_property_readonly("r_BF_B", [](py::object s) { return legs3_view(s.cast<MV&>().m->r_BF_B, s); })
      .def_property_readonly("J_BF_B", [](py::object s) { return legs33_view(s.cast<MV&>().m->J_BF_B, s); })
      .def_property_readonly("tau_gravity",
                             [](py::object s) { return vec_view(s.cast<MV&>().m->tau_gravity.data(), 12, s); })
      .def_property_readonly("com_robot_B",
                             [](py::object s) { return vec_view(s.cast<MV&>().m->com_robot_B.data(), 3, s); })
      .def_property_readonly("contact", [](const MV& v) { return v.m->contact; })
      .def_property_readonly("F_contact_W", [](py::object s) { return legs3_view(s.cast<MV&>().m->F_contact_W, s); })
      .def("truth_state", [](const MV& v) { return State(closed_loop::truth_state(*v.m)); },
           "x (12) = [p, Θ (ZYX, wrapped), v, ω] of the base, world frame (closed_loop::truth_state)");
}

// The (12,) efforts of a numpy array (copied into an aligned Vec12 on the stack: numpy's data
// need not have Eigen's alignment).
Vec12 efforts(const py::array_t<double, py::array::c_style | py::array::forcecast>& tau) {
  if (tau.ndim() != 1 || tau.shape(0) != 12)
    throw py::value_error("tau: expected a (12,) array of joint efforts, got shape " +
                          std::string(py::str(py::tuple(py::cast(std::vector<py::ssize_t>(
                              tau.shape(), tau.shape() + tau.ndim()))))));
  return Eigen::Map<const Vec12>(tau.data());
}

sim::PayloadSpec payload_of(double mass_kg, const Vec3& com_offset_B) {
  sim::PayloadSpec p;
  p.mass_kg = mass_kg;
  p.com_offset_B = com_offset_B;
  return p;
}

void bind_simulator(py::module_& m) {
  py::class_<SimHandle>(m, "Simulator", "sim::Simulator set up from a scenario (its robot, payload, noise, events)")
      .def(py::init<const Scenario&>(), py::arg("scenario"))
      .def("reset", [](SimHandle& h) { experiments::prepare_simulator(h.scenario, h.sim); },
           "back to the scenario's initial condition (standing, payload, noise re-seeded, events re-armed)")
      .def("measure", [](SimHandle& h) { return MeasurementView{&h.sim.measure()}; }, py::keep_alive<0, 1>())
      .def("step", [](SimHandle& h, const py::array_t<double, py::array::c_style | py::array::forcecast>& tau) {
        h.sim.step(efforts(tau));
      }, py::arg("tau"))
      .def_property_readonly("time", [](const SimHandle& h) { return h.sim.time(); })
      .def_property_readonly("timestep", [](const SimHandle& h) { return h.sim.timestep(); })
      .def_property_readonly("scenario", [](const SimHandle& h) { return h.scenario; })
      .def_property_readonly("total_mass", [](const SimHandle& h) { return h.sim.total_mass(); })
      .def_property_readonly("com_W", [](const SimHandle& h) { return h.sim.com_W(); })
      .def_property_readonly("payload_mass_kg", [](const SimHandle& h) { return h.sim.payload().mass_kg; })
      .def_property_readonly("payload_com_offset_B", [](const SimHandle& h) { return h.sim.payload().com_offset_B; })
      .def("set_payload", [](SimHandle& h, double mass, const Vec3& com) { h.sim.set_payload(payload_of(mass, com)); },
           py::arg("mass_kg"), py::arg("com_offset_B") = Vec3::Zero())
      .def("set_events", [](SimHandle& h, const std::vector<std::tuple<double, double, Vec3>>& pushes,
                            const std::vector<std::tuple<double, double, Vec3>>& loads) {
        std::vector<sim::PushEvent> p;
        for (const auto& [t, d, f] : pushes) p.push_back({t, d, f});
        std::vector<sim::PayloadEvent> l;
        for (const auto& [t, mass, com] : loads) l.push_back({t, payload_of(mass, com)});
        h.sim.set_events(std::move(p), std::move(l));
      }, py::arg("pushes"), py::arg("payload_events"),
         "replaces the events: pushes (time s, duration s, force_W N), payload changes (time s, mass kg, com_offset_B m)")
      .def("foot_contacts", [](const SimHandle& h) {
        py::list out;
        for (const sim::FootContactTruth& c : h.sim.foot_contacts())
          out.append(py::dict(py::arg("touching") = c.touching, py::arg("penetration_m") = c.penetration_m,
                              py::arg("normal_force_N") = c.normal_force_N));
        return out;
      }, "per leg (LF, RF, LH, RH), the truth of the floor contact (sim::FootContactTruth)")
      .def("momentum", [](SimHandle& h) {
        const sim::Momentum p = h.sim.momentum();
        return py::make_tuple(p.linear_W, p.angular_W);
      }, "(linear_W kg·m/s, angular_W kg·m²/s about the CoM) of robot + payload")
      .def_property_readonly("torso_contact", [](const SimHandle& h) { return h.sim.torso_contact(); })
      .def_property_readonly("diverged", [](const SimHandle& h) { return h.sim.diverged(); })
      .def("ground_height", [](const SimHandle& h, double x, double y) { return h.sim.ground_height(x, y); })
      .def_property_readonly("qpos", [](const SimHandle& h) { return h.sim.qpos(); })
      .def_property_readonly("qvel", [](const SimHandle& h) { return h.sim.qvel(); })
      .def("set_state", [](SimHandle& h, const VecX& qpos, const VecX& qvel) { h.sim.set_state(qpos, qvel); })
      .def_property_readonly("effort_limit", [](const SimHandle& h) { return h.sim.description().effort_limit; })
      .def_property_readonly("q_stand", [](const SimHandle& h) { return h.sim.description().q_stand; })
      .def_property_readonly("robot_mass_kg", [](const SimHandle& h) { return h.sim.description().mass_total; });
}

// A shipped controller with its output buffer.
struct ControllerHandle {
  std::unique_ptr<control::Controller> c;
  Vec12 tau = Vec12::Zero();
};

void bind_telemetry(py::module_& m) {
  using T = control::ControllerTelemetry;
  py::class_<T>(m, "Telemetry", "control::ControllerTelemetry (src/control/controller.hpp)")
      .def_readonly("x", &T::x)
      .def_readonly("x_ref", &T::x_ref)
      .def_readonly("u_cmd", &T::u_cmd)
      .def_readonly("stance", &T::stance)
      .def_readonly("tracking", &T::tracking)
      .def_readonly("mpc_ms", &T::mpc_ms)
      .def_readonly("mpc_status", &T::mpc_status)
      .def_readonly("mass_est_kg", &T::mass_est_kg)
      .def_readonly("p_est", &T::p_est)
      .def_readonly("offset_est_m", &T::offset_est_m)
      .def_readonly("identification_done", &T::identification_done)
      .def_readonly("identification_settled_s", &T::identification_settled_s)
      .def_readonly("effort_ratio", &T::effort_ratio);
}

void bind_controller(py::module_& m) {
  using H = ControllerHandle;
  py::class_<H>(m, "Controller", "a shipped controller (control::Controller) built as the scenario names it")
      .def(py::init([](const SimHandle& s) {
        auto h = std::make_unique<H>();
        h->c = experiments::make_controller(s.scenario, s.sim.description(), experiments::payload_spec(s.scenario.payload));
        return h;
      }), py::arg("simulator"), py::keep_alive<1, 2>())  // the controller keeps its simulator alive
      .def("reset", [](H& h, const MeasurementView& v) { h.c->reset(*v.m); }, py::arg("measurement"))
      .def("step", [](py::object self, const MeasurementView& v) {
        H& h = self.cast<H&>();
        h.c->step(*v.m, h.tau);
        return py::array(py::dtype::of<double>(), {12}, {8}, h.tau.data(), self);
      }, py::arg("measurement"), "the efforts (12), a view of the controller's buffer: copy to keep past the next step")
      .def_property_readonly("telemetry", [](const H& h) -> const control::ControllerTelemetry& { return h.c->telemetry(); },
                             py::return_value_policy::reference_internal)
      .def_property_readonly("identifies_payload", [](const H& h) { return h.c->identifies_payload(); });
}

void bind_loop(py::module_& m) {
  using F = closed_loop::FallCriteria;
  py::class_<F>(m, "FallCriteria", "closed_loop::FallCriteria (src/closed_loop/loop.hpp)")
      .def(py::init([](double reference_height_m) {
        F f;
        f.reference_height_m = reference_height_m;
        f.validate();
        return f;
      }), py::arg("reference_height_m") = 0.38)
      .def_readwrite("height_fraction", &F::height_fraction)
      .def_readwrite("reference_height_m", &F::reference_height_m)
      .def_readwrite("max_tilt_rad", &F::max_tilt_rad)
      .def_readwrite("torso_contact", &F::torso_contact)
      .def("fell", [](const F& f, const SimHandle& s, const MeasurementView& v) { return f.fell(s.sim, *v.m); });
  py::class_<closed_loop::LoopResult>(m, "LoopResult")
      .def_readonly("ticks", &closed_loop::LoopResult::ticks)
      .def_readonly("fell", &closed_loop::LoopResult::fell)
      .def_readonly("fell_time_s", &closed_loop::LoopResult::fell_time_s);
  m.def("run_loop", [](SimHandle& s, ControllerHandle& c, double duration_s, const F& criteria) {
    py::gil_scoped_release release;
    return closed_loop::run_loop(s.sim, *c.c, duration_s, criteria);
  }, py::arg("simulator"), py::arg("controller"), py::arg("duration_s"), py::arg("criteria"),
        "the C++ loop (closed_loop::run_loop, no observer): what a Python loop is compared with");
}

}  // namespace

void bind_sim(py::module_& m) {
  bind_measurement(m);
  bind_simulator(m);
  bind_telemetry(m);
  bind_controller(m);
  bind_loop(m);
}

}  // namespace pinnpc::python
