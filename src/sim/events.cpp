#include "sim/simulator_impl.hpp"

#include <algorithm>
#include <cmath>

namespace pinnpc::sim {

bool Simulator::Impl::due(double t_event) const { return d->time >= t_event - 0.5 * m->opt.timestep; }

// Position/velocity stages at the current time, after applying the payload events due.
void Simulator::Impl::ensure_pv() noexcept {
  while (next_payload_event < payload_events.size() && due(payload_events[next_payload_event].time))
    apply_payload(payload_events[next_payload_event++].payload);
  if (!pv_current) {
    mj_step1(m, d);
    pv_current = true;
  }
}

void Simulator::set_events(std::vector<PushEvent> pushes, std::vector<PayloadEvent> payload_events) {
  for (std::size_t i = 0; i < pushes.size(); ++i) {
    const PushEvent& e = pushes[i];
    const std::string f = "pushes[" + std::to_string(i) + "].";
    if (!std::isfinite(e.time) || e.time < 0.0)
      throw InputError("", f + "time", "expected a finite time ≥ 0 s, got " + format_value(e.time));
    if (!std::isfinite(e.duration) || e.duration <= 0.0)
      throw InputError("", f + "duration", "expected a finite duration > 0 s, got " + format_value(e.duration));
    if (!e.force_W.allFinite()) throw InputError("", f + "force", "expected finite values (N), got non-finite");
  }
  for (std::size_t i = 0; i < payload_events.size(); ++i) {
    const PayloadEvent& e = payload_events[i];
    const std::string f = "payload_events[" + std::to_string(i) + "].";
    if (!std::isfinite(e.time) || e.time < 0.0)
      throw InputError("", f + "time", "expected a finite time ≥ 0 s, got " + format_value(e.time));
    try {
      e.payload.validate();
    } catch (const InputError& err) {
      throw InputError("", f + err.field(), err.what());
    }
  }
  std::stable_sort(payload_events.begin(), payload_events.end(),
                   [](const PayloadEvent& a, const PayloadEvent& b) { return a.time < b.time; });
  impl_->pushes = std::move(pushes);
  impl_->payload_events = std::move(payload_events);
  impl_->next_payload_event = 0;
  while (impl_->next_payload_event < impl_->payload_events.size() &&
         impl_->payload_events[impl_->next_payload_event].time < impl_->d->time -
                                                                     0.5 * impl_->m->opt.timestep)
    ++impl_->next_payload_event;
}

}  // namespace pinnpc::sim
