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
    out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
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
    std::memcpy(v.data(), in.data() + pos, n * sizeof(T));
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

// ContactRecord holds enums and PODs only.
static_assert(std::is_trivially_copyable_v<ContactRecord>);

}  // namespace

std::string Bed::serialize() const {
  Writer w;
  w.put_string(to_json(scene_).dump());
  w.put(clock_);
  w.put<std::int32_t>(n_);
  w.put_vector(x_);
  w.put_vector(v_);
  w.put_vector(w_);
  w.put_vector(f_);
  w.put_vector(torque_);
  w.put_vector(x_build_);
  w.put_vector(pairs_.offsets);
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
    w.put(a.rec);
    w.put(a.slip_direction);
    w.put_vector(a.phases);
    w.put(a.repulsive_end);
    w.put<std::uint8_t>(a.slip_reversed);
    w.put(a.slip_reversal_time);
    w.put(a.steps);
    w.put<std::uint8_t>(a.in_use);
  }
  w.put_vector(free_active_);
  w.put_vector(active_list_);
  w.put_vector(records_);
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
  r.get(b.clock_);
  b.n_ = r.get<std::int32_t>();
  r.get_vector(b.x_);
  r.get_vector(b.v_);
  r.get_vector(b.w_);
  r.get_vector(b.f_);
  r.get_vector(b.torque_);
  r.get_vector(b.x_build_);
  r.get_vector(b.pairs_.offsets);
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
    r.get(a.rec);
    r.get(a.slip_direction);
    r.get_vector(a.phases);
    r.get(a.repulsive_end);
    a.slip_reversed = r.get<std::uint8_t>() != 0;
    r.get(a.slip_reversal_time);
    r.get(a.steps);
    a.in_use = r.get<std::uint8_t>() != 0;
  }
  r.get_vector(b.free_active_);
  r.get_vector(b.active_list_);
  r.get_vector(b.records_);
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
      b.sampler_.acc.size() != static_cast<std::size_t>(b.sampler_.blocks) * b.sampler_.bins * kBinFields)
    throw std::runtime_error("checkpoint is inconsistent with its scene");
  return b;
}

}  // namespace stickslip::bulk
