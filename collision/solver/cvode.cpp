// SUNDIALS CVODE integrator of the impact (see integrators.hpp).
//
// Same model as the reference (reference.cpp): frozen normal n̂ = +x, small-overlap limit, pair or
// wall, γ_t ≥ 0, both end rules. Unlike the reference it makes no use of the closed forms: it
// integrates the full body state and takes every force from the one contact evaluator
// (contact/lsd_law.hpp), composed once with with_lsd_law as the bed DEM does.
//
// State y (16 components): δ, v_i, v_j, ω_i, ω_j, tangential history ξ (3-vectors; j stays at rest
// for a wall). The right-hand side is smooth only between switches, so the contact is integrated
// piece by piece: CVODE's root finding stops each piece at the next switch, the new phase is
// decided there the way reference.cpp's `decide` does, and the integration restarts (CVodeReInit).
//
//   phase   force                                                   ξ̇
//   stick   LsdLaw::evaluate(c, state, ξ, dt = 0)                    v_s
//   slide   F_n from the normal_force helper, F_t = μ q F_n ŝ         0 (ξ slaved to the cap,
//           (ŝ fixed for the slide)                                     set when the slide ends)
// q = ±1 is the sign of F_n on the current segment (|F_n| = q F_n there). In a slide the force is the
// cap itself, not the evaluator's clamp of an integrated history: integration drift of ξ would
// otherwise flip phases. Past the root that ends a piece (where CVODE's last step of the piece
// reaches) the right-hand side is the piece's smooth continuation (see ContactOde::force).
//
// Root functions (all located on decreasing crossings):
//   separation       overlap rule: δ;  force rule: k_n δ + m_eff γ_n v_n
//   F_n sign         overlap rule, γ_n > 0, repulsive segment: k_n δ + m_eff γ_n v_n (the cap μ|F_n|
//                    has a kink there; the history resets onto the cap)
//   stick → slide    μ q F_n − |F_trial|,  F_trial = −k_t ξ − m_eff γ_t v_s
//   slide → stick    ŝ·dF_trial/dt|free − μ q dF_n/dt  (reference.cpp's h2: the free trial-force rate
//                    along the slide falls below the cap rate), dF_trial/dt|free = −k_t v_s − m_eff γ_t v̇_s
//   slip reversal    sign(v_s0·k̂) v_s·k̂ (bookkeeping only, no restart)
//
// Adams runs with the fixed-point (functional) iteration: the contact ODE is not stiff (its rates
// are ω_0, ω_t = √(7κ/2) ω_0 ≤ 1.8 ω_0 for κ ≤ 0.95, and damping rates below them), so a Newton
// iteration only adds the Jacobian (16 difference-quotient evaluations after every restart) and the
// dense solves. Measured over the test grid at rtol 1e-10: fixed point 343 µs/impact, Newton 568 µs,
// same accuracy (max |Δβ| 5e-9 and 3e-9). BDF uses dense Newton with the difference-quotient Jacobian.
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "collision/solver/integrators.hpp"
#include "contact/lsd_law.hpp"

namespace stickslip::collision {

namespace {

using contact::ContactCoefficients;
using contact::ContactForce;
using contact::ContactKinematics;
using contact::ContactState;
using contact::EndRule;

// ---- RAII for the SUNDIALS objects -------------------------------------------------------------

struct ContextFree {
  void operator()(SUNContext ctx) const { SUNContext_Free(&ctx); }
};
struct VectorFree {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct MatrixFree {
  void operator()(SUNMatrix a) const { SUNMatDestroy(a); }
};
struct LinearSolverFree {
  void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
};
struct NonlinearSolverFree {
  void operator()(SUNNonlinearSolver s) const { SUNNonlinSolFree(s); }
};
struct CvodeFree {
  void operator()(void* mem) const { CVodeFree(&mem); }
};
using ContextPtr = std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextFree>;
using VectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorFree>;
using MatrixPtr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixFree>;
using LinearSolverPtr = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinearSolverFree>;
using NonlinearSolverPtr = std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>, NonlinearSolverFree>;
using CvodePtr = std::unique_ptr<void, CvodeFree>;

// ---- state layout ------------------------------------------------------------------------------

constexpr int kOverlap = 0, kVi = 1, kVj = 4, kOmegaI = 7, kOmegaJ = 10, kHistory = 13, kStateSize = 16;

inline Vec3 get3(const sunrealtype* y, int i) { return {y[i], y[i + 1], y[i + 2]}; }
inline void put3(sunrealtype* y, int i, const Vec3& v) {
  y[i] = v.x;
  y[i + 1] = v.y;
  y[i + 2] = v.z;
}

struct Bodies {
  double overlap;
  Vec3 v_i, v_j, omega_i, omega_j, history;
};

inline Bodies unpack(const sunrealtype* y) {
  return {y[kOverlap], get3(y, kVi), get3(y, kVj), get3(y, kOmegaI), get3(y, kOmegaJ), get3(y, kHistory)};
}

enum class Root { separation, normal_force_sign, stick_limit, slide_limit, slip_reversal };

// The contact ODE of one law (compile-time composed), its current phase and its root functions.
template <class Law>
struct ContactOde {
  ContactCoefficients c;
  Vec3 n{1, 0, 0}, k{0, 1, 0};
  bool pair = true;
  bool tangential = false;  // friction is on and there is slip to resist (as reference.cpp)
  double inv_m = 0.0, inv_inertia = 0.0;
  double reversal_sign = 1.0;  // sign of the pre-collision slip along k̂

  // Phase of the current piece.
  bool sliding = false;
  double q = 1.0;  // sign of F_n on this segment
  Vec3 slide_dir;  // ŝ, direction of F_t during a slide
  bool reversed = false;
  std::vector<Root> roots;

  bool bad_value = false;  // the right-hand side met a non-finite value

  ContactState contact_state(const Bodies& b) const { return {n, b.overlap, b.v_i - b.v_j, b.omega_i, b.omega_j}; }

  // Signed k_n δ + m_eff γ_n v_n (the evaluator's helper without the force rule's clamp): smooth
  // through the sign change, for the root functions.
  double signed_normal_force(double overlap, double normal_velocity) const {
    return contact::normal_force<EndRule::overlap>(c, overlap, normal_velocity);
  }

  // Normal force, tangential force and torques composed as the evaluator composes them.
  ContactForce compose(const ContactState& s, double normal_force_value, const Vec3& tangential_force,
                       bool on_cap) const {
    ContactForce f;
    f.normal_force = normal_force_value;
    f.tangential_force = tangential_force;
    f.force_on_i = -normal_force_value * s.normal + tangential_force;
    const Vec3 lever = cross(s.normal, tangential_force);
    f.torque_on_i = c.radius_i * lever;
    f.torque_on_j = c.radius_j * lever;
    f.sliding = on_cap;
    return f;
  }

  // The slide's force: F_n from the law's helper, F_t = μ q F_n ŝ on the cap.
  ContactForce slide_force(const ContactState& s) const {
    const ContactKinematics kin = contact::contact_kinematics(c, s);
    const double f_n = signed_normal_force(s.overlap, kin.normal_velocity);
    return compose(s, f_n, (c.mu * q * f_n) * slide_dir, true);
  }

  // The force of the current piece. Within a piece the evaluator's clamps (F_n ≥ 0 under the force
  // rule, |F_t| ≤ μ|F_n|) are inactive: where they would act is exactly the root that ends the
  // piece. CVODE's last step of a piece reaches past that root before the root is located and the
  // state interpolated back, so past it the right-hand side must be the piece's smooth continuation
  // (signed F_n, the unclamped spring): a kink or jump inside that step (e.g. F_t → 0 where the
  // force rule clamps F_n) spoils the interpolated state at the root (β off by up to 3e-7 at rtol
  // 1e-10 for Adams before this). The slide is smooth by construction (signed F_n, fixed ŝ).
  ContactForce force(const Bodies& b) const {
    const ContactState s = contact_state(b);
    if constexpr (Law::friction) {
      if (tangential && sliding) return slide_force(s);
    }
    Vec3 history = b.history;  // a copy: with dt = 0 the evaluator only caps it
    ContactForce f = Law::evaluate(c, s, history, 0.0);
    const bool normal_clamped = Law::end_rule == EndRule::force && f.normal_force == 0.0;
    if (normal_clamped || f.sliding) {
      const ContactKinematics kin = contact::contact_kinematics(c, s);
      Vec3 spring;
      if constexpr (Law::friction) spring = trial_force(b.history, kin.slip_velocity);
      f = compose(s, signed_normal_force(s.overlap, kin.normal_velocity), spring, false);
    }
    return f;
  }

  // ẏ = f(y).
  void derivative(const sunrealtype* y, sunrealtype* ydot) {
    const Bodies b = unpack(y);
    const ContactForce f = force(b);
    const Vec3 v_ij = b.v_i - b.v_j;
    ydot[kOverlap] = dot(v_ij, n);
    put3(ydot, kVi, inv_m * f.force_on_i);
    put3(ydot, kOmegaI, inv_inertia * f.torque_on_i);
    put3(ydot, kVj, pair ? -inv_m * f.force_on_i : Vec3{});
    put3(ydot, kOmegaJ, pair ? inv_inertia * f.torque_on_j : Vec3{});
    Vec3 history_rate;
    if (tangential && !sliding) history_rate = contact::contact_kinematics(c, contact_state(b)).slip_velocity;
    put3(ydot, kHistory, history_rate);
  }

  // Normal and slip accelerations (v̇_n, v̇_s) at y under the current phase's force.
  ContactKinematics accelerations(const sunrealtype* y) {
    std::array<sunrealtype, kStateSize> ydot{};
    derivative(y, ydot.data());
    const ContactState rates{n, 0.0, get3(ydot.data(), kVi) - get3(ydot.data(), kVj), get3(ydot.data(), kOmegaI),
                             get3(ydot.data(), kOmegaJ)};
    return contact::contact_kinematics(c, rates);  // linear: the same map takes rates to rates
  }

  Vec3 trial_force(const Vec3& history, const Vec3& slip_velocity) const {
    return contact::tangential_trial_force<Law::tangential_damping>(c, history, slip_velocity);
  }

  // Slide → stick root (reference.cpp's h2, sign flipped): ŝ·(free trial-force rate) − cap rate.
  double slide_margin(const sunrealtype* y) {
    const Bodies b = unpack(y);
    const ContactKinematics kin = contact::contact_kinematics(c, contact_state(b));
    const ContactKinematics acc = accelerations(y);
    // d/dt(−k_t ξ − m γ_t v_s) with ξ̇ = v_s: the trial force's own linear map applied to (v_s, v̇_s).
    const Vec3 free_rate = trial_force(kin.slip_velocity, acc.slip_velocity);
    // dF_n/dt = k_n v_n + m_eff γ_n v̇_n: the same linear map applied to (v_n, v̇_n).
    const double normal_force_rate = signed_normal_force(kin.normal_velocity, acc.normal_velocity);
    return dot(slide_dir, free_rate) - c.mu * q * normal_force_rate;
  }

  double root_value(Root root, const sunrealtype* y) {
    const Bodies b = unpack(y);
    const ContactKinematics kin = contact::contact_kinematics(c, contact_state(b));
    switch (root) {
      case Root::separation:
        return Law::end_rule == EndRule::overlap ? b.overlap : signed_normal_force(b.overlap, kin.normal_velocity);
      case Root::normal_force_sign:
        return signed_normal_force(b.overlap, kin.normal_velocity);
      case Root::stick_limit:
        return c.mu * q * signed_normal_force(b.overlap, kin.normal_velocity) -
               norm(trial_force(b.history, kin.slip_velocity));
      case Root::slide_limit:
        return slide_margin(y);
      case Root::slip_reversal:
        return reversed ? 1.0 : reversal_sign * dot(kin.slip_velocity, k);
    }
    return 1.0;
  }

  // The phase at a switch, decided from the state as reference.cpp's `decide` does: below the cap
  // → stick; above it → the history resets onto the cap and the contact slides; on it → it slides
  // if the free trial force would outgrow the cap. May reset ξ in y.
  //
  // Two cases need more care than the reference takes, because there the direction of the trial
  // force is rounding noise:
  //  - leaving a slide, the trial force is the cap μ|F_n| ŝ by construction; recomputing it from the
  //    slaved ξ cancels −k_t ξ against m γ_t v_s (noise ~1e-16 m γ_t |v_s|, far above a cap near 0);
  //  - where the cap is zero (the F_n sign change, or the first touch of an elastic contact) the
  //    history resets onto it, F_trial = 0, and only the spring's free loading rate
  //    Ḟ_trial = −k_t v_s − m γ_t v̇_s has a direction: slide along it iff |Ḟ_trial| > μ d|F_n|/dt.
  void decide(sunrealtype* y, bool cap_through_zero) {
    const bool leaving_slide = sliding;
    sliding = false;
    if (!tangential) return;
    const Bodies b = unpack(y);
    const ContactKinematics kin = contact::contact_kinematics(c, contact_state(b));
    const double cap = c.mu * std::abs(signed_normal_force(b.overlap, kin.normal_velocity));
    if (cap_through_zero || cap == 0.0) {
      Vec3 damper;
      if constexpr (Law::tangential_damping) damper = (c.effective_mass * c.gamma_t) * kin.slip_velocity;
      put3(y, kHistory, -damper / c.k_t);  // F_trial = 0
      sliding = true;                      // F_t = μ q F_n ŝ ≈ 0 whatever ŝ: the accelerations
      slide_dir = Vec3{};                  //   of the zero tangential force
      const ContactKinematics acc = accelerations(y);
      const Vec3 loading = trial_force(kin.slip_velocity, acc.slip_velocity);
      const double rate = norm(loading);
      sliding = rate > 0.0;
      if (!sliding) return;
      slide_dir = loading / rate;
      sliding = slide_margin(y) > 0.0;
      if (sliding) set_slaved_history(y);
      return;
    }
    const Vec3 ft = leaving_slide ? cap * slide_dir : trial_force(b.history, kin.slip_velocity);
    const double ft_norm = norm(ft);
    const double scale = std::max({ft_norm, cap, 1e-300});
    if (ft_norm < cap - 1e-12 * scale) return;
    if (ft_norm > 0.0) {
      slide_dir = ft / ft_norm;
    } else {
      const double slip = norm(kin.slip_velocity);
      if (slip == 0.0) return;                // no force and no slip: nothing to slide
      slide_dir = -kin.slip_velocity / slip;  // the direction −k_t v_s the free spring will load
    }
    // Above the cap the history resets onto it (the LAMMPS clamp); on the cap the rates decide.
    // (Damping can put the trial force above the cap at first touch, m γ_t v_s0 > μ m γ_n v_n0,
    // with the free rate already below the cap rate: the reset, then sticking.)
    if (ft_norm > cap + 1e-12 * scale) set_slaved_history(y);
    sliding = true;  // tentatively, to evaluate the rates under the capped force
    sliding = slide_margin(y) > 0.0;
  }

  // During a slide ξ is slaved to the cap: −k_t ξ − m γ_t v_s = μ q F_n ŝ.
  void set_slaved_history(sunrealtype* y) const {
    const Bodies b = unpack(y);
    const ContactKinematics kin = contact::contact_kinematics(c, contact_state(b));
    const double cap = c.mu * std::abs(signed_normal_force(b.overlap, kin.normal_velocity));
    Vec3 damper;
    if constexpr (Law::tangential_damping) damper = (c.effective_mass * c.gamma_t) * kin.slip_velocity;
    put3(y, kHistory, -(cap * slide_dir + damper) / c.k_t);
  }
};

template <class Law>
int rhs_function(sunrealtype, N_Vector y, N_Vector ydot, void* user_data) {
  auto* ode = static_cast<ContactOde<Law>*>(user_data);
  ode->derivative(N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  const sunrealtype* d = N_VGetArrayPointer(ydot);
  for (int i = 0; i < kStateSize; ++i)
    if (!std::isfinite(d[i])) {
      ode->bad_value = true;
      return -1;  // unrecoverable
    }
  return 0;
}

template <class Law>
int root_function(sunrealtype, N_Vector y, sunrealtype* g, void* user_data) {
  auto* ode = static_cast<ContactOde<Law>*>(user_data);
  const sunrealtype* yy = N_VGetArrayPointer(y);
  for (std::size_t i = 0; i < ode->roots.size(); ++i) g[i] = ode->root_value(ode->roots[i], yy);
  return 0;
}

void error_handler(int code, const char* module, const char* function, char* msg, void* user_data) {
  if (code >= 0) return;  // warnings: the result reports steps and tolerances, nothing to add
  auto* out = static_cast<std::string*>(user_data);
  *out = std::string(module) + "::" + function + ": " + msg;
}

void check(int flag, const char* what, const std::string& message) {
  if (flag < 0)
    throw std::runtime_error(std::string("cvode impact: ") + what + " failed (flag " + std::to_string(flag) + ")" +
                             (message.empty() ? "" : ": " + message));
}

// The initial state y0 of the impact's pre-collision bodies, and the ODE's coefficients and its
// tangential bookkeeping from it; returns the initial kinematics (the tolerances' scales).
template <class Law>
ContactKinematics start_ode(ContactOde<Law>& ode, const ImpactResult& r, std::array<sunrealtype, kStateSize>& y0) {
  const ImpactSetup& su = r.setup;
  ode.c = contact::coefficients(su.law, su.contact);
  ode.pair = su.contact == contact::ContactKind::pair;
  const double m = su.law.mass, R = 0.5 * su.law.diameter;
  ode.inv_m = 1.0 / m;
  ode.inv_inertia = 1.0 / (contact::kInertiaFactor * m * R * R);
  y0 = {};
  put3(y0.data(), kVi, r.pre.v_i);
  put3(y0.data(), kVj, r.pre.v_j);
  put3(y0.data(), kOmegaI, r.pre.omega_i);
  put3(y0.data(), kOmegaJ, r.pre.omega_j);
  const ContactKinematics kin0 = contact::contact_kinematics(ode.c, ode.contact_state(unpack(y0.data())));
  const double slip0 = dot(kin0.slip_velocity, ode.k);
  ode.tangential = Law::friction && norm(kin0.slip_velocity) != 0.0;
  ode.reversal_sign = slip0 >= 0.0 ? 1.0 : -1.0;
  ode.reversed = slip0 == 0.0;  // nothing to reverse
  return kin0;
}

// Absolute tolerances: atol_scale times each component's natural scale. e_n is measured against
// v_n0 and β against |v_s0|, so normal (x) components scale with v_n0 and tangential ones with
// |v_s0|: with |G| for both, the atol-limited error of the small one dominates at grazing or
// near-normal incidence (Δβ ≈ 4e-8 at γ = 0.5°, rtol 1e-12).
std::array<sunrealtype, kStateSize> absolute_tolerances(const ImpactResult& r, const ContactKinematics& kin0,
                                                        double omega_0) {
  const double scale = r.settings.atol_scale, R = 0.5 * r.setup.law.diameter;
  const double vn0 = kin0.normal_velocity;
  const double vs0 = norm(kin0.slip_velocity) > 0.0 ? norm(kin0.slip_velocity) : r.setup.speed;
  std::array<sunrealtype, kStateSize> atol{};
  atol[kOverlap] = scale * vn0 / omega_0;
  for (int body : {kVi, kVj}) {
    atol[body] = scale * vn0;
    atol[body + 1] = atol[body + 2] = scale * vs0;
  }
  for (int i = kOmegaI; i < kHistory; ++i) atol[i] = scale * vs0 / R;
  for (int i = kHistory; i < kStateSize; ++i) atol[i] = scale * vs0 / omega_0;
  return atol;
}

// The SUNDIALS objects of one integration. Members are destroyed in reverse order: the CVODE
// memory first, as the SUNDIALS examples free them, the context last; the error handler writes
// into `message`, which outlives them all. Not movable (CVODE holds &message and the ODE).
struct CvodeSession {
  std::string message;
  ContextPtr ctx;
  VectorPtr y, abstol;
  MatrixPtr matrix;
  LinearSolverPtr linear;
  NonlinearSolverPtr fixed_point;
  CvodePtr mem;
  bool bdf = false;

  CvodeSession() = default;
  CvodeSession(const CvodeSession&) = delete;
  CvodeSession& operator=(const CvodeSession&) = delete;

  sunrealtype* state() const { return N_VGetArrayPointer(y.get()); }

  // Creates the objects for `ode` from y0 (decided by ode.decide before CVodeInit, which copies y:
  // the first touch may reset ξ) with tolerances rtol and atol: Adams with the fixed-point
  // iteration, or BDF with dense Newton.
  template <class Law>
  void open(ContactOde<Law>& ode, const std::array<sunrealtype, kStateSize>& y0,
            const std::array<sunrealtype, kStateSize>& atol, double rtol, bool use_bdf) {
    bdf = use_bdf;
    SUNContext raw_ctx = nullptr;
    if (SUNContext_Create(nullptr, &raw_ctx) != 0) throw std::runtime_error("cvode impact: SUNContext_Create failed");
    ctx.reset(raw_ctx);
    y.reset(N_VNew_Serial(kStateSize, ctx.get()));
    abstol.reset(N_VNew_Serial(kStateSize, ctx.get()));
    if (!y || !abstol) throw std::runtime_error("cvode impact: N_VNew_Serial failed");
    sunrealtype* yy = state();
    std::copy(y0.begin(), y0.end(), yy);
    ode.decide(yy, false);
    std::copy(atol.begin(), atol.end(), N_VGetArrayPointer(abstol.get()));
    mem.reset(CVodeCreate(bdf ? CV_BDF : CV_ADAMS, ctx.get()));
    if (!mem) throw std::runtime_error("cvode impact: CVodeCreate failed");
    check(CVodeSetErrHandlerFn(mem.get(), error_handler, &message), "CVodeSetErrHandlerFn", message);
    check(CVodeInit(mem.get(), rhs_function<Law>, 0.0, y.get()), "CVodeInit", message);
    check(CVodeSVtolerances(mem.get(), rtol, abstol.get()), "CVodeSVtolerances", message);
    check(CVodeSetUserData(mem.get(), &ode), "CVodeSetUserData", message);
    check(CVodeSetMaxNumSteps(mem.get(), 1000000), "CVodeSetMaxNumSteps", message);
    if (bdf) {
      matrix.reset(SUNDenseMatrix(kStateSize, kStateSize, ctx.get()));
      if (!matrix) throw std::runtime_error("cvode impact: SUNDenseMatrix failed");
      linear.reset(SUNLinSol_Dense(y.get(), matrix.get(), ctx.get()));
      if (!linear) throw std::runtime_error("cvode impact: SUNLinSol_Dense failed");
      check(CVodeSetLinearSolver(mem.get(), linear.get(), matrix.get()), "CVodeSetLinearSolver", message);
    } else {
      fixed_point.reset(SUNNonlinSol_FixedPoint(y.get(), 0, ctx.get()));
      if (!fixed_point) throw std::runtime_error("cvode impact: SUNNonlinSol_FixedPoint failed");
      check(CVodeSetNonlinearSolver(mem.get(), fixed_point.get()), "CVodeSetNonlinearSolver", message);
    }
  }

  // Adds the steps and right-hand-side evaluations of the piece just integrated to r.
  void add_counters(ImpactResult& r) {
    long int steps = 0, rhs = 0, rhs_jacobian = 0;
    check(CVodeGetNumSteps(mem.get(), &steps), "CVodeGetNumSteps", message);
    check(CVodeGetNumRhsEvals(mem.get(), &rhs), "CVodeGetNumRhsEvals", message);
    if (bdf) check(CVodeGetNumLinRhsEvals(mem.get(), &rhs_jacobian), "CVodeGetNumLinRhsEvals", message);
    r.steps += steps;
    r.rhs_evaluations += rhs + rhs_jacobian;  // the difference-quotient Jacobian evaluates the law too
  }
};

// The root functions of the piece that starts at t (every switch is a decreasing crossing); from
// the second piece on, CVODE restarts there from the state in y.
template <class Law>
void start_piece(CvodeSession& cv, ContactOde<Law>& ode, int piece, double t, bool force_sign_root) {
  ode.roots.clear();
  ode.roots.push_back(Root::separation);
  if (force_sign_root) ode.roots.push_back(Root::normal_force_sign);
  if (ode.tangential) ode.roots.push_back(ode.sliding ? Root::slide_limit : Root::stick_limit);
  if (!ode.reversed) ode.roots.push_back(Root::slip_reversal);
  if (piece > 0) check(CVodeReInit(cv.mem.get(), t, cv.y.get()), "CVodeReInit", cv.message);
  const int n_roots = static_cast<int>(ode.roots.size());
  check(CVodeRootInit(cv.mem.get(), n_roots, root_function<Law>), "CVodeRootInit", cv.message);
  std::vector<int> directions(ode.roots.size(), -1);
  check(CVodeSetRootDirection(cv.mem.get(), directions.data()), "CVodeSetRootDirection", cv.message);
}

// Integrates from t to the next root that switches the phase (a slip reversal on the way is only
// noted in r); t moves there. Returns CVODE's root flags of that stop, one per ode.roots.
template <class Law>
std::vector<int> integrate_to_switch(CvodeSession& cv, ContactOde<Law>& ode, double t_limit, double& t,
                                     ImpactResult& r) {
  std::vector<int> found(ode.roots.size());
  bool switched = false;
  while (!switched) {
    sunrealtype t_reached = t;
    const int flag = CVode(cv.mem.get(), t_limit, cv.y.get(), &t_reached, CV_NORMAL);
    if (ode.bad_value) throw std::runtime_error("cvode impact: non-finite right-hand side");
    check(flag, "CVode", cv.message);
    t = t_reached;
    if (flag != CV_ROOT_RETURN)
      throw std::runtime_error("cvode impact: no separation within two contact times (missed root)");
    check(CVodeGetRootInfo(cv.mem.get(), found.data()), "CVodeGetRootInfo", cv.message);
    for (std::size_t i = 0; i < ode.roots.size(); ++i) {
      if (found[i] == 0) continue;
      if (ode.roots[i] == Root::slip_reversal) {
        if (!ode.reversed) {
          ode.reversed = true;
          r.slip_reversed = true;
          r.slip_reversal_time = t;
        }
      } else {
        switched = true;
      }
    }
  }
  return found;
}

// Whether root `which` is among those found.
template <class Law>
bool found_root(const ContactOde<Law>& ode, const std::vector<int>& found, Root which) {
  for (std::size_t i = 0; i < ode.roots.size(); ++i)
    if (found[i] != 0 && ode.roots[i] == which) return true;
  return false;
}

template <class Law>
void integrate(ImpactResult& r) {
  const ImpactSetup& su = r.setup;
  const IntegratorSettings& set = r.settings;
  const auto ts = contact::timescales(su.law, su.contact);
  const bool overlap_rule = Law::end_rule == EndRule::overlap;

  ContactOde<Law> ode;
  std::array<sunrealtype, kStateSize> y0{};
  const ContactKinematics kin0 = start_ode(ode, r, y0);
  CvodeSession cv;
  cv.open(ode, y0, absolute_tolerances(r, kin0, ts.omega_0), set.rtol, set.integrator == Integrator::cvode_bdf);
  sunrealtype* yy = cv.state();

  // The contact ends by π/ω_d at the latest (the normal motion does not feel the tangential one);
  // integrating towards twice that only bounds a run whose separation root were missed.
  const double t_limit = 2.0 * ts.contact_duration_overlap;
  const bool force_sign_root = overlap_rule && ode.c.gamma_n > 0.0;
  bool repulsive = true;
  double t = 0.0, piece_start = 0.0;
  r.steps = 0;
  r.rhs_evaluations = 0;
  r.repulsive_end = 0.0;

  constexpr int kMaxPieces = 10000;
  for (int piece = 0;; ++piece) {
    if (piece == kMaxPieces) throw std::runtime_error("cvode impact: more than 10000 phase switches");
    start_piece(cv, ode, piece, t, force_sign_root && repulsive);
    const std::vector<int> found = integrate_to_switch(cv, ode, t_limit, t, r);
    cv.add_counters(r);
    log_phase(r.phases, piece_start, t, ode.sliding);
    piece_start = t;
    if (found_root(ode, found, Root::separation)) break;
    const bool force_sign = found_root(ode, found, Root::normal_force_sign);
    if (ode.sliding) ode.set_slaved_history(yy);  // leave the slide with the cap's history
    if (force_sign) {
      repulsive = false;
      ode.q = -1.0;
      r.repulsive_end = t;
    }
    ode.decide(yy, force_sign);
  }

  r.contact_duration = t;
  if (repulsive) r.repulsive_end = t;
  const Bodies end = unpack(yy);
  r.post = r.pre;
  r.post.v_i = end.v_i;
  r.post.omega_i = end.omega_i;
  if (ode.pair) {
    r.post.v_j = end.v_j;
    r.post.omega_j = end.omega_j;
  }
}

}  // namespace

void integrate_cvode(ImpactResult& r) {
  contact::with_lsd_law(r.setup.law, [&](auto law) { integrate<decltype(law)>(r); });
}

}  // namespace stickslip::collision
