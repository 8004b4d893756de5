#include "bulk/soft/neighbor.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace stickslip::bulk {

void wrap_periodic(std::vector<Vec3>& position, double L) {
  for (auto& p : position) {
    p.x -= L * std::floor(p.x / L);
    p.y -= L * std::floor(p.y / L);
    if (p.x >= L) p.x -= L;  // floor rounding at −tiny
    if (p.y >= L) p.y -= L;
  }
}

void NeighborSearch::build(const std::vector<Vec3>& position, const PairList& old, PairList& out) const {
  const int n = static_cast<int>(position.size());
  const double L = base_length;
  const int nc = columns;
  const double cell = L / nc;
  auto column_of = [&](const Vec3& p) {
    const int cx = std::min(nc - 1, static_cast<int>(p.x / cell));
    const int cy = std::min(nc - 1, static_cast<int>(p.y / cell));
    return cy * nc + cx;
  };
  // Sort particle indices by (column, z): a counting sort by column, then z within each column.
  column_start_.assign(static_cast<std::size_t>(nc) * nc + 1, 0);
  std::vector<int> col(n);
  for (int i = 0; i < n; ++i) {
    col[i] = column_of(position[i]);
    ++column_start_[col[i] + 1];
  }
  std::partial_sum(column_start_.begin(), column_start_.end(), column_start_.begin());
  order_.resize(n);
  {
    std::vector<int> fill(column_start_.begin(), column_start_.end() - 1);
    for (int i = 0; i < n; ++i) order_[fill[col[i]]++] = i;
  }
  for (int c = 0; c < nc * nc; ++c)
    std::sort(order_.begin() + column_start_[c], order_.begin() + column_start_[c + 1],
              [&](int a, int b) { return position[a].z < position[b].z || (position[a].z == position[b].z && a < b); });
  sorted_z_.resize(n);
  for (int k = 0; k < n; ++k) sorted_z_[k] = position[order_[k]].z;

  const double rc2 = cutoff * cutoff;
  out.offsets.assign(n + 1, 0);
  out.owner.clear();
  out.partner.clear();
  out.shift.clear();
  std::vector<std::pair<int, Vec3>> found;
  for (int i = 0; i < n; ++i) {
    const Vec3& pi = position[i];
    const int cx = col[i] % nc, cy = col[i] / nc;
    found.clear();
    for (int oy = -1; oy <= 1; ++oy) {
      for (int ox = -1; ox <= 1; ++ox) {
        const int c = ((cy + oy + nc) % nc) * nc + (cx + ox + nc) % nc;
        const auto zb = sorted_z_.begin();
        auto lo = std::lower_bound(zb + column_start_[c], zb + column_start_[c + 1], pi.z - cutoff);
        auto hi = std::upper_bound(lo, zb + column_start_[c + 1], pi.z + cutoff);
        for (auto it = lo; it != hi; ++it) {
          const int j = order_[it - zb];
          if (j <= i) continue;
          const Vec3& pj = position[j];
          double dx = pi.x - pj.x, dy = pi.y - pj.y;
          const double sx = -L * std::nearbyint(dx / L), sy = -L * std::nearbyint(dy / L);
          dx += sx;
          dy += sy;
          const double dz = pi.z - pj.z;
          if (dx * dx + dy * dy + dz * dz < rc2) found.push_back({j, Vec3{sx, sy, 0.0}});
        }
      }
    }
    std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [j, s] : found) {
      out.owner.push_back(i);
      out.partner.push_back(j);
      out.shift.push_back(s);
    }
    out.offsets[i + 1] = static_cast<int>(out.partner.size());
  }

  // Carry the contact state over: both lists are sorted by partner within each i.
  const std::size_t m = out.partner.size();
  out.history.assign(m, Vec3{});
  out.touch.assign(m, kApart);
  out.record.assign(m, -1);
  const bool have_old = old.offsets.size() == static_cast<std::size_t>(n) + 1;
  if (!have_old) return;
  for (int i = 0; i < n; ++i) {
    int a = old.offsets[i], b = out.offsets[i];
    const int a_end = old.offsets[i + 1], b_end = out.offsets[i + 1];
    while (a < a_end && b < b_end) {
      if (old.partner[a] < out.partner[b]) {
        ++a;
      } else if (old.partner[a] > out.partner[b]) {
        ++b;
      } else {
        out.history[b] = old.history[a];
        out.touch[b] = old.touch[a];
        out.record[b] = old.record[a];
        ++a;
        ++b;
      }
    }
  }
}

}  // namespace stickslip::bulk
