// The vectorisable SoA kernel of bench_contact_kernel. Built with STICKSLIP_BENCH_SIMD_FLAGS
// (default -fno-math-errno: otherwise std::sqrt keeps a scalar call that sets errno and GCC will
// not vectorise the loop). The __restrict arrays are what lets GCC 12 vectorise it; `#pragma omp
// simd` (-fopenmp-simd) made it fail ("no vectype" for the inlined Vec3 locals), so it is not used.
// It still calls the one LsdLaw<...>::evaluate.
#include <cstddef>

#include "bench/contact_soa.hpp"
#include "contact/lsd_law.hpp"

namespace stickslip::bench {
namespace {

template <class Law>
__attribute__((noinline)) void soa_loop(
    const contact::ContactCoefficients c, double dt, std::size_t n, const double* __restrict nx,
    const double* __restrict ny, const double* __restrict nz, const double* __restrict overlap,
    const double* __restrict vx, const double* __restrict vy, const double* __restrict vz, const double* __restrict wix,
    const double* __restrict wiy, const double* __restrict wiz, const double* __restrict wjx,
    const double* __restrict wjy, const double* __restrict wjz, const double* __restrict hx,
    const double* __restrict hy, const double* __restrict hz, double* __restrict fx, double* __restrict fy,
    double* __restrict fz, double* __restrict tix, double* __restrict tiy, double* __restrict tiz,
    double* __restrict tjx, double* __restrict tjy, double* __restrict tjz, double* __restrict hx_out,
    double* __restrict hy_out, double* __restrict hz_out) {
  for (std::size_t k = 0; k < n; ++k) {
    const contact::ContactState s{
        {nx[k], ny[k], nz[k]}, overlap[k], {vx[k], vy[k], vz[k]}, {wix[k], wiy[k], wiz[k]}, {wjx[k], wjy[k], wjz[k]}};
    Vec3 history{hx[k], hy[k], hz[k]};
    const contact::ContactForce f = Law::evaluate(c, s, history, dt);
    fx[k] = f.force_on_i.x, fy[k] = f.force_on_i.y, fz[k] = f.force_on_i.z;
    tix[k] = f.torque_on_i.x, tiy[k] = f.torque_on_i.y, tiz[k] = f.torque_on_i.z;
    tjx[k] = f.torque_on_j.x, tjy[k] = f.torque_on_j.y, tjz[k] = f.torque_on_j.z;
    hx_out[k] = history.x, hy_out[k] = history.y, hz_out[k] = history.z;
  }
}

}  // namespace

template <class Law>
void evaluate_batch_soa_simd(const contact::ContactCoefficients& c, double dt, const ContactListSoa& in,
                             OutputSoa& out) {
  soa_loop<Law>(c, dt, in.size(), in.nx.data(), in.ny.data(), in.nz.data(), in.overlap.data(), in.vx.data(),
                in.vy.data(), in.vz.data(), in.wix.data(), in.wiy.data(), in.wiz.data(), in.wjx.data(), in.wjy.data(),
                in.wjz.data(), in.hx.data(), in.hy.data(), in.hz.data(), out.fx.data(), out.fy.data(), out.fz.data(),
                out.tix.data(), out.tiy.data(), out.tiz.data(), out.tjx.data(), out.tjy.data(), out.tjz.data(),
                out.hx.data(), out.hy.data(), out.hz.data());
}

using contact::EndRule;
using contact::LsdLaw;
template void evaluate_batch_soa_simd<LsdLaw<false, false, EndRule::overlap>>(const contact::ContactCoefficients&,
                                                                              double, const ContactListSoa&,
                                                                              OutputSoa&);
template void evaluate_batch_soa_simd<LsdLaw<false, false, EndRule::force>>(const contact::ContactCoefficients&, double,
                                                                            const ContactListSoa&, OutputSoa&);
template void evaluate_batch_soa_simd<LsdLaw<true, false, EndRule::overlap>>(const contact::ContactCoefficients&,
                                                                             double, const ContactListSoa&, OutputSoa&);
template void evaluate_batch_soa_simd<LsdLaw<true, false, EndRule::force>>(const contact::ContactCoefficients&, double,
                                                                           const ContactListSoa&, OutputSoa&);
template void evaluate_batch_soa_simd<LsdLaw<true, true, EndRule::overlap>>(const contact::ContactCoefficients&, double,
                                                                            const ContactListSoa&, OutputSoa&);
template void evaluate_batch_soa_simd<LsdLaw<true, true, EndRule::force>>(const contact::ContactCoefficients&, double,
                                                                          const ContactListSoa&, OutputSoa&);

}  // namespace stickslip::bench
