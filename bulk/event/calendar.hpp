#pragma once
// The event calendar of the event-driven bed: a binary min-heap of predicted events with lazy
// invalidation. Every particle has an event counter; an event remembers the counters of its
// particles when it was scheduled and is stale once either changed (the particle's state changed,
// so the prediction no longer holds). Stale events are dropped when they reach the top.
//
// Order: a strict total order on (time, type, a, b, counters), so the sequence of events popped
// depends only on the set scheduled, not on the order of scheduling or on the heap's layout: runs
// are bitwise reproducible. Pair events are stored with a < b.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <tuple>
#include <vector>

namespace stickslip::bulk::event {

// Simultaneous events are processed in this order (the enumerator order).
// wall_zone: a particle falls into the reach of the bottom wall (its full prediction follows).
enum class EventType : std::uint8_t { pair_collision, bottom_wall, top_wall, cell_crossing, wall_zone, sample };

inline constexpr std::int32_t kNoParticle = -1;

struct Event {
  double time = 0.0;
  EventType type = EventType::sample;
  std::int32_t a = kNoParticle;  // particle, or kNoParticle (e.g. a sampling event)
  std::int32_t b = kNoParticle;  // partner particle, or kNoParticle (walls, cells)
  std::uint64_t count_a = 0;     // counters of a and b when scheduled
  std::uint64_t count_b = 0;
};

// Strict weak (in fact total on distinct events) order: earlier first, then type, a, b, counters.
inline bool earlier(const Event& x, const Event& y) {
  if (x.time != y.time) return x.time < y.time;
  return std::tie(x.type, x.a, x.b, x.count_a, x.count_b) < std::tie(y.type, y.a, y.b, y.count_a, y.count_b);
}

class EventCalendar {
 public:
  explicit EventCalendar(std::size_t particles = 0) : counters_(particles, 0) {}

  std::size_t particles() const { return counters_.size(); }
  // Makes every scheduled event of the particle stale (call when its state changes).
  void invalidate(std::int32_t particle) { ++counters_.at(static_cast<std::size_t>(particle)); }
  std::uint64_t counter(std::int32_t particle) const { return counters_.at(static_cast<std::size_t>(particle)); }

  // Schedules an event stamped with the current counters of a and b. A non-finite time (kNever:
  // no collision predicted) is not scheduled and returns false. NaN times and particle indices out
  // of range throw std::invalid_argument.
  bool schedule(double time, EventType type, std::int32_t a, std::int32_t b = kNoParticle);

  bool is_stale(const Event& e) const;
  // The next valid event (stale ones on the way are discarded), without removing it.
  std::optional<Event> peek();
  // The next valid event, removed.
  std::optional<Event> pop();

  std::size_t size() const { return heap_.size(); }  // scheduled, stale ones included
  void clear() { heap_.clear(); }
  void compact();  // drops every stale event (O(n)); bounds the heap after many invalidations

  // For checkpoints: the scheduled events (heap order) and the counters, and their restoration.
  const std::vector<Event>& entries() const { return heap_; }
  const std::vector<std::uint64_t>& counters() const { return counters_; }
  void restore(std::vector<Event> heap, std::vector<std::uint64_t> counters);

 private:
  void drop_stale_top();
  void sift_up(std::size_t i);
  void sift_down(std::size_t i);

  std::vector<Event> heap_;
  std::vector<std::uint64_t> counters_;
};

}  // namespace stickslip::bulk::event
