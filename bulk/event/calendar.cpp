#include "bulk/event/calendar.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace stickslip::bulk::event {

namespace {
constexpr double kEmpty = std::numeric_limits<double>::infinity();
}  // namespace

EventCalendar::EventCalendar(std::size_t particles) : counters_(particles, 0) { clear(); }

void EventCalendar::clear() {
  const std::size_t lists = counters_.size() + 1;
  lists_.assign(lists, {});
  slot_.assign(lists, Event{kEmpty});
  best_.assign(lists, -1);
  front_.assign(lists, -1);
  front_time_.assign(lists, kEmpty);
  is_dirty_.assign(lists, 0);
  dirty_.clear();
  size_ = 0;
  place_.assign(lists, Place{});
  inverse_width_ = 1.0;
  set_window(64);
  overflow_.clear();
  base_ = 0;
  winner_ = -1;
  peeks_until_rebuild_ = 0;  // the first peek chooses the width from the fronts scheduled by then
}

void EventCalendar::set_window(std::size_t slots) {
  bucket_.assign(slots, -1);
  occupied_.assign(slots / 64, 0);
  mask_ = slots - 1;
  in_window_ = 0;
}

// --- bucket queue ---------------------------------------------------------------------------------

void EventCalendar::heap_up(std::size_t pos) {
  const std::int32_t list = overflow_[pos];
  const std::int64_t key = place_[list].key;
  while (pos > 0) {
    const std::size_t parent = (pos - 1) / 2;
    if (place_[overflow_[parent]].key <= key) break;
    overflow_[pos] = overflow_[parent];
    place_[overflow_[pos]].next = static_cast<std::int32_t>(pos);
    pos = parent;
  }
  overflow_[pos] = list;
  place_[list].next = static_cast<std::int32_t>(pos);
}

void EventCalendar::heap_down(std::size_t pos) {
  const std::int32_t list = overflow_[pos];
  const std::int64_t key = place_[list].key;
  const std::size_t n = overflow_.size();
  for (;;) {
    std::size_t child = 2 * pos + 1;
    if (child >= n) break;
    if (child + 1 < n && place_[overflow_[child + 1]].key < place_[overflow_[child]].key) ++child;
    if (place_[overflow_[child]].key >= key) break;
    overflow_[pos] = overflow_[child];
    place_[overflow_[pos]].next = static_cast<std::int32_t>(pos);
    pos = child;
  }
  overflow_[pos] = list;
  place_[list].next = static_cast<std::int32_t>(pos);
}

void EventCalendar::heap_erase(std::size_t pos) {
  const std::int32_t last = overflow_.back();
  overflow_.pop_back();
  if (pos == overflow_.size()) return;
  overflow_[pos] = last;
  place_[last].next = static_cast<std::int32_t>(pos);
  heap_up(pos);
  heap_down(static_cast<std::size_t>(place_[last].next));
}

// The hot path (a front moves to a bucket of the window) is inline in update_index; leaving the
// window (the heap, the base moving back) is out of line.
[[gnu::always_inline]] inline void EventCalendar::file(std::int32_t list, std::int64_t key) {
  Place& p = place_[list];
  p.key = key;
  // Unsigned: a key below the base is as far outside the window as one beyond its end.
  if (static_cast<std::uint64_t>(key - base_) > mask_) [[unlikely]] {
    file_outside(list, key);
    return;
  }
  const std::size_t b = static_cast<std::size_t>(key) & mask_;
  const std::int32_t first = bucket_[b];
  p.prev = -1;
  p.next = first;
  if (first >= 0) place_[first].prev = list;
  bucket_[b] = list;
  occupied_[b / 64] |= std::uint64_t{1} << (b % 64);
  ++in_window_;
}

[[gnu::always_inline]] inline void EventCalendar::unfile(std::int32_t list) {
  Place& p = place_[list];
  const std::int32_t prev = p.prev, next = p.next;
  if (prev == kUnfiled) return;
  p.prev = kUnfiled;
  if (prev == kOverflow) [[unlikely]] {
    heap_erase(static_cast<std::size_t>(next));
    return;
  }
  const std::size_t b = static_cast<std::size_t>(p.key) & mask_;
  if (prev >= 0)
    place_[prev].next = next;
  else if ((bucket_[b] = next) < 0)
    occupied_[b / 64] &= ~(std::uint64_t{1} << (b % 64));
  if (next >= 0) place_[next].prev = prev;
  --in_window_;
}

[[gnu::always_inline]] inline void EventCalendar::refile(std::int32_t list) {
  const double t = front_time_[list];
  if (t == kNoTime) {  // an empty front is in no bucket
    unfile(list);
    return;
  }
  const std::int64_t key = key_of(t);
  const Place& p = place_[list];
  if (p.key == key && p.prev != kUnfiled) return;  // the same bucket (a bucket is not ordered)
  unfile(list);
  file(list, key);
}

[[gnu::noinline]] void EventCalendar::file_outside(std::int32_t list, std::int64_t key) {
  if (key < base_) {
    // Before the window (an event scheduled before the last one popped, as tests do): the window
    // starts at this key, and the lists it no longer reaches go to the heap.
    std::vector<std::int32_t> filed;
    for (std::size_t l = 0; l < place_.size(); ++l)
      if (place_[l].prev != kUnfiled && static_cast<std::int32_t>(l) != list)
        filed.push_back(static_cast<std::int32_t>(l));
    for (const std::int32_t l : filed) unfile(l);
    base_ = key;
    for (const std::int32_t l : filed) file(l, place_[l].key);
    file(list, key);
    return;
  }
  Place& p = place_[list];
  p.key = key;
  p.prev = kOverflow;
  overflow_.push_back(list);
  heap_up(overflow_.size() - 1);
}

void EventCalendar::advance_base(std::int64_t base) {
  base_ = base;
  const std::int64_t end = base_ + static_cast<std::int64_t>(mask_);  // the window's last bucket
  while (!overflow_.empty() && place_[overflow_[0]].key <= end) {
    const std::int32_t list = overflow_[0];
    place_[list].prev = kUnfiled;
    heap_erase(0);
    file(list, place_[list].key);
  }
}

void EventCalendar::update_index() {
  for (const std::int32_t list : dirty_) {
    if (is_dirty_[list] & kFrontStale) refresh_front(list);
    is_dirty_[list] = 0;
    refile(list);
  }
  dirty_.clear();
}

std::int32_t EventCalendar::earliest_list() {
  if (in_window_ == 0) {
    if (overflow_.empty()) return -1;
    advance_base(place_[overflow_[0]].key);  // the window jumps to the heap's earliest bucket
  }
  // The first occupied bucket at or after base_ (cyclically: the window is [base_, base_ + M)).
  const std::size_t words = occupied_.size();
  const std::size_t start = static_cast<std::size_t>(base_) & mask_;
  std::size_t w = start / 64;
  std::uint64_t bits = occupied_[w] & (~std::uint64_t{0} << (start % 64));
  while (bits == 0) {
    w = w + 1 == words ? 0 : w + 1;
    bits = occupied_[w];
  }
  const std::size_t b = w * 64 + static_cast<std::size_t>(std::countr_zero(bits));
  // Found in the start word's low bits after a full turn: those buckets are the window's last ones.
  const std::size_t ahead = (b - start) & mask_;
  if (ahead != 0) {
    base_ += static_cast<std::int64_t>(ahead);
    if (!overflow_.empty() && place_[overflow_[0]].key <= base_ + static_cast<std::int64_t>(mask_)) advance_base(base_);
  }
  // Every filed list is in this bucket or a later one (the heap's are beyond the window), and equal
  // times share a bucket: the minimum by `before` within the bucket is the minimum over all lists,
  // the list a tournament tree over the lists would return.
  std::int32_t best = bucket_[b];
  for (std::int32_t l = place_[best].next; l >= 0; l = place_[l].next)
    if (before(l, best)) best = l;
  return best;
}

void EventCalendar::rebuild_index() {
  // w from the spacing of the earliest fronts (where the base works): half a spacing (measured
  // faster than 1, 2 or 4 in the bed), so that a bucket seldom holds two; M a power of two that
  // reaches all but the latest 1/64 of the fronts, so that few wait in the heap (the fronts spread
  // over ~10^4 spacings in a vibrated bed: a few flights are long).
  std::vector<double> times;
  times.reserve(front_time_.size());
  for (std::size_t l = 0; l < front_time_.size(); ++l)
    if (front_[l] != -1) times.push_back(front_time_[l]);
  for (std::size_t l = 0; l < place_.size(); ++l) place_[l].prev = kUnfiled;
  overflow_.clear();
  std::size_t slots = 64;
  if (times.size() >= 2) {
    const std::size_t q = std::max<std::size_t>(1, times.size() / 8);
    std::nth_element(times.begin(), times.begin() + static_cast<std::ptrdiff_t>(q), times.end());
    const double t0 = *std::min_element(times.begin(), times.begin() + static_cast<std::ptrdiff_t>(q));
    const double spacing = (times[q] - t0) / static_cast<double>(q);
    const double inverse = 1.0 / (kSpacingsPerBucket * spacing);
    if (spacing > 0.0 && std::isfinite(inverse)) inverse_width_ = inverse;  // else the old width serves
    const std::size_t reach = times.size() - 1 - times.size() / 64;
    std::nth_element(times.begin(), times.begin() + static_cast<std::ptrdiff_t>(reach), times.end());
    const double buckets = (times[reach] - t0) * inverse_width_;
    const std::size_t most = kMostBucketsPerList * lists_.size();
    while (slots < most && static_cast<double>(slots) < buckets) slots *= 2;
  }
  set_window(slots);
  winner_ = -1;
  base_ = std::numeric_limits<std::int64_t>::max();
  for (std::size_t l = 0; l < front_time_.size(); ++l)
    if (front_[l] != -1) base_ = std::min(base_, key_of(front_time_[l]));
  if (base_ == std::numeric_limits<std::int64_t>::max()) base_ = 0;
  for (std::size_t l = 0; l < front_time_.size(); ++l)
    if (front_[l] != -1) file(static_cast<std::int32_t>(l), key_of(front_time_[l]));
  peeks_until_rebuild_ = kPeeksPerListBetweenRebuilds * lists_.size();
}

void EventCalendar::refresh_front(std::size_t list) {
  auto& l = lists_[list];
  std::size_t kept = 0;
  std::int32_t best = -1;
  for (std::size_t k = 0; k < l.size(); ++k) {
    if (is_stale(l[k])) continue;
    if (kept != k) l[kept] = l[k];
    if (best < 0 || earlier(l[kept], l[best])) best = static_cast<std::int32_t>(kept);
    ++kept;
  }
  size_ -= l.size() - kept;
  l.resize(kept);
  best_[list] = best;
  Event& slot = slot_[list];
  if (slot.time != kEmpty && is_stale(slot)) {
    slot.time = kEmpty;
    --size_;
  }
  settle_front(list);
}

bool EventCalendar::refuse(double time, std::int32_t a, std::int32_t b) const {
  if (std::isnan(time)) throw std::invalid_argument("EventCalendar::schedule: time is NaN");
  if (!std::isfinite(time)) return false;
  const auto n = static_cast<std::int64_t>(counters_.size());
  for (std::int32_t p : {a, b})
    if (p != kNoParticle && (p < 0 || p >= n))
      throw std::invalid_argument("EventCalendar::schedule: particle " + std::to_string(p) + " out of range");
  return false;
}

void EventCalendar::refuse_crossing(double time, std::int32_t particle) const {
  if (std::isnan(time)) throw std::invalid_argument("EventCalendar::schedule_crossing: time is NaN");
  throw std::invalid_argument("EventCalendar::schedule_crossing: particle " + std::to_string(particle) +
                              " out of range");
}

void EventCalendar::renew(std::int32_t particle) {
  invalidate(particle);
  const std::size_t list = static_cast<std::size_t>(particle);
  size_ -= lists_[list].size() + (slot_[list].time != kEmpty ? 1 : 0);
  lists_[list].clear();
  slot_[list].time = kEmpty;
  best_[list] = -1;
  front_[list] = -1;
  front_time_[list] = kEmpty;
  is_dirty_[list] &= static_cast<std::uint8_t>(~kFrontStale);
  mark(list);
}

bool EventCalendar::is_stale(const Event& e) const {
  return (e.a != kNoParticle && counters_[static_cast<std::size_t>(e.a)] != e.count_a) ||
         (e.b != kNoParticle && counters_[static_cast<std::size_t>(e.b)] != e.count_b);
}

std::optional<Event> EventCalendar::peek() {
  update_index();
  if (peeks_until_rebuild_ == 0)
    rebuild_index();
  else
    --peeks_until_rebuild_;
  for (;;) {
    const std::int32_t w = earliest_list();
    if (w < 0) return std::nullopt;
    const Event& e = front_event(w);
    if (!is_stale(e)) {
      winner_ = w;
      return e;
    }
    refresh_front(static_cast<std::size_t>(w));  // drops it and the list's other stale entries
    refile(w);
  }
}

std::optional<Event> EventCalendar::pop() {
  const auto e = peek();
  if (e) drop_front();
  return e;
}

void EventCalendar::drop_front() {
  const std::int32_t w = winner_;
  mark(static_cast<std::size_t>(w));
  if (front_[w] == kSlot) {  // the list is untouched: its best stands
    slot_[w].time = kEmpty;
    --size_;
    settle_front(static_cast<std::size_t>(w));
    return;
  }
  auto& l = lists_[w];
  l[front_[w]] = l.back();
  l.pop_back();
  --size_;
  is_dirty_[w] |= kFrontStale;
}

void EventCalendar::compact() {
  update_index();
  for (std::size_t k = 0; k < lists_.size(); ++k) refresh_front(k);
  rebuild_index();
}

std::vector<Event> EventCalendar::entries() const {
  std::vector<Event> all;
  all.reserve(size_);
  for (const auto& l : lists_)
    for (const Event& e : l)
      if (!is_stale(e)) all.push_back(e);
  for (const Event& e : slot_)
    if (e.time != kEmpty && !is_stale(e)) all.push_back(e);
  std::sort(all.begin(), all.end(), earlier);
  return all;
}

void EventCalendar::restore(const std::vector<Event>& events, std::vector<std::uint64_t> counters) {
  counters_ = std::move(counters);
  clear();
  for (const Event& e : events) {
    if (is_stale(e)) continue;
    lists_[list_of(e.a)].push_back(e);
    ++size_;
  }
  for (std::size_t k = 0; k < lists_.size(); ++k) refresh_front(k);
  rebuild_index();
}

}  // namespace stickslip::bulk::event
