#pragma once
// The PINN's training dataset (paper Sec. IV-B; docs/data.md): simulated trots under
// payloads drawn uniformly, generated in parallel and deterministically.
//
// Per instance i (of `instances`), attempt a (0, then 1, 2, … after falls):
//   payload   m_p ~ U[payload.mass], CoM offset x, y ~ U[payload.com_offset_xy], z fixed,
//             from the stream (seed, i): the same for every attempt, so replacing a fallen
//             attempt keeps the payload distribution uniform;
//   commands  yaw₀, forward speed, height, pitch ~ U[ranges], pushes (count, force, duration,
//             one per equal slot of the recorded window), from the stream (seed, i, a); with
//             excitation.speed_interval, new speeds ~ U[speed] every U[speed_interval] s of the
//             trot (their own stream);
//   dither    with excitation.force_dither: a band-limited random force d (ForceDither, its own
//             stream (seed, i, a)) added during the record to the commanded force of every leg
//             the controller has in stance and in contact, as joint efforts −J_Fᵀ d (the leg
//             controller's stance law); the recorded u_cmd includes it;
//   run       a fresh robot standing at heading yaw₀ with the payload → identification phase
//             (OPI: control::IdentifyOnlyController until it hands over; or the
//             truth) → the trotting controller (experiments::make_controller, its model given
//             ω̂, the truth or nothing per controller.mass_model) → `duration` s recorded at
//             `sample_rate` from the first tick the controller reports tracking.
//   A fall (closed_loop::FallCriteria, config.fall: height, tilt, torso contact, divergence) discards the
//   attempt; it is logged and the next attempt runs, up to replacement.max_attempts.
//
// Determinism: each instance depends only on (config, i, a); workers (one Simulator and
// controller each) share nothing; the file is written in index order by one thread and has
// no timestamps. The same configuration gives byte-identical files for any thread count,
// and merging the shards of a run gives the unsharded file byte for byte.
//
// The parts, one file each: datagen_config (the YAML keys), datagen_draw (the seeded draws),
// datagen_episode (one attempt on closed_loop::run_loop), datagen_pool (the parallel
// generation and its metrics), datagen_merge (shards into one file), datagen_check (the SRB
// model's residual on a dataset; the residual is pinn::pair_model_residual).
#include "experiments/datagen/check.hpp"
#include "experiments/datagen/config.hpp"
#include "experiments/datagen/draw.hpp"
#include "experiments/datagen/episode.hpp"
#include "experiments/datagen/merge.hpp"
#include "experiments/datagen/pool.hpp"
