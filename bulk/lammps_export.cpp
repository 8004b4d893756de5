// The scene as a LAMMPS input deck (bench/lammps/compare.sh runs it next to `stickslip bed`).
//
// Damping: LAMMPS takes γ_n per unit effective mass (force m_eff γ_n v_n, m_eff = m/2 for a pair,
// m for fix wall/gran). With DampingInput::restitution the scene's e_n is the target of both
// contact kinds, so the pair and the wall need different γ_n; LAMMPS has one γ_n in pair_coeff
// and one in each fix wall/gran, so both are matched exactly.
// Wall motion: LAMMPS's wiggle is z_w = lo + A(1 − cos 2πft). A `wiggle` scene maps exactly
// (lo = 0); a `sine` scene (z_w = A sin 2πft) is exported with lo = −A, i.e. the same motion a
// quarter period later — equivalent in a steady state, not step by step.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "bulk/output.hpp"

namespace stickslip::bulk {

void export_lammps(const std::string& path, const Bed& bed, const RunInfo& info) {
  const Scene& s = bed.scene();
  const auto pc = s.coefficients(contact::ContactKind::pair);
  const auto wc = s.coefficients(contact::ContactKind::wall);
  if (s.law.end_rule != contact::EndRule::overlap)
    throw contact::ParameterError("law.end_rule", std::string(contact::to_string(s.law.end_rule)),
                                  "overlap (LAMMPS gran/hooke/history has only the overlap rule)");
  const double L = s.base_length, H = s.top_wall_height;
  const double lo = s.wall_motion == WallMotion::wiggle ? 0.0 : -s.amplitude;
  const double zlo = s.wall_min() - 1.0, zhi = H + 1.0;
  const std::string data_path = path + ".data";
  const std::string data_name = std::filesystem::path(data_path).filename().string();

  // Data file: the bed's current state (positions, velocities, spins).
  {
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
    write_file_atomic(data_path, d.str());
  }

  std::ostringstream o;
  o.precision(17);
  o << "# LAMMPS input deck written by stickslip " << info.provenance.version << "\n"
    << "# command: " << info.provenance.command_line << "\n"
    << "# scene: " << to_json(s).dump() << "\n"
    << "# pair:  k_n = " << pc.k_n << ", k_t = " << pc.k_t << ", gamma_n = " << pc.gamma_n
    << " (per unit m_eff = m/2; e_n = " << contact::timescales(s.law, contact::ContactKind::pair).restitution_overlap
    << ")\n"
    << "# wall:  gamma_n = " << wc.gamma_n << " (per unit m_eff = m; e_n = "
    << std::exp(-std::numbers::pi * (wc.gamma_n / (2 * std::sqrt(wc.k_n / wc.effective_mass))) /
                std::sqrt(1 - std::pow(wc.gamma_n / (2 * std::sqrt(wc.k_n / wc.effective_mass)), 2)))
    << ")\n"
    << "# wall motion: LAMMPS wiggle z_w = " << lo << " + A (1 - cos 2 pi f t)"
    << (s.wall_motion == WallMotion::sine ? " (scene: A sin 2 pi f t; same motion a quarter period later)" : "")
    << "\n"
    << "# override on the command line: -var skin S -var every E -var thermo T\n"
    << "variable skin index " << s.skin << "\n"
    << "variable every index 1\n"
    << "variable thermo index 100000\n"
    << "units lj\natom_style sphere\ndimension 3\nboundary p p f\ncomm_modify vel yes\n"
    << "read_data " << data_name << "\n"
    << "pair_style gran/hooke/history " << pc.k_n << ' ' << pc.k_t << ' ' << pc.gamma_n << ' ' << pc.gamma_t << ' '
    << pc.mu << " 1\n"
    << "pair_coeff * *\n"
    << "neighbor ${skin} bin\n"
    << "neigh_modify delay 0 every ${every} check yes\n"
    << "fix gravity all gravity " << s.gravity << " vector 0 0 -1\n"
    << "fix bottom all wall/gran hooke/history " << wc.k_n << ' ' << wc.k_t << ' ' << wc.gamma_n << ' ' << wc.gamma_t
    << ' ' << wc.mu << " 1 zplane " << lo << " NULL wiggle z " << s.amplitude << ' '
    << (s.frequency > 0 ? 1.0 / s.frequency : 1e30) << "\n"
    << "fix top all wall/gran hooke/history " << wc.k_n << ' ' << wc.k_t << ' ' << wc.gamma_n << ' ' << wc.gamma_t
    << ' ' << wc.mu << " 1 zplane NULL " << H << "\n"
    << "fix integrate all nve/sphere\n"
    << "compute rke all erotate/sphere\n"
    << "thermo_style custom step time ke c_rke\n"
    << "thermo_modify norm no\n"
    << "thermo ${thermo}\n";
  for (const auto& st : s.stages) {
    const double dt = s.dt(st);
    const long steps = std::llround(st.duration / dt);
    o << "# stage " << st.name << ": dt = t_c/" << st.steps_per_tc << "\n"
      << "timestep " << dt << "\n"
      << "run " << steps << "\n";
  }
  write_file_atomic(path, o.str());
}

}  // namespace stickslip::bulk
