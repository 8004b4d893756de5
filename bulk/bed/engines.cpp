#include "bulk/bed/engines.hpp"

#include "bulk/event/event_engine.hpp"
#include "bulk/sampling/sampler.hpp"
#include "bulk/soft/soft_engine.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <fmt/format.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace stickslip::bulk {

std::unique_ptr<Engine> make_engine(const Scene& scene, const Particles* initial) {
  if (scene.engine == EngineKind::event) return std::make_unique<EventEngine>(scene, initial);
  return std::make_unique<SoftEngine>(scene, initial);
}

namespace {

// The estimate's parts in bytes, in double (a scene's values can make them overflow 64 bits), each
// with the scene key that sets it, for require_memory to name the one that dominates.
struct MemoryPart {
  const char* key;
  double bytes;
};
std::array<MemoryPart, 3> memory_parts(const Scene& scene) {
  const double state = scene.engine == EngineKind::soft ? SoftEngine::estimated_state_bytes(scene)
                                                        : EventEngine::estimated_state_bytes(scene);
  // The profile bins, H/bin_width + 1 of kBinFields doubles per block, held three times (the sampler,
  // its view with the event engine's held-back samples, and the serialized checkpoint).
  const double bins = std::ceil((scene.top_wall_height - scene.wall_min()) / scene.bin_width) + 1.0;
  const double profiles = 3.0 * scene.blocks * bins * (kBinFields * sizeof(double));
  const double records = static_cast<double>(scene.max_contact_records) * sizeof(ContactRecord);
  return {{{"number_density", state}, {"top_wall_height", profiles}, {"max_contact_records", records}}};
}

}  // namespace

std::uint64_t estimated_memory_bytes(const Scene& scene) {
  double total = 0;
  for (const MemoryPart& p : memory_parts(scene)) total += p.bytes;
  total *= 2;  // margin
  return total >= 1.8e19 ? UINT64_MAX : static_cast<std::uint64_t>(total);
}

std::uint64_t available_memory_bytes() {
  std::uint64_t available = UINT64_MAX;
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  if (pages > 0 && page > 0) available = static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
  rlimit limit{};
  if (::getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY)
    available = std::min<std::uint64_t>(available, limit.rlim_cur);
  return available;
}

void require_memory(const Scene& scene, std::uint64_t available) {
  const std::uint64_t need = estimated_memory_bytes(scene);
  if (need <= available) return;
  const auto parts = memory_parts(scene);
  const MemoryPart& top = *std::max_element(parts.begin(), parts.end(),
                                            [](const MemoryPart& a, const MemoryPart& b) { return a.bytes < b.bytes; });
  const std::string key = top.key;
  const std::string what =
      key == "number_density" ? fmt::format("N = Nd^2 L^2 = {} spheres", scene.particle_count())
      : key == "top_wall_height"
          ? fmt::format("{:.3g} profile bins of bin_width {:g} up to H in {} blocks",
                        std::ceil((scene.top_wall_height - scene.wall_min()) / scene.bin_width) + 1.0, scene.bin_width,
                        scene.blocks)
          : fmt::format("{} stored contact records", scene.max_contact_records);
  const std::string text =
      fmt::format("a scene within the {:.3g} GB this process may use: {} need about {:.3g} GB (engine {})",
                  available / 1e9, what, 2 * top.bytes / 1e9, to_string(scene.engine));
  const double value = key == "number_density"    ? scene.number_density
                       : key == "top_wall_height" ? scene.top_wall_height
                                                  : static_cast<double>(scene.max_contact_records);
  throw contact::ParameterError(key, value, text);
}

}  // namespace stickslip::bulk
