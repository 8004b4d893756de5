#include "bulk/event/calendar.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

namespace stickslip::bulk::event {

bool EventCalendar::schedule(double time, EventType type, std::int32_t a, std::int32_t b) {
  if (std::isnan(time)) throw std::invalid_argument("EventCalendar::schedule: time is NaN");
  if (!std::isfinite(time)) return false;
  const auto n = static_cast<std::int64_t>(counters_.size());
  for (std::int32_t p : {a, b})
    if (p != kNoParticle && (p < 0 || p >= n))
      throw std::invalid_argument("EventCalendar::schedule: particle " + std::to_string(p) + " out of range");
  if (a != kNoParticle && b != kNoParticle && b < a) std::swap(a, b);
  Event e{time, type, a, b, 0, 0};
  if (a != kNoParticle) e.count_a = counters_[static_cast<std::size_t>(a)];
  if (b != kNoParticle) e.count_b = counters_[static_cast<std::size_t>(b)];
  heap_.push_back(e);
  sift_up(heap_.size() - 1);
  return true;
}

bool EventCalendar::is_stale(const Event& e) const {
  return (e.a != kNoParticle && counters_[static_cast<std::size_t>(e.a)] != e.count_a) ||
         (e.b != kNoParticle && counters_[static_cast<std::size_t>(e.b)] != e.count_b);
}

void EventCalendar::drop_stale_top() {
  while (!heap_.empty() && is_stale(heap_.front())) {
    heap_.front() = heap_.back();
    heap_.pop_back();
    if (!heap_.empty()) sift_down(0);
  }
}

std::optional<Event> EventCalendar::peek() {
  drop_stale_top();
  if (heap_.empty()) return std::nullopt;
  return heap_.front();
}

std::optional<Event> EventCalendar::pop() {
  drop_stale_top();
  if (heap_.empty()) return std::nullopt;
  const Event top = heap_.front();
  heap_.front() = heap_.back();
  heap_.pop_back();
  if (!heap_.empty()) sift_down(0);
  return top;
}

void EventCalendar::compact() {
  std::size_t kept = 0;
  for (const Event& e : heap_)
    if (!is_stale(e)) heap_[kept++] = e;
  heap_.resize(kept);
  for (std::size_t i = heap_.size() / 2; i-- > 0;) sift_down(i);
}

void EventCalendar::restore(std::vector<Event> heap, std::vector<std::uint64_t> counters) {
  heap_ = std::move(heap);
  counters_ = std::move(counters);
  for (std::size_t i = heap_.size() / 2; i-- > 0;) sift_down(i);  // a valid heap whatever the input order
}

void EventCalendar::sift_up(std::size_t i) {
  const Event e = heap_[i];
  while (i > 0) {
    const std::size_t parent = (i - 1) / 2;
    if (!earlier(e, heap_[parent])) break;
    heap_[i] = heap_[parent];
    i = parent;
  }
  heap_[i] = e;
}

void EventCalendar::sift_down(std::size_t i) {
  const std::size_t n = heap_.size();
  const Event e = heap_[i];
  for (;;) {
    std::size_t child = 2 * i + 1;
    if (child >= n) break;
    if (child + 1 < n && earlier(heap_[child + 1], heap_[child])) ++child;
    if (!earlier(heap_[child], e)) break;
    heap_[i] = heap_[child];
    i = child;
  }
  heap_[i] = e;
}

}  // namespace stickslip::bulk::event
