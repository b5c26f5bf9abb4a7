#pragma once
// Training pairs of the PINN (paper Sec. IV-B, PINC style): inputs {x₀, u, r_c, T, ω̂} and
// the label x(T), with u and r_c held constant over the window. Struct of arrays, row-major,
// one row per pair. Produced by the dataset reader (pinn/dataset.hpp), consumed by the
// trainer and by eval-model.
#include <cstdint>
#include <vector>

namespace pinnpc::pinn {

struct TrainingPairs {
  std::size_t size() const { return T.size(); }
  std::vector<double> x0;   // (n × 12) initial state [p, Θ, v, ω_W] (docs/design.md)
  std::vector<double> u;    // (n × 12) foot forces held over the window, world, N
  std::vector<double> r_c;  // (n × 12) foot positions minus base origin at the window start, world, m
  std::vector<double> T;    // (n) window length, s
  std::vector<double> w;    // (n × 4) payload parameters ω̂ = [m̂_p, p̂(3)] the network is given
  std::vector<double> w_true;  // (n × 4) the simulator's truth ω, for evaluation
  std::vector<double> r_p;     // (n × 3) identified payload CoM, torso frame, from the base origin, m
                               // (composite physics; empty: not known, paper physics only)
  std::vector<double> r_p_true;  // (n × 3) the simulator's payload CoM, same frame (may be empty)
  std::vector<double> stance;  // (n × 4) planned stance (0/1) of LF, RF, LH, RH at the window start
                               // (contact inputs; may be empty: all feet in stance)
  std::vector<double> xT;   // (n × 12) label: the recorded state T after x₀
  std::vector<std::int64_t> instance;  // (n) dataset instance index of each pair
  std::vector<std::int64_t> k0;        // (n) sample index of x₀ within its instance
};

}  // namespace pinnpc::pinn
