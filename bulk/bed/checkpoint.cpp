// Checkpoints of the bed: the complete state, so that a restart continues bitwise-identically.
//
// Layout: magic "STSLBED\0" (8 bytes), format version (u32), payload size (u64), payload,
// FNV-1a 64-bit checksum of the payload (u64). Payload: the scene (JSON), the engine's name, the
// clock, the engine's own state, the contact log, the sampler. A file with a wrong magic, version, size or
// checksum is refused. Native byte order and IEEE doubles (a checkpoint is for this machine
// kind; it is not an archive format).
#include <fmt/format.h>
#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <type_traits>

#include "bulk/bed/bed.hpp"
#include "bulk/run/checkpoint_io.hpp"
#include "bulk/bed/engines.hpp"

namespace stickslip::bulk {

namespace {

using namespace checkpoint_io;

constexpr char kMagic[8] = {'S', 'T', 'S', 'L', 'B', 'E', 'D', '\0'};
// 3: contact records carry delta_E_tangential; the event engine's cells (x, y, z) and canonical calendar.
// 4: the event engine's held-back samples (runs per particle and bin).
constexpr std::uint32_t kFormatVersion = 4;
constexpr std::size_t kRecordBytes = 330;                          // put_record's bytes per contact record
constexpr std::size_t kEngineStateReserve = std::size_t(4) << 20;  // a reserve, not a limit

void put_clock(Writer& w, const RunClock& c) {
  w.put<std::int32_t>(c.stage);
  w.put(c.step_in_stage);
  w.put(c.stage_start_time);
  w.put(c.time);
  w.put(c.total_steps);
  w.put(c.next_checkpoint);
}
void get_clock(Reader& r, RunClock& c) {
  c.stage = r.get<std::int32_t>();
  r.get(c.step_in_stage);
  r.get(c.stage_start_time);
  r.get(c.time);
  r.get(c.total_steps);
  r.get(c.next_checkpoint);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// The run

std::string Bed::serialize() const {
  // The file is built in one string, reserved for the contact log (most of a sampled run's bytes,
  // kRecordBytes each) and some room for the engine: growing it and then copying the payload into
  // the file took as long as writing it out.
  Writer w;
  w.out.reserve(sizeof kMagic + 64 + log_.records.size() * kRecordBytes + kEngineStateReserve);
  w.out.append(kMagic, sizeof kMagic);
  w.put(kFormatVersion);
  const std::size_t size_at = w.out.size();
  w.put<std::uint64_t>(0);  // the payload's size, written below
  const std::size_t payload_at = w.out.size();
  w.put_string(to_json(scene_).dump());
  w.put_string(std::string(engine_->name()));
  put_clock(w, clock_);
  engine_->write_state(w);
  w.put<std::uint64_t>(log_.records.size());
  for (const auto& rec : log_.records) put_record(w, rec);
  w.put(log_.ended);
  const Sampler::State& samples = sampler_.state();
  w.put(samples.samples);
  w.put(samples.samples_per_block);
  w.put_vector(samples.acc);
  w.put_vector(samples.block_samples);
  w.put_vector(samples.totals);

  const std::uint64_t payload = w.out.size() - payload_at;
  std::memcpy(w.out.data() + size_at, &payload, sizeof payload);
  w.put(fnv1a(w.out.data() + payload_at, payload));
  return std::move(w.out);
}

Bed Bed::deserialize(const std::string& bytes) {
  constexpr std::size_t header = sizeof kMagic + sizeof(std::uint32_t) + sizeof(std::uint64_t);
  if (bytes.size() < header + sizeof(std::uint64_t) || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    throw std::runtime_error("not a stickslip bed checkpoint (bad magic)");
  Reader head{bytes, sizeof kMagic, header};
  const auto version = head.get<std::uint32_t>();
  if (version != kFormatVersion)
    throw std::runtime_error(
        fmt::format("checkpoint format version {} is not supported (expected {})", version, kFormatVersion));
  const auto size = head.get<std::uint64_t>();
  if (size != bytes.size() - header - sizeof(std::uint64_t))
    throw std::runtime_error("checkpoint size does not match its header (truncated or corrupt)");
  std::uint64_t stored;
  std::memcpy(&stored, bytes.data() + header + size, sizeof stored);
  if (stored != fnv1a(bytes.data() + header, size)) throw std::runtime_error("checkpoint checksum mismatch (corrupt)");

  Reader r{bytes, header, header + size};
  Bed b;
  b.scene_ = scene_from_json(nlohmann::json::parse(r.get_string()));
  validate(b.scene_);
  b.engine_ = make_engine(b.scene_, nullptr);
  if (r.get_string() != b.engine_->name())
    throw std::runtime_error("checkpoint engine does not match its scene (corrupt)");
  get_clock(r, b.clock_);
  b.engine_->read_state(r);
  const auto n_records = r.get<std::uint64_t>();
  if (n_records > size) throw std::runtime_error("checkpoint is corrupt (contact records)");
  b.log_.capacity = b.scene_.max_contact_records;
  b.log_.records.resize(n_records);
  for (auto& rec : b.log_.records) get_record(r, rec);
  r.get(b.log_.ended);
  Sampler::State samples;
  r.get(samples.samples);
  r.get(samples.samples_per_block);
  r.get_vector(samples.acc);
  r.get_vector(samples.block_samples);
  r.get_vector(samples.totals);
  if (r.pos != r.end) throw std::runtime_error("checkpoint has trailing data (corrupt)");
  b.sampler_.init(b.scene_, b.planned_samples());
  if (!b.sampler_.restore(std::move(samples))) throw std::runtime_error("checkpoint is inconsistent with its scene");
  return b;
}

}  // namespace stickslip::bulk
