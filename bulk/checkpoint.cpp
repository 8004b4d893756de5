// Checkpoints of the bed: the complete state, so that a restart continues bitwise-identically.
//
// Layout: magic "STSLBED\0" (8 bytes), format version (u32), payload size (u64), payload,
// FNV-1a 64-bit checksum of the payload (u64). A file with a wrong magic, version, size or
// checksum is refused. Native byte order and IEEE doubles (a checkpoint is for this machine
// kind; it is not an archive format).
#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <type_traits>

#include "bulk/bed.hpp"

namespace stickslip::bulk {

namespace {

constexpr char kMagic[8] = {'S', 'T', 'S', 'L', 'B', 'E', 'D', '\0'};
constexpr std::uint32_t kFormatVersion = 1;

std::uint64_t fnv1a(const char* data, std::size_t n) {
  std::uint64_t h = 1469598103934665603ULL;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ULL;
  }
  return h;
}

struct Writer {
  std::string out;
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<std::uint64_t>(v.size());
    if (!v.empty()) out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void put_string(const std::string& s) {
    put<std::uint64_t>(s.size());
    out.append(s);
  }
};

struct Reader {
  const std::string& in;
  std::size_t pos = 0;
  std::size_t end = 0;
  void need(std::size_t n) {
    if (n > end - pos) throw std::runtime_error("checkpoint is truncated or corrupt");
  }
  template <class T>
  T get() {
    T v;
    need(sizeof v);
    std::memcpy(&v, in.data() + pos, sizeof v);
    pos += sizeof v;
    return v;
  }
  template <class T>
  void get(T& v) {
    v = get<T>();
  }
  template <class T>
  void get_vector(std::vector<T>& v) {
    const auto n = get<std::uint64_t>();
    if (n > (end - pos) / sizeof(T)) throw std::runtime_error("checkpoint is truncated or corrupt");
    v.resize(n);
    if (n > 0) std::memcpy(v.data(), in.data() + pos, n * sizeof(T));  // memcpy from/to null is UB even for 0 bytes
    pos += n * sizeof(T);
  }
  std::string get_string() {
    const auto n = get<std::uint64_t>();
    need(n);
    std::string s = in.substr(pos, n);
    pos += n;
    return s;
  }
};

// Structs with padding are written field by field, so that the bytes (and the checksum) depend
// only on the state: two identical runs give identical checkpoints.
void put_state(Writer& w, const collision::BodyState& b) {
  w.put(b.v_i);
  w.put(b.v_j);
  w.put(b.omega_i);
  w.put(b.omega_j);
}
void get_state(Reader& r, collision::BodyState& b) {
  r.get(b.v_i);
  r.get(b.v_j);
  r.get(b.omega_i);
  r.get(b.omega_j);
}
void put_record(Writer& w, const ContactRecord& c) {
  w.put<std::int32_t>(c.i);
  w.put<std::int32_t>(c.j);
  w.put(c.t_start);
  w.put(c.t_end);
  w.put(c.normal);
  put_state(w, c.pre);
  put_state(w, c.post);
  w.put<std::uint8_t>(c.binary);
  w.put<std::uint8_t>(static_cast<std::uint8_t>(c.regime));
  for (double v : {c.sliding_fraction, c.impact_angle_deg, c.e_n, c.beta, c.delta_E, c.exchange, c.theta,
                   c.delta_translational, c.delta_rotational, c.speed})
    w.put(v);
}
void get_record(Reader& r, ContactRecord& c) {
  c.i = r.get<std::int32_t>();
  c.j = r.get<std::int32_t>();
  r.get(c.t_start);
  r.get(c.t_end);
  r.get(c.normal);
  get_state(r, c.pre);
  get_state(r, c.post);
  c.binary = r.get<std::uint8_t>() != 0;
  c.regime = static_cast<collision::Regime>(r.get<std::uint8_t>());
  for (double* v : {&c.sliding_fraction, &c.impact_angle_deg, &c.e_n, &c.beta, &c.delta_E, &c.exchange, &c.theta,
                    &c.delta_translational, &c.delta_rotational, &c.speed})
    r.get(*v);
}
void put_phases(Writer& w, const std::vector<collision::ContactPhase>& phases) {
  w.put<std::uint64_t>(phases.size());
  for (const auto& p : phases) {
    w.put(p.t_start);
    w.put(p.t_end);
    w.put<std::uint8_t>(p.sliding);
  }
}
void get_phases(Reader& r, std::vector<collision::ContactPhase>& phases) {
  const auto n = r.get<std::uint64_t>();
  r.need(n * 17);
  phases.resize(n);
  for (auto& p : phases) {
    r.get(p.t_start);
    r.get(p.t_end);
    p.sliding = r.get<std::uint8_t>() != 0;
  }
}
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

std::string Bed::serialize() const {
  Writer w;
  w.put_string(to_json(scene_).dump());
  put_clock(w, clock_);
  w.put<std::int32_t>(n_);
  w.put_vector(x_);
  w.put_vector(v_);
  w.put_vector(w_);
  w.put_vector(f_);
  w.put_vector(torque_);
  w.put_vector(x_build_);
  w.put_vector(pairs_.offsets);
  w.put_vector(pairs_.owner);
  w.put_vector(pairs_.partner);
  w.put_vector(pairs_.shift);
  w.put_vector(pairs_.history);
  w.put_vector(pairs_.touch);
  w.put_vector(pairs_.record);
  w.put_vector(wall_candidates_);
  w.put<std::uint8_t>(top_wall_active_);
  w.put_vector(wall_history_);
  w.put_vector(top_history_);
  w.put_vector(wall_touch_);
  w.put_vector(top_touch_);
  w.put_vector(wall_record_);
  w.put_vector(top_record_);
  w.put<std::uint64_t>(active_.size());
  for (const auto& a : active_) {
    put_record(w, a.rec);
    w.put(a.slip_direction);
    put_phases(w, a.phases);
    w.put(a.repulsive_end);
    w.put<std::uint8_t>(a.slip_reversed);
    w.put(a.slip_reversal_time);
    w.put(a.steps);
    w.put<std::uint8_t>(a.in_use);
  }
  w.put_vector(free_active_);
  w.put_vector(active_list_);
  w.put<std::uint64_t>(records_.size());
  for (const auto& rec : records_) put_record(w, rec);
  w.put(contacts_ended_);
  w.put(builds_);
  w.put(sampler_.samples);
  w.put(sampler_.samples_per_block);
  w.put_vector(sampler_.acc);
  w.put_vector(sampler_.block_samples);
  w.put_vector(sampler_.totals);

  std::string file(kMagic, sizeof kMagic);
  Writer head;
  head.put(kFormatVersion);
  head.put<std::uint64_t>(w.out.size());
  file += head.out;
  file += w.out;
  Writer tail;
  tail.put(fnv1a(w.out.data(), w.out.size()));
  file += tail.out;
  return file;
}

Bed Bed::deserialize(const std::string& bytes) {
  constexpr std::size_t header = sizeof kMagic + sizeof(std::uint32_t) + sizeof(std::uint64_t);
  if (bytes.size() < header + sizeof(std::uint64_t) || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    throw std::runtime_error("not a stickslip bed checkpoint (bad magic)");
  Reader head{bytes, sizeof kMagic, header};
  const auto version = head.get<std::uint32_t>();
  if (version != kFormatVersion)
    throw std::runtime_error("checkpoint format version " + std::to_string(version) + " is not supported (expected " +
                             std::to_string(kFormatVersion) + ")");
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
  b.init_coefficients();
  get_clock(r, b.clock_);
  b.n_ = r.get<std::int32_t>();
  r.get_vector(b.x_);
  r.get_vector(b.v_);
  r.get_vector(b.w_);
  r.get_vector(b.f_);
  r.get_vector(b.torque_);
  r.get_vector(b.x_build_);
  r.get_vector(b.pairs_.offsets);
  r.get_vector(b.pairs_.owner);
  r.get_vector(b.pairs_.partner);
  r.get_vector(b.pairs_.shift);
  r.get_vector(b.pairs_.history);
  r.get_vector(b.pairs_.touch);
  r.get_vector(b.pairs_.record);
  r.get_vector(b.wall_candidates_);
  b.top_wall_active_ = r.get<std::uint8_t>() != 0;
  r.get_vector(b.wall_history_);
  r.get_vector(b.top_history_);
  r.get_vector(b.wall_touch_);
  r.get_vector(b.top_touch_);
  r.get_vector(b.wall_record_);
  r.get_vector(b.top_record_);
  const auto n_active = r.get<std::uint64_t>();
  if (n_active > size) throw std::runtime_error("checkpoint is corrupt (active contacts)");
  b.active_.resize(n_active);
  for (auto& a : b.active_) {
    get_record(r, a.rec);
    r.get(a.slip_direction);
    get_phases(r, a.phases);
    r.get(a.repulsive_end);
    a.slip_reversed = r.get<std::uint8_t>() != 0;
    r.get(a.slip_reversal_time);
    r.get(a.steps);
    a.in_use = r.get<std::uint8_t>() != 0;
  }
  r.get_vector(b.free_active_);
  r.get_vector(b.active_list_);
  const auto n_records = r.get<std::uint64_t>();
  if (n_records > size) throw std::runtime_error("checkpoint is corrupt (contact records)");
  b.records_.resize(n_records);
  for (auto& rec : b.records_) get_record(r, rec);
  r.get(b.contacts_ended_);
  r.get(b.builds_);
  b.sampler_.init(b.scene_, b.planned_samples());
  r.get(b.sampler_.samples);
  r.get(b.sampler_.samples_per_block);
  r.get_vector(b.sampler_.acc);
  r.get_vector(b.sampler_.block_samples);
  r.get_vector(b.sampler_.totals);
  if (r.pos != r.end) throw std::runtime_error("checkpoint has trailing data (corrupt)");
  const std::size_t n = static_cast<std::size_t>(b.n_);
  if (b.x_.size() != n || b.v_.size() != n || b.w_.size() != n || b.pairs_.offsets.size() != n + 1 ||
      b.pairs_.owner.size() != b.pairs_.partner.size() || b.pairs_.shift.size() != b.pairs_.partner.size() ||
      b.pairs_.history.size() != b.pairs_.partner.size() || b.pairs_.touch.size() != b.pairs_.partner.size() ||
      b.pairs_.record.size() != b.pairs_.partner.size() ||
      b.sampler_.acc.size() != static_cast<std::size_t>(b.sampler_.blocks) * b.sampler_.bins * kBinFields)
    throw std::runtime_error("checkpoint is inconsistent with its scene");
  return b;
}

}  // namespace stickslip::bulk
