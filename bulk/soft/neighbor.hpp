#pragma once
// Neighbour search for a dilute, tall, mostly empty domain (bulk/README.md "Neighbour search").
//
// An x–y column grid (cells ≥ d + skin wide, periodic) with the particles of each column sorted
// by z: a particle's neighbours are found by binary search in z in its 9 columns, so no cell is
// ever allocated for the empty height. The result is a half Verlet list (j > i, partners sorted),
// with the periodic image shift of every pair frozen at build time, and the per-contact state
// (tangential history, touch flag, contact record) carried from the old list to the new one.
// Rebuilt when any particle has moved more than skin/2 since the last build, never on a timer.
#include <cstdint>
#include <vector>

#include "contact/vec3.hpp"

namespace stickslip::bulk {

// State of one pair entry.
enum TouchState : std::uint8_t {
  kApart = 0,
  kTouching = 1,
  kEndedOverlapping = 2,  // force end rule: contact over while δ > 0; no force until they separate
};

struct PairList {
  std::vector<int> offsets;   // entries of i: [offsets[i], offsets[i+1])
  std::vector<int> owner;     // i of each entry
  std::vector<int> partner;   // j > i, ascending within each i
  std::vector<Vec3> shift;    // periodic image: r_i − r_j + shift is the separation of the pair
  std::vector<Vec3> history;  // tangential spring ξ of the contact (zero while apart)
  std::vector<std::uint8_t> touch;
  std::vector<int> record;  // active contact record, −1 if none
  std::size_t size() const { return partner.size(); }
};

struct NeighborSearch {
  double base_length = 0.0;
  double cutoff = 0.0;  // d + skin
  double skin = 0.0;
  int columns = 0;  // per side

  // Builds the list for `position` (x, y already wrapped into [0, L)), carrying the per-pair
  // state of `old` over to the same pairs. Deterministic: depends only on the positions.
  void build(const std::vector<Vec3>& position, const PairList& old, PairList& out) const;

 private:
  mutable std::vector<int> order_, column_start_;
  mutable std::vector<double> sorted_z_;
};

// Wraps x and y into [0, L).
void wrap_periodic(std::vector<Vec3>& position, double base_length);

}  // namespace stickslip::bulk
