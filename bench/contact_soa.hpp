#pragma once
// Struct-of-arrays layout of a contact list for bench_contact_kernel, and the vectorisable kernel
// over it (compiled in its own translation unit, bench/soa_simd_kernel.cpp, with its own flags).
#include <cstddef>
#include <vector>

#include "contact/lsd_parameters.hpp"

namespace stickslip::bench {

// One array per component of ContactState and of the tangential history.
struct ContactListSoa {
  std::vector<double> nx, ny, nz, overlap, vx, vy, vz, wix, wiy, wiz, wjx, wjy, wjz, hx, hy, hz;
  std::size_t size() const { return nx.size(); }
};

// What a pair loop keeps of one evaluation, and the updated history.
struct OutputSoa {
  std::vector<double> fx, fy, fz, tix, tiy, tiz, tjx, tjy, tjz, hx, hy, hz;
  explicit OutputSoa(std::size_t n)
      : fx(n), fy(n), fz(n), tix(n), tiy(n), tiz(n), tjx(n), tjy(n), tjz(n), hx(n), hy(n), hz(n) {}
};

// The SoA loop with every array passed as a __restrict pointer, so that the compiler may evaluate
// several contacts per instruction. Instantiated for the six LsdLaw<...>.
template <class Law>
void evaluate_batch_soa_simd(const contact::ContactCoefficients& coefficients, double dt, const ContactListSoa& in,
                             OutputSoa& out);

}  // namespace stickslip::bench
