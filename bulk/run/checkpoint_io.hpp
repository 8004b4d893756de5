#pragma once
// Byte-level reading and writing of checkpoints (bulk/bed/checkpoint.cpp has the file layout): trivially
// copyable values in native byte order, vectors with their length, contact records field by field
// (no padding bytes, so identical states give identical files).
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "bulk/sampling/contact_record.hpp"

namespace stickslip::bulk::checkpoint_io {

inline std::uint64_t fnv1a(const char* data, std::size_t n) {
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
inline void put_state(Writer& w, const collision::BodyState& b) {
  w.put(b.v_i);
  w.put(b.v_j);
  w.put(b.omega_i);
  w.put(b.omega_j);
}
inline void get_state(Reader& r, collision::BodyState& b) {
  r.get(b.v_i);
  r.get(b.v_j);
  r.get(b.omega_i);
  r.get(b.omega_j);
}
inline void put_record(Writer& w, const ContactRecord& c) {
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
                   c.delta_translational, c.delta_rotational, c.speed, c.delta_E_tangential})
    w.put(v);
}
inline void get_record(Reader& r, ContactRecord& c) {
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
                    &c.delta_translational, &c.delta_rotational, &c.speed, &c.delta_E_tangential})
    r.get(*v);
}
inline void put_phases(Writer& w, const std::vector<collision::ContactPhase>& phases) {
  w.put<std::uint64_t>(phases.size());
  for (const auto& p : phases) {
    w.put(p.t_start);
    w.put(p.t_end);
    w.put<std::uint8_t>(p.sliding);
  }
}
inline void get_phases(Reader& r, std::vector<collision::ContactPhase>& phases) {
  const auto n = r.get<std::uint64_t>();
  r.need(n * 17);
  phases.resize(n);
  for (auto& p : phases) {
    r.get(p.t_start);
    r.get(p.t_end);
    p.sliding = r.get<std::uint8_t>() != 0;
  }
}

}  // namespace stickslip::bulk::checkpoint_io
