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
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "bulk/io/lammps.hpp"
#include "bulk/io/output.hpp"

namespace stickslip::bulk {

namespace {
// Upper bound of the bytes of one atom line of a dump (id and ten values at %.17g) and of one
// snapshot's header.
double dump_line_bytes(long n) { return std::to_string(n).size() + 1 + 10 * 24.0; }
constexpr double kSnapshotHeaderBytes = 300.0;
std::string gigabytes(double b) {
  char t[32];
  std::snprintf(t, sizeof t, "%.3g GB", b / 1e9);
  return t;
}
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
  plan["wall"] = {{"lo", s.wall_motion == WallMotion::wiggle ? 0.0 : -s.amplitude},
                  {"amplitude", s.amplitude},
                  {"period", period}};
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
    if (st["sample"].get<bool>())
      states_bytes += (st["steps"].get<long>() / st["sample_every"].get<long>() + 1) * (n * line + kSnapshotHeaderBytes);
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
      throw contact::ParameterError("--lammps-contact-window", opt.contact_window,
                                    "a window whose dumps stay under --lammps-dump-limit = " +
                                        gigabytes(opt.dump_limit_bytes) + ": " + sizes +
                                        " (shorten the window, 0 for none, or raise --lammps-dump-limit)");
    throw contact::ParameterError("--lammps-dump-limit", opt.dump_limit_bytes / 1e9,
                                  "at least the dumps' size: " + sizes + " (raise it or sample less often)");
  }
  return plan;
}

void export_lammps(const std::string& path, const Bed& bed, const RunInfo& info, const LammpsExportOptions& opt) {
  const Scene& s = bed.scene();
  const auto pc = s.coefficients(contact::ContactKind::pair);
  const auto wc = s.coefficients(contact::ContactKind::wall);
  if (s.law.end_rule != contact::EndRule::overlap)
    throw contact::ParameterError("law.end_rule", std::string(contact::to_string(s.law.end_rule)),
                                  "overlap (LAMMPS gran/hooke/history has only the overlap rule)");
  const double L = s.base_length, H = s.top_wall_height;
  const std::string data_path = path + ".data";
  const std::string deck_name = std::filesystem::path(path).filename().string();
  const std::string data_name = deck_name + ".data";
  nlohmann::json plan = lammps_deck_plan(bed, opt, deck_name);  // refuses before anything is written
  plan["scene"] = to_json(s);
  plan["code_version"] = info.provenance.version;
  plan["command"] = info.provenance.command_line;
  const double lo = plan["wall"]["lo"].get<double>();
  const double zlo = plan["box"][2][0].get<double>(), zhi = plan["box"][2][1].get<double>();
  const double period = plan["wall"]["period"].get<double>();
  const bool window = !plan["contact_dump"].is_null();

  // Data file: the bed's current state (positions, velocities, spins).
  std::ostringstream d;
  d.precision(17);
  d << "LAMMPS data file written by stickslip " << info.provenance.version << " (stickslip bed --export-lammps)\n\n"
    << bed.position().size() << " atoms\n1 atom types\n\n"
    << "0 " << L << " xlo xhi\n0 " << L << " ylo yhi\n" << zlo << ' ' << zhi << " zlo zhi\n\n"
    << "Atoms # sphere\n\n";
  const double density = s.law.mass / (std::numbers::pi / 6.0 * std::pow(s.law.diameter, 3));
  for (std::size_t i = 0; i < bed.position().size(); ++i) {
    const Vec3& x = bed.position()[i];
    d << i + 1 << " 1 " << s.law.diameter << ' ' << density << ' ' << x.x << ' ' << x.y << ' ' << x.z << '\n';
  }
  d << "\nVelocities\n\n";
  for (std::size_t i = 0; i < bed.position().size(); ++i) {
    const Vec3& v = bed.velocity()[i];
    const Vec3& w = bed.omega()[i];
    d << i + 1 << ' ' << v.x << ' ' << v.y << ' ' << v.z << ' ' << w.x << ' ' << w.y << ' ' << w.z << '\n';
  }

  std::ostringstream o;
  o.precision(17);
  auto bottom_wall = [&] {
    o << "fix bottom all wall/gran hooke/history " << wc.k_n << ' ' << wc.k_t << ' ' << wc.gamma_n << ' '
      << wc.gamma_t << ' ' << wc.mu << " 1 zplane " << lo << " NULL wiggle z " << s.amplitude << ' ' << period
      << "\n";
  };
  o << kLammpsDeckFirstLine << ' ' << info.provenance.version << "\n"
    << "# command: " << info.provenance.command_line << "\n"
    << "# run it in this directory: lmp -in " << deck_name << "  (or mpirun -np P lmp -in " << deck_name << ")\n"
    << "# then: stickslip analyze --lammps " << deck_name << " --out DIR\n"
    << "# dumps: " << plan["states_dump"].get<std::string>() << " (id x y z vx vy vz omegax omegay omegaz every "
       "sample_interval in sampling stages): about "
    << gigabytes(plan["states_dump_bytes"].get<double>());
  if (window)
    o << "; " << plan["contact_dump"].get<std::string>() << " (every step for "
      << plan["contact_window"]["time"].get<double>() << " time units, the atoms within "
      << plan["near_gap"].get<double>() << " d of a contact): at most "
      << gigabytes(plan["contact_dump_max_bytes"].get<double>()) << " (all atoms every step), in a dilute bed a few % of it";
  o << "\n"
    << "# pair:  k_n = " << pc.k_n << ", k_t = " << pc.k_t << ", gamma_n = " << pc.gamma_n
    << " (per unit m_eff = m/2; e_n = " << contact::timescales(s.law, contact::ContactKind::pair).restitution_overlap
    << ")\n"
    << "# wall:  gamma_n = " << wc.gamma_n << " (per unit m_eff = m; e_n = "
    << std::exp(-std::numbers::pi * (wc.gamma_n / (2 * std::sqrt(wc.k_n / wc.effective_mass))) /
                std::sqrt(1 - std::pow(wc.gamma_n / (2 * std::sqrt(wc.k_n / wc.effective_mass)), 2)))
    << ")\n"
    << "# wall motion: LAMMPS wiggle z_w = " << lo << " + A (1 - cos 2 pi f (t - t_0)), t_0 per stage below"
    << (s.wall_motion == WallMotion::sine ? " (scene: A sin 2 pi f t; same motion a quarter period later)" : "")
    << "\n"
    << "# " << kLammpsDeckTag << ' ' << plan.dump() << "\n"
    << "# override on the command line: -var skin S -var every E -var thermo T\n"
    << "variable skin index " << s.skin << "\n"
    << "variable every index 1\n"
    << "variable thermo index 100000\n"
    << "units lj\natom_style sphere\ndimension 3\nboundary p p f\ncomm_modify vel yes\n"
    // MPI ranks split the base only: the bed is a thin layer at the bottom of a tall box, and
    // LAMMPS's default would cut the longest side, z, leaving one rank with every particle.
    << "processors * * 1\n"
    << "read_data " << data_name << "\n";
  if (window) {
    // pair zero reaches near_gap beyond contact, so that compute coord/atom may look that far.
    o << "pair_style hybrid/overlay gran/hooke/history " << pc.k_n << ' ' << pc.k_t << ' ' << pc.gamma_n << ' '
      << pc.gamma_t << ' ' << pc.mu << " 1 zero " << s.law.diameter + plan["near_gap"].get<double>() << "\n"
      << "pair_coeff * * gran/hooke/history\npair_coeff * * zero\n";
  } else {
    o << "pair_style gran/hooke/history " << pc.k_n << ' ' << pc.k_t << ' ' << pc.gamma_n << ' ' << pc.gamma_t << ' '
      << pc.mu << " 1\n"
      << "pair_coeff * *\n";
  }
  o << "neighbor ${skin} bin\n"
    << "neigh_modify delay 0 every ${every} check yes\n"
    << "fix gravity all gravity " << s.gravity << " vector 0 0 -1\n";
  bottom_wall();
  o << "fix top all wall/gran hooke/history " << wc.k_n << ' ' << wc.k_t << ' ' << wc.gamma_n << ' ' << wc.gamma_t
    << ' ' << wc.mu << " 1 zplane NULL " << H << "\n"
    << "fix integrate all nve/sphere\n"
    << "compute rke all erotate/sphere\n"
    << "thermo_style custom step time ke c_rke\n"
    << "thermo_modify norm no\n"
    << "thermo ${thermo}\n";
  const std::string columns = " id x y z vx vy vz omegax omegay omegaz";
  const std::string modify = " time yes units yes sort id format float %.17g";
  double previous_origin = 0.0;
  bool states_opened = false;  // the first sampling stage starts the file, later ones append
  for (std::size_t k = 0; k < plan["stages"].size(); ++k) {
    const auto& st = plan["stages"][k];
    const long steps = st["steps"].get<long>(), first = st["first_step"].get<long>();
    o << "# stage " << st["name"].get<std::string>() << ": dt = t_c/" << s.stages[st["scene_stage"].get<int>()].steps_per_tc
      << ", steps " << first << " to " << first + steps << "\n"
      << "timestep " << st["dt"].get<double>() << "\n";
    if (st["wall_origin_time"].get<double>() != previous_origin) {
      o << "unfix bottom\n";
      bottom_wall();
      previous_origin = st["wall_origin_time"].get<double>();
    }
    if (st["sample"].get<bool>())
      o << "dump states all custom " << st["sample_every"].get<long>() << ' ' << plan["states_dump"].get<std::string>()
        << columns << "\ndump_modify states" << (states_opened ? " append yes" : "") << modify << "\n";
    if (st["sample"].get<bool>()) states_opened = true;
    long done = 0;
    if (window && plan["contact_window"]["stage"].get<int>() == st["scene_stage"].get<int>()) {
      const double gap = plan["near_gap"].get<double>(), R = 0.5 * s.law.diameter;
      const long w = plan["contact_window"]["last_step"].get<long>() - first;
      o << "compute near all coord/atom cutoff " << s.law.diameter + gap << "\n"
        << "variable zwall equal " << lo << "+" << s.amplitude << "*(1.0-cos(2.0*PI*(time-"
        << st["wall_origin_time"].get<double>() << ")/" << period << "))\n"
        << "variable near atom (c_near>0)||(z-v_zwall<" << R + gap << ")||(z>" << H - R - gap << ")\n"
        << "dump contacts all custom 1 " << plan["contact_dump"].get<std::string>() << columns
        << "\ndump_modify contacts" << modify << " thresh v_near == 1\n"
        << "run " << w << "\n"
        << "undump contacts\nuncompute near\n";
      done = w;
    }
    if (steps - done > 0 || steps == 0) o << "run " << steps - done << "\n";
    if (st["sample"].get<bool>()) o << "undump states\n";
  }
  write_file_atomic(data_path, d.str());
  write_file_atomic(path, o.str());
}

}  // namespace stickslip::bulk
