#pragma once
// The engines of a run: the factory that makes the one a scene names, and the memory a run of a
// scene needs (each engine estimates its own state; the run adds its profile bins and records).
#include <cstdint>
#include <memory>

#include "bulk/run/engine.hpp"

namespace stickslip::bulk {

// The engine the scene names (scene.engine), starting from `initial`; with `initial` == nullptr
// an empty engine to be filled by read_state.
std::unique_ptr<Engine> make_engine(const Scene& scene, const Particles* initial);

// Memory a run of the scene needs, estimated from the engine's per-particle state (soft: the state,
// forces, histories and ~8 Verlet-list entries per particle; event: the state and ~8 scheduled
// events per particle), the profile bins up to the lid and the stored contact records, with a margin of 2.
std::uint64_t estimated_memory_bytes(const Scene& scene);
// The memory this process may use: the smaller of its address-space limit (RLIMIT_AS) and the
// machine's physical memory.
std::uint64_t available_memory_bytes();
// Throws ParameterError naming the key of the largest part (number_density, top_wall_height or
// max_contact_records) when the estimate exceeds `available`, before
// anything is allocated or written.
void require_memory(const Scene& scene, std::uint64_t available);

}  // namespace stickslip::bulk
