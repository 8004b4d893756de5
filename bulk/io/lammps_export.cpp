// The scene as a LAMMPS input deck, with the dumps `stickslip analyze --lammps` reads back.
//
// Damping: LAMMPS takes γ_n per unit effective mass (force m_eff γ_n v_n, m_eff = m/2 for a pair,
// m for fix wall/gran). With DampingInput::restitution the scene's e_n is the target of both
// contact kinds, so the pair and the wall need different γ_n; LAMMPS has one γ_n in pair_coeff
// and one in each fix wall/gran, so both are matched exactly.
// Wall motion: LAMMPS's wiggle is z_w = lo + A(1 − cos ω(t − t_0)), t_0 the time the fix was
// defined, its phase counted as (steps since t_0)·(current dt). A `wiggle` scene maps exactly
// (lo = 0); a `sine` scene (z_w = A sin 2πft) is exported with lo = −A, i.e. the same motion a
// quarter period later — equivalent in a steady state, not step by step. Because a change of
// timestep would make the phase jump, a stage followed by a stage of another dt is run on to a
// whole number of periods of its own fix, and the next stage defines the wall afresh (phase 0):
// the wall stays continuous (to within ω dt of phase) and the deck records every stage's t_0.
#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <nlohmann/json.hpp>
#include <numbers>
#include <utility>

#include "bulk/io/lammps.hpp"
#include "bulk/io/output.hpp"

namespace stickslip::bulk {

namespace {
// Upper bound of the bytes of one atom line of a dump (id and ten values at %.17g) and of one
// snapshot's header.
double dump_line_bytes(long n) { return std::to_string(n).size() + 1 + 10 * 24.0; }
constexpr double kSnapshotHeaderBytes = 300.0;
std::string gigabytes(double b) { return fmt::format("{:.3g} GB", b / 1e9); }
}  // namespace

nlohmann::json lammps_deck_plan(const Bed& bed, const LammpsExportOptions& opt, const std::string& deck_name) {
  const Scene& s = bed.scene();
  const RunClock& clock = bed.clock();
  const long n = static_cast<long>(bed.position().size());
  const double period = s.frequency > 0 ? 1.0 / s.frequency : 1e30;
  nlohmann::json plan;
  plan["format"] = kLammpsDeckFormat;
  plan["N"] = n;
  plan["units"] = "lj";
  plan["box"] = {{0.0, s.base_length}, {0.0, s.base_length}, {s.wall_min() - 1.0, s.top_wall_height + 1.0}};
  plan["wall"] = {
      {"lo", s.wall_motion == WallMotion::wiggle ? 0.0 : -s.amplitude}, {"amplitude", s.amplitude}, {"period", period}};
  plan["start_time"] = clock.time;  // the bed's time at export; LAMMPS's clock starts at 0
  nlohmann::json stages = nlohmann::json::array();
  long step = 0;
  double t = 0.0, origin = 0.0;
  const int count = static_cast<int>(s.stages.size());
  for (int k = clock.stage; k < count; ++k) {
    const Stage& st = s.stages[k];
    const double dt = s.dt(st);
    const double left = st.duration - (k == clock.stage ? clock.time - clock.stage_start_time : 0.0);
    long steps = std::max(0L, std::lround(left / dt));
    if (!stages.empty() && stages.back()["dt"].get<double>() != dt) origin = t;
    // Run on to a whole number of wall periods (of this stage's fix) when the next dt differs.
    if (k + 1 < count && s.dt(s.stages[k + 1]) != dt && s.frequency > 0 && s.amplitude > 0) {
      const double periods = std::ceil((t + steps * dt - origin) / period - 1e-9);
      steps = std::max(steps, std::lround((origin + periods * period - t) / dt));
    }
    stages.push_back({{"name", st.name},
                      {"scene_stage", k},
                      {"sample", st.sample},
                      {"dt", dt},
                      {"first_step", step},
                      {"steps", steps},
                      {"start_time", t},
                      {"wall_origin_time", origin},
                      {"sample_every", std::max(1L, std::lround(s.sample_interval / dt))}});
    step += steps;
    t += steps * dt;
  }
  plan["stages"] = stages;
  plan["end_time"] = t;
  // Dumps: states every sample_interval in sampling stages; every step over the contact window
  // (from the start of the first sampling stage), only the atoms within near_gap of a contact.
  const double line = dump_line_bytes(n);
  double states_bytes = 0.0;
  for (const auto& st : stages)
    if (st["sample"].get<bool>()) {
      const long snapshots = st["steps"].get<long>() / st["sample_every"].get<long>() + 1;  // whole intervals
      states_bytes += static_cast<double>(snapshots) * (n * line + kSnapshotHeaderBytes);
    }
  plan["states_dump"] = deck_name + ".states.dump";
  plan["states_dump_bytes"] = states_bytes;
  double contact_bytes = 0.0;
  plan["contact_dump"] = nullptr;
  for (const auto& st : stages) {
    if (!st["sample"].get<bool>() || !(opt.contact_window > 0)) continue;
    const double dt = st["dt"].get<double>();
    const long steps = std::min(st["steps"].get<long>(), std::max(1L, std::lround(opt.contact_window / dt)));
    // A contact's last step before touch and first after separation are within v_n dt of touching:
    // 10 U dt holds every approach below 10 U (U the velocity unit, U_0 when the wall moves).
    const double near_gap = 10.0 * s.velocity_unit() * dt;
    plan["contact_dump"] = deck_name + ".contacts.dump";
    plan["contact_window"] = {{"first_step", st["first_step"].get<long>()},
                              {"last_step", st["first_step"].get<long>() + steps},
                              {"time", steps * dt},
                              {"stage", st["scene_stage"]}};
    plan["near_gap"] = near_gap;
    contact_bytes = (steps + 1) * (n * line + kSnapshotHeaderBytes);
    break;
  }
  plan["contact_dump_max_bytes"] = contact_bytes;
  if (states_bytes + contact_bytes > opt.dump_limit_bytes) {
    const std::string sizes = "the states dump takes " + gigabytes(states_bytes) +
                              " and the every-step contact dump up to " + gigabytes(contact_bytes);
    if (contact_bytes > 0)
      throw contact::ParameterError(
          "--lammps-contact-window", opt.contact_window,
          "a window whose dumps stay under --lammps-dump-limit = " + gigabytes(opt.dump_limit_bytes) + ": " + sizes +
              " (shorten the window, 0 for none, or raise --lammps-dump-limit)");
    throw contact::ParameterError("--lammps-dump-limit", opt.dump_limit_bytes / 1e9,
                                  "at least the dumps' size: " + sizes + " (raise it or sample less often)");
  }
  return plan;
}

namespace {

// The deck's numbers are written at 17 significant digits (%.17g): they round-trip.
template <class... Args>
void put(std::string& out, fmt::format_string<Args...> format, Args&&... args) {
  fmt::format_to(std::back_inserter(out), format, std::forward<Args>(args)...);
}

// The data file: the bed's current state (positions, velocities, spins).
std::string data_file(const Bed& bed, const std::string& version, double zlo, double zhi) {
  const Scene& s = bed.scene();
  const double L = s.base_length;
  std::string d;
  put(d,
      "LAMMPS data file written by stickslip {} (stickslip bed --export-lammps)\n\n{} atoms\n1 atom types\n\n"
      "0 {:.17g} xlo xhi\n0 {:.17g} ylo yhi\n{:.17g} {:.17g} zlo zhi\n\nAtoms # sphere\n\n",
      version, bed.position().size(), L, L, zlo, zhi);
  const double density = s.law.mass / (std::numbers::pi / 6.0 * std::pow(s.law.diameter, 3));
  for (std::size_t i = 0; i < bed.position().size(); ++i) {
    const Vec3& x = bed.position()[i];
    put(d, "{} 1 {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", i + 1, s.law.diameter, density, x.x, x.y, x.z);
  }
  d += "\nVelocities\n\n";
  for (std::size_t i = 0; i < bed.position().size(); ++i) {
    const Vec3& v = bed.velocity()[i];
    const Vec3& w = bed.omega()[i];
    put(d, "{} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", i + 1, v.x, v.y, v.z, w.x, w.y, w.z);
  }
  return d;
}

// What the deck's writers share: the scene, its contact coefficients, the plan, the wall.
struct Deck {
  const Scene& s;
  const RunInfo& info;
  const nlohmann::json& plan;
  std::string deck_name, data_name;
  contact::ContactCoefficients pc, wc;
  double lo = 0.0, period = 0.0;
  bool window = false;

  // The moving bottom wall (LAMMPS wiggle), defined afresh at each new wall origin.
  void bottom_wall(std::string& o) const {
    put(o,
        "fix bottom all wall/gran hooke/history {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} 1 zplane {:.17g} NULL wiggle z "
        "{:.17g} {:.17g}\n",
        wc.k_n, wc.k_t, wc.gamma_n, wc.gamma_t, wc.mu, lo, s.amplitude, period);
  }

  // The comment lines: provenance, how to run and analyse it, the dumps, the coefficients, and the
  // plan (kLammpsDeckTag) that stickslip analyze reads back.
  void header(std::string& o) const {
    put(o, "{} {}\n# command: {}\n", kLammpsDeckFirstLine, info.provenance.version, info.provenance.command_line);
    put(o, "# run it in this directory: lmp -in {0}  (or mpirun -np P lmp -in {0})\n", deck_name);
    put(o, "# then: stickslip analyze --lammps {} --out DIR\n", deck_name);
    put(o, "# dumps: {} (id x y z vx vy vz omegax omegay omegaz every sample_interval in sampling stages): about {}",
        plan["states_dump"].get<std::string>(), gigabytes(plan["states_dump_bytes"].get<double>()));
    if (window)
      put(o,
          "; {} (every step for {:.17g} time units, the atoms within {:.17g} d of a contact): at most {} (all atoms "
          "every step), in a dilute bed a few % of it",
          plan["contact_dump"].get<std::string>(), plan["contact_window"]["time"].get<double>(),
          plan["near_gap"].get<double>(), gigabytes(plan["contact_dump_max_bytes"].get<double>()));
    const double wall_zeta = wc.gamma_n / (2 * std::sqrt(wc.k_n / wc.effective_mass));
    put(o, "\n# pair:  k_n = {:.17g}, k_t = {:.17g}, gamma_n = {:.17g} (per unit m_eff = m/2; e_n = {:.17g})\n", pc.k_n,
        pc.k_t, pc.gamma_n, contact::timescales(s.law, contact::ContactKind::pair).restitution_overlap);
    put(o, "# wall:  gamma_n = {:.17g} (per unit m_eff = m; e_n = {:.17g})\n", wc.gamma_n,
        std::exp(-std::numbers::pi * wall_zeta / std::sqrt(1 - std::pow(wall_zeta, 2))));
    put(o, "# wall motion: LAMMPS wiggle z_w = {:.17g} + A (1 - cos 2 pi f (t - t_0)), t_0 per stage below{}\n", lo,
        s.wall_motion == WallMotion::sine ? " (scene: A sin 2 pi f t; same motion a quarter period later)" : "");
    put(o, "# {} {}\n", kLammpsDeckTag, plan.dump());
  }

  // The set-up: variables, units and box, the data file, the pair style, gravity, the walls, the
  // integrator and the thermo output.
  void setup(std::string& o) const {
    put(o, "# override on the command line: -var skin S -var every E -var thermo T\nvariable skin index {:.17g}\n",
        s.skin);
    o += "variable every index 1\n"
         "variable thermo index 100000\n"
         "units lj\natom_style sphere\ndimension 3\nboundary p p f\ncomm_modify vel yes\n"
         // MPI ranks split the base only: the bed is a thin layer at the bottom of a tall box, and
         // LAMMPS's default would cut the longest side, z, leaving one rank with every particle.
         "processors * * 1\n";
    put(o, "read_data {}\n", data_name);
    if (window) {
      // pair zero reaches near_gap beyond contact, so that compute coord/atom may look that far.
      put(o, "pair_style hybrid/overlay gran/hooke/history {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} 1 zero {:.17g}\n",
          pc.k_n, pc.k_t, pc.gamma_n, pc.gamma_t, pc.mu, s.law.diameter + plan["near_gap"].get<double>());
      o += "pair_coeff * * gran/hooke/history\npair_coeff * * zero\n";
    } else {
      put(o, "pair_style gran/hooke/history {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} 1\n", pc.k_n, pc.k_t, pc.gamma_n,
          pc.gamma_t, pc.mu);
      o += "pair_coeff * *\n";
    }
    o += "neighbor ${skin} bin\n"
         "neigh_modify delay 0 every ${every} check yes\n";
    put(o, "fix gravity all gravity {:.17g} vector 0 0 -1\n", s.gravity);
    bottom_wall(o);
    put(o, "fix top all wall/gran hooke/history {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} 1 zplane NULL {:.17g}\n",
        wc.k_n, wc.k_t, wc.gamma_n, wc.gamma_t, wc.mu, s.top_wall_height);
    o += "fix integrate all nve/sphere\n"
         "compute rke all erotate/sphere\n"
         "thermo_style custom step time ke c_rke\n"
         "thermo_modify norm no\n"
         "thermo ${thermo}\n";
  }

  // The every-step contact dump of the window, from the stage's first step: the atoms near a
  // contact (compute coord/atom, or within reach of a wall). Returns the steps it runs.
  long contact_window(std::string& o, const nlohmann::json& st, const std::string& columns,
                      const std::string& modify) const {
    const double gap = plan["near_gap"].get<double>(), R = 0.5 * s.law.diameter, H = s.top_wall_height;
    const long first = st["first_step"].get<long>();
    const long w = plan["contact_window"]["last_step"].get<long>() - first;
    put(o, "compute near all coord/atom cutoff {:.17g}\n", s.law.diameter + gap);
    put(o, "variable zwall equal {:.17g}+{:.17g}*(1.0-cos(2.0*PI*(time-{:.17g})/{:.17g}))\n", lo, s.amplitude,
        st["wall_origin_time"].get<double>(), period);
    put(o, "variable near atom (c_near>0)||(z-v_zwall<{:.17g})||(z>{:.17g})\n", R + gap, H - R - gap);
    put(o, "dump contacts all custom 1 {}{}\ndump_modify contacts{} thresh v_near == 1\n",
        plan["contact_dump"].get<std::string>(), columns, modify);
    put(o, "run {}\nundump contacts\nuncompute near\n", w);
    return w;
  }

  // The stages: each its timestep, the wall defined afresh at a new origin, the states dump of the
  // sampling stages (the first starts the file, later ones append) and the contact window.
  void stages(std::string& o) const {
    const std::string columns = " id x y z vx vy vz omegax omegay omegaz";
    const std::string modify = " time yes units yes sort id format float %.17g";
    double previous_origin = 0.0;
    bool states_opened = false;
    for (std::size_t k = 0; k < plan["stages"].size(); ++k) {
      const auto& st = plan["stages"][k];
      const long steps = st["steps"].get<long>(), first = st["first_step"].get<long>();
      put(o, "# stage {}: dt = t_c/{:.17g}, steps {} to {}\ntimestep {:.17g}\n", st["name"].get<std::string>(),
          s.stages[st["scene_stage"].get<int>()].steps_per_tc, first, first + steps, st["dt"].get<double>());
      if (st["wall_origin_time"].get<double>() != previous_origin) {
        o += "unfix bottom\n";
        bottom_wall(o);
        previous_origin = st["wall_origin_time"].get<double>();
      }
      const bool sample = st["sample"].get<bool>();
      if (sample)
        put(o, "dump states all custom {} {}{}\ndump_modify states{}{}\n", st["sample_every"].get<long>(),
            plan["states_dump"].get<std::string>(), columns, states_opened ? " append yes" : "", modify);
      if (sample) states_opened = true;
      long done = 0;
      if (window && plan["contact_window"]["stage"].get<int>() == st["scene_stage"].get<int>())
        done = contact_window(o, st, columns, modify);
      if (steps - done > 0 || steps == 0) put(o, "run {}\n", steps - done);
      if (sample) o += "undump states\n";
    }
  }
};

}  // namespace

void export_lammps(const std::string& path, const Bed& bed, const RunInfo& info, const LammpsExportOptions& opt) {
  const Scene& s = bed.scene();
  if (s.law.end_rule != contact::EndRule::overlap)
    throw contact::ParameterError("law.end_rule", std::string(contact::to_string(s.law.end_rule)),
                                  "overlap (LAMMPS gran/hooke/history has only the overlap rule)");
  const std::string deck_name = std::filesystem::path(path).filename().string();
  nlohmann::json plan = lammps_deck_plan(bed, opt, deck_name);  // refuses before anything is written
  plan["scene"] = to_json(s);
  plan["code_version"] = info.provenance.version;
  plan["command"] = info.provenance.command_line;
  const Deck deck{s,
                  info,
                  plan,
                  deck_name,
                  deck_name + ".data",
                  s.coefficients(contact::ContactKind::pair),
                  s.coefficients(contact::ContactKind::wall),
                  plan["wall"]["lo"].get<double>(),
                  plan["wall"]["period"].get<double>(),
                  !plan["contact_dump"].is_null()};
  const std::string data =
      data_file(bed, info.provenance.version, plan["box"][2][0].get<double>(), plan["box"][2][1].get<double>());
  std::string o;
  deck.header(o);
  deck.setup(o);
  deck.stages(o);
  write_file_atomic(path + ".data", data);
  write_file_atomic(path, o);
}

}  // namespace stickslip::bulk
