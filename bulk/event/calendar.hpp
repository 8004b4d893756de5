#pragma once
// The event calendar of the event-driven bed, with lazy invalidation. Every particle has an event
// counter; an event remembers the counters of its particles when it was scheduled and is stale once
// either changed (the particle's state changed, so the prediction no longer holds).
//
// Layout (two levels, the per-particle event lists of the EDMD literature): every event is kept in
// the list of the particle that scheduled it (its first argument; particle-less events in a list of
// their own), each list remembers its earliest entry (its front), and a bucket (calendar) queue over
// the lists' fronts finds the earliest of those. A particle whose state changed drops its own list
// at once (`renew`: every entry in it involves that particle); its events in other lists are dropped
// when they come to the front of their list. Compared with one heap of every prediction (~8 per
// particle, 14 levels) a scheduled event costs an append, and a processed one a scan of a short list
// and the move of a few lists between buckets (O(1), where a tournament tree over N lists costs
// log2 N levels per changed front).
//
// The bucket queue: a list whose front is at time t is in bucket k = trunc(t / w), clamped (w > 0
// chosen from the spacing of the fronts; any w gives the same order). k is a non-decreasing
// function of t, so the earliest front is in the lowest non-empty bucket, and every front of equal
// time is in the same bucket: the minimum by `before` over that bucket alone is the minimum over
// all lists, ties included (two lists may hold the same event, a pair predicted from both sides:
// either gives the same event, and its collision renews both lists). Buckets k in [base, base + M)
// are a cyclic window of M doubly linked lists (with a bit per bucket saying it is occupied);
// fronts beyond the window wait in a heap by k and enter the window as its base advances, and a
// front before the base moves the base back, so that no front is ever below the base and none in
// the heap is below the window's end.
//
// A particle's next cell crossing (the most frequent event) is kept apart from its list, in a slot
// of one event per particle that every new crossing replaces (`schedule_crossing`): the list's front
// is the earlier of the two, and a crossing costs neither an append nor a scan of the list.
//
// Order: a strict total order on (time, type, a, b, counters), so the sequence of events popped
// depends only on the set of valid events scheduled, not on the order of scheduling, on which list
// holds an event, or on the layout: runs are bitwise reproducible. Pair events are stored with a < b.
#include <algorithm>
#include <cstddef>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <tuple>
#include <utility>
#include <vector>

namespace stickslip::bulk::event {

// Simultaneous events are processed in this order (the enumerator order).
// wall_zone: a particle falls into the reach of the bottom wall (its full prediction follows).
// Sampling is no event: the engine advances to each sampling instant of the run's clock (the end of
// an advance) and samples there, between events.
enum class EventType : std::uint8_t { pair_collision, bottom_wall, top_wall, cell_crossing, wall_zone };
inline constexpr EventType kLastEventType = EventType::wall_zone;

inline constexpr std::int32_t kNoParticle = -1;

struct Event {
  double time = 0.0;
  EventType type = EventType::pair_collision;
  std::int32_t a = kNoParticle;  // particle, or kNoParticle (an event of no particle)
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
  explicit EventCalendar(std::size_t particles = 0);

  std::size_t particles() const { return counters_.size(); }
  // Makes every scheduled event of the particle stale (call when its state changes).
  void invalidate(std::int32_t particle) { ++counters_.at(static_cast<std::size_t>(particle)); }
  // invalidate, and drop the events the particle scheduled itself at once (they are all stale).
  void renew(std::int32_t particle);
  std::uint64_t counter(std::int32_t particle) const { return counters_.at(static_cast<std::size_t>(particle)); }

  // Schedules an event stamped with the current counters of a and b, in a's list. A non-finite
  // time (kNever: no collision predicted) is not scheduled and returns false. NaN times and
  // particle indices out of range throw std::invalid_argument.
  bool schedule(double time, EventType type, std::int32_t a, std::int32_t b = kNoParticle) {
    const std::size_t n = counters_.size();
    // NaN, ±∞ and particles out of range leave by the out-of-line path (refused or thrown).
    if (!(std::abs(time) < kNoTime) || (a != kNoParticle && static_cast<std::size_t>(a) >= n) ||
        (b != kNoParticle && static_cast<std::size_t>(b) >= n))
      return refuse(time, a, b);
    const std::size_t owner = list_of(a);
    if (a != kNoParticle && b != kNoParticle && b < a) std::swap(a, b);
    Event e{time, type, a, b, 0, 0};
    if (a != kNoParticle) e.count_a = counters_[static_cast<std::size_t>(a)];
    if (b != kNoParticle) e.count_b = counters_[static_cast<std::size_t>(b)];
    auto& l = lists_[owner];
    l.push_back(e);
    ++size_;
    if (is_dirty_[owner] & kFrontStale) return true;  // the front is found again before the next peek
    if (best_[owner] < 0 || earlier(e, l[best_[owner]])) {
      best_[owner] = static_cast<std::int32_t>(l.size() - 1);
      if (front_[owner] == -1 || earlier(e, front_event(static_cast<std::int32_t>(owner)))) {
        front_[owner] = best_[owner];
        front_time_[owner] = time;
        mark(owner);
      }
    }
    return true;
  }
  // The particle's next cell crossing, replacing the one in its slot (kNever: none). The same event,
  // in the same order, as schedule(time, cell_crossing, particle); renew drops it with the list.
  bool schedule_crossing(double time, std::int32_t particle) {
    if (std::isnan(time) || static_cast<std::size_t>(particle) >= counters_.size()) refuse_crossing(time, particle);
    const std::size_t list = static_cast<std::size_t>(particle);
    Event& slot = slot_[list];
    const bool had = slot.time != kNoTime;
    const bool finite = std::isfinite(time);
    if (finite)
      slot = Event{time, EventType::cell_crossing, particle, kNoParticle, counters_[list], 0};
    else
      slot.time = kNoTime;
    size_ += static_cast<std::size_t>(finite) - static_cast<std::size_t>(had);
    if (is_dirty_[list] & kFrontStale) return finite;  // the front is found again before the next peek
    if (front_[list] == kSlot ||
        (finite && (front_[list] == -1 || earlier(slot, front_event(static_cast<std::int32_t>(list)))))) {
      settle_front(list);
      mark(list);
    }
    return finite;
  }

  bool is_stale(const Event& e) const;
  // The next valid event (stale ones on the way are discarded), without removing it.
  std::optional<Event> peek();
  // The next valid event, removed.
  std::optional<Event> pop();
  // Removes the event the last peek returned (no call in between that changes the calendar).
  void drop_front();

  std::size_t size() const { return size_; }  // scheduled, stale ones included (until dropped)
  void clear();
  void compact();  // drops every stale event

  // For checkpoints: the valid events in calendar order (canonical: independent of the lists that
  // hold them) and the counters, and their restoration (stale entries of the input are dropped).
  std::vector<Event> entries() const;
  const std::vector<std::uint64_t>& counters() const { return counters_; }
  void restore(const std::vector<Event>& events, std::vector<std::uint64_t> counters);

 private:
  std::size_t list_of(std::int32_t particle) const {
    return particle == kNoParticle ? counters_.size() : static_cast<std::size_t>(particle);
  }
  static constexpr double kNoTime = std::numeric_limits<double>::infinity();
  static constexpr std::uint8_t kPlaceStale = 1;  // the list's front changed: its bucket is out of date
  static constexpr std::uint8_t kFrontStale = 2;  // an entry was removed from the list: its front is unknown
  // Why schedule takes no event: a NaN time or a particle out of range throws, ±∞ returns false.
  bool refuse(double time, std::int32_t a, std::int32_t b) const;
  static constexpr std::int32_t kSlot = -2;  // front_: the crossing slot holds the front
  const Event& front_event(std::int32_t x) const { return front_[x] == kSlot ? slot_[x] : lists_[x][front_[x]]; }
  bool before(std::int32_t x, std::int32_t y) const {  // list x's front before list y's
    const double tx = front_time_[x], ty = front_time_[y];
    if (tx != ty) return tx < ty;
    if (front_[x] == -1 || front_[y] == -1) return front_[y] == -1 && front_[x] != -1;
    return earlier(front_event(x), front_event(y));
  }
  void refresh_front(std::size_t list);  // drops the list's stale entries, finds its earliest
  // The front: the earlier of the list's best and the slot.
  void settle_front(std::size_t list) {
    const std::int32_t best = best_[list];
    const Event& slot = slot_[list];
    if (slot.time != kNoTime && (best < 0 || earlier(slot, lists_[list][best]))) {
      front_[list] = kSlot;
      front_time_[list] = slot.time;
    } else {
      front_[list] = best;
      front_time_[list] = best < 0 ? kNoTime : lists_[list][best].time;
    }
  }
  // The list's front changed: it moves to its new bucket before the next peek.
  void mark(std::size_t list) {
    if (!is_dirty_[list]) dirty_.push_back(static_cast<std::int32_t>(list));
    is_dirty_[list] |= kPlaceStale;
  }
  [[noreturn]] void refuse_crossing(double time, std::int32_t particle) const;
  void update_index();           // refreshes the dirty lists' fronts and moves them to their buckets
  std::int32_t earliest_list();  // the list whose front is earliest by `before`, −1 if none
  void rebuild_index();          // chooses the bucket width from the fronts and files every list anew

  // Bucket queue (see the top of the file). A list's place: in no bucket (empty front), in window
  // bucket `key` (prev/next: its neighbours there, −1 at the ends) or in the overflow heap at
  // position `next`.
  static constexpr std::int32_t kUnfiled = -3, kOverflow = -4;  // Place::prev when not in a window bucket
  struct Place {
    std::int64_t key = 0;
    std::int32_t prev = kUnfiled;
    std::int32_t next = -1;
  };
  std::int64_t key_of(double time) const {
    // Truncation, like floor, is non-decreasing (it merely makes the bucket around 0 twice as
    // wide). The clamp keeps the key far inside the int64 range, so that base_ + M and differences
    // of keys cannot overflow, and keeps it non-decreasing.
    const double k = std::min(std::max(time * inverse_width_, -kKeyLimit), kKeyLimit);
    return static_cast<std::int64_t>(k);
  }
  static constexpr double kKeyLimit = 0x1p61;
  // Speed only (any values give the same order): the bucket width in mean spacings of the earliest
  // fronts, and how often (in peeks per list) the width is chosen again as the fronts' spacing drifts.
  static constexpr double kSpacingsPerBucket = 0.5;
  static constexpr std::size_t kPeeksPerListBetweenRebuilds = 8;
  static constexpr std::size_t kMostBucketsPerList = 16;   // bounds the window's memory
  void refile(std::int32_t list);                          // to the bucket of its front (which changed)
  void file(std::int32_t list, std::int64_t key);          // into bucket `key`, in the window or the heap
  void file_outside(std::int32_t list, std::int64_t key);  // `key` not in the window
  void unfile(std::int32_t list);
  void advance_base(std::int64_t base);  // base_ forward; heap entries now in the window move in
  void heap_up(std::size_t pos);
  void heap_down(std::size_t pos);
  void heap_erase(std::size_t pos);
  void set_window(std::size_t slots);

  std::vector<std::uint64_t> counters_;
  std::vector<std::vector<Event>> lists_;  // per particle, plus one for particle-less events
  std::vector<Event> slot_;                // per list, the next crossing (time ∞: none)
  std::vector<std::int32_t> best_;         // index of each list's earliest entry, −1 if empty
  std::vector<std::int32_t> front_;        // best_, or kSlot when the slot is earlier, −1 if both empty
  std::vector<double> front_time_;         // its time (kNever if empty)
  std::vector<std::int32_t> dirty_;        // lists whose front changed since the last index update
  std::vector<std::uint8_t> is_dirty_;
  std::vector<Place> place_;             // per list
  std::vector<std::int32_t> bucket_;     // window bucket key & mask_: its first list, −1 if empty
  std::vector<std::uint64_t> occupied_;  // a bit per window bucket
  std::vector<std::int32_t> overflow_;   // min-heap by key of the lists beyond the window
  std::size_t mask_ = 0;                 // window size M − 1 (M a power of two ≥ 64)
  std::int64_t base_ = 0;                // the window's first bucket: no filed key is below it
  std::size_t in_window_ = 0;
  double inverse_width_ = 1.0;           // 1 / w
  std::int32_t winner_ = -1;             // the list of the event the last peek returned
  std::size_t peeks_until_rebuild_ = 0;  // the width follows the fronts' spacing as the run goes
  std::size_t size_ = 0;
};

}  // namespace stickslip::bulk::event
