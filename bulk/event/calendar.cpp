#include "bulk/event/calendar.hpp"

#include <algorithm>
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
  leaves_ = 1;
  while (leaves_ < lists) leaves_ *= 2;
  lists_.assign(leaves_, {});
  slot_.assign(leaves_, Event{kEmpty});
  best_.assign(leaves_, -1);
  front_.assign(leaves_, -1);
  front_time_.assign(leaves_, kEmpty);
  is_dirty_.assign(leaves_, 0);
  dirty_.clear();
  size_ = 0;
  rebuild_tree();
}

void EventCalendar::rebuild_tree() {
  tree_.assign(2 * leaves_, 0);
  for (std::size_t k = 0; k < leaves_; ++k) tree_[leaves_ + k] = static_cast<std::int32_t>(k);
  for (std::size_t node = leaves_ - 1; node >= 1; --node) {
    const std::int32_t l = tree_[2 * node], r = tree_[2 * node + 1];
    tree_[node] = before(l, r) ? l : r;
  }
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


void EventCalendar::update_tree() {
  for (const std::int32_t list : dirty_) {
    if (is_dirty_[list] & kFrontStale) refresh_front(list);
    is_dirty_[list] = 0;
    for (std::size_t node = (leaves_ + list) / 2; node >= 1; node /= 2) {
      const std::int32_t l = tree_[2 * node], r = tree_[2 * node + 1];
      tree_[node] = before(l, r) ? l : r;
    }
  }
  dirty_.clear();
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
  for (;;) {
    update_tree();
    const std::int32_t w = tree_[1];
    if (front_[w] == -1) return std::nullopt;
    const Event& e = front_event(w);
    if (!is_stale(e)) return e;
    refresh_front(w);  // drops it and the list's other stale entries
    mark(w);
  }
}

std::optional<Event> EventCalendar::pop() {
  const auto e = peek();
  if (e) drop_front();
  return e;
}

void EventCalendar::drop_front() {
  const std::int32_t w = tree_[1];
  mark(w);
  if (front_[w] == kSlot) {  // the list is untouched: its best stands
    slot_[w].time = kEmpty;
    --size_;
    settle_front(w);
    return;
  }
  auto& l = lists_[w];
  l[front_[w]] = l.back();
  l.pop_back();
  --size_;
  is_dirty_[w] |= kFrontStale;
}

void EventCalendar::compact() {
  update_tree();
  for (std::size_t k = 0; k < leaves_; ++k) refresh_front(k);
  rebuild_tree();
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

void EventCalendar::restore(std::vector<Event> events, std::vector<std::uint64_t> counters) {
  counters_ = std::move(counters);
  clear();
  for (const Event& e : events) {
    if (is_stale(e)) continue;
    lists_[list_of(e.a)].push_back(e);
    ++size_;
  }
  for (std::size_t k = 0; k < leaves_; ++k) refresh_front(k);
  rebuild_tree();
}

}  // namespace stickslip::bulk::event
