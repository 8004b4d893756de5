#include "bulk/scene.hpp"

#include "bulk/bed.hpp"
#include "collision/collision_map.hpp"
#include "collision/integrators.hpp"
#include "common/json_number_check.hpp"

#include <cstdio>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iterator>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <type_traits>

namespace stickslip::bulk {

using contact::ParameterError;
using nlohmann::json;

long Scene::particle_count() const {
  return std::lround(number_density * base_length * base_length);
}

double Scene::base_velocity() const { return 2.0 * std::numbers::pi * amplitude * frequency; }

double Scene::contact_time() const {
  return contact::timescales(law, tc_contact).contact_duration(law.end_rule);
}

contact::ContactCoefficients Scene::coefficients(contact::ContactKind kind) const {
  contact::ContactCoefficients c = contact::coefficients(law, kind);
  if (kind == contact::ContactKind::wall && law.damping_input == contact::DampingInput::gamma_per_unit_mass &&
      gamma_n_wall >= 0.0) {
    c.gamma_n = gamma_n_wall;
    c.gamma_t = law.gamma_t_ratio * c.gamma_n;
  }
  return c;
}

double Scene::velocity_unit() const {
  const double u0 = base_velocity();
  return u0 > 0 ? u0 : 1.0;
}

double Scene::dt(const Stage& s) const { return contact_time() / s.steps_per_tc; }

double Scene::wall_position(double t) const { return bulk::wall_position(wall_motion, amplitude, frequency, t); }
double Scene::wall_velocity(double t) const { return bulk::wall_velocity(wall_motion, amplitude, frequency, t); }

double Scene::wall_min() const { return wall_motion == WallMotion::sine ? -amplitude : 0.0; }
double Scene::wall_max() const { return wall_motion == WallMotion::sine ? amplitude : 2.0 * amplitude; }

double Scene::total_time() const {
  double t = 0;
  for (const auto& s : stages) t += s.duration;
  return t;
}

Scene default_scene() {
  Scene s;
  s.law.k_n = 1.0e8;
  s.law.kappa = 2.0 / 7.0;
  s.law.e_n = 0.95;
  s.law.mu = 0.5;
  s.stages = {Stage{"equilibrate", 20.0, 10.0, false}, Stage{"sample", 5.0, 100.0, true}};
  return s;
}

std::string_view to_string(WallMotion m) { return m == WallMotion::sine ? "sine" : "wiggle"; }
std::string_view to_string(EngineKind e) { return e == EngineKind::soft ? "soft" : "event"; }
std::string_view to_string(EventMap m) { return m == EventMap::reference ? "reference" : "verlet"; }

namespace {

WallMotion wall_motion_from_string(const std::string& s) {
  if (s == "sine") return WallMotion::sine;
  if (s == "wiggle") return WallMotion::wiggle;
  throw ParameterError("wall_motion", s, "sine | wiggle");
}

contact::DampingInput damping_input_from_string(const std::string& s) {
  if (s == "restitution") return contact::DampingInput::restitution;
  if (s == "gamma_per_unit_mass") return contact::DampingInput::gamma_per_unit_mass;
  throw ParameterError("law.damping_input", s, "restitution | gamma_per_unit_mass");
}

// Reads j[key] into out, as strictly as --set: nlohmann's get<> would truncate 10.5 to an int and
// wrap −5 to a huge unsigned.
template <class T>
void read(const json& j, const char* key, T& out, const std::string& prefix = "") {
  const auto it = j.find(key);
  if (it == j.end()) return;
  const auto refuse = [&](const char* what) { throw ParameterError(prefix + key, it->dump(), what); };
  if constexpr (std::is_same_v<T, bool>) {
    if (!it->is_boolean()) refuse("true | false");
  } else if constexpr (std::is_integral_v<T> && std::is_unsigned_v<T>) {
    if (!it->is_number_unsigned() && !(it->is_number_integer() && it->template get<std::int64_t>() >= 0))
      refuse("a non-negative integer");
  } else if constexpr (std::is_integral_v<T>) {
    if (!it->is_number_integer()) refuse("an integer");
    if (it->is_number_unsigned() && it->template get<std::uint64_t>() > std::uint64_t(INT64_MAX))
      refuse("an integer in range");
    const auto v = it->template get<std::int64_t>();
    if (v < std::numeric_limits<T>::min() || v > std::numeric_limits<T>::max()) refuse("an integer in range");
  } else if constexpr (std::is_floating_point_v<T>) {
    if (!it->is_number()) refuse("a number");
  } else {
    if (!it->is_string()) refuse("a string");
  }
  out = it->template get<T>();
}

void reject_unknown(const json& j, const json& known, const std::string& prefix) {
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!known.contains(it.key()))
      throw ParameterError(prefix + it.key(), it.value().dump(), "a known scene key (see bulk/README.md)");
}

}  // namespace

json to_json(const Scene& s) {
  json law = {{"k_n", s.law.k_n},
              {"kappa", s.law.kappa},
              {"e_n", s.law.e_n},
              {"mu", s.law.mu},
              {"gamma_t_ratio", s.law.gamma_t_ratio},
              {"end_rule", std::string(contact::to_string(s.law.end_rule))},
              {"damping_input", std::string(contact::to_string(s.law.damping_input))},
              {"gamma_n", s.law.gamma_n},
              {"gamma_n_wall", s.gamma_n_wall},
              {"mass", s.law.mass},
              {"diameter", s.law.diameter}};
  json stages = json::array();
  for (const auto& st : s.stages)
    stages.push_back({{"name", st.name}, {"duration", st.duration}, {"steps_per_tc", st.steps_per_tc}, {"sample", st.sample}});
  return {{"number_density", s.number_density},
          {"base_length", s.base_length},
          {"amplitude", s.amplitude},
          {"frequency", s.frequency},
          {"wall_motion", std::string(to_string(s.wall_motion))},
          {"top_wall_height", s.top_wall_height},
          {"gravity", s.gravity},
          {"law", law},
          {"tc_contact", std::string(contact::to_string(s.tc_contact))},
          {"engine", std::string(to_string(s.engine))},
          {"event_map", std::string(to_string(s.event_map))},
          {"event_map_steps_per_tc", s.event_map_steps_per_tc},
          {"event_table", s.event_table},
          {"stages", stages},
          {"sample_interval", s.sample_interval},
          {"bin_width", s.bin_width},
          {"blocks", s.blocks},
          {"bed_height", s.bed_height},
          {"fit_min_fraction", s.fit_min_fraction},
          {"fit_min_count", s.fit_min_count},
          {"max_contact_records", s.max_contact_records},
          {"seed", s.seed},
          {"initial_spacing", s.initial_spacing},
          {"initial_speed", s.initial_speed},
          {"initial_energy_ratio", s.initial_energy_ratio},
          {"skin", s.skin},
          {"checkpoint_interval", s.checkpoint_interval}};
}

Scene scene_from_json(const json& j) {
  if (!j.is_object()) throw ParameterError("scene", j.dump(), "a JSON object");
  Scene s = default_scene();
  json known = to_json(s);
  known["provenance"] = nullptr;  // where a scene file came from (e.g. `stickslip calibrate`'s law.json): not read
  reject_unknown(j, known, "");
  read(j, "number_density", s.number_density);
  read(j, "base_length", s.base_length);
  read(j, "amplitude", s.amplitude);
  read(j, "frequency", s.frequency);
  std::string text;
  if (j.contains("wall_motion")) {
    read(j, "wall_motion", text);
    s.wall_motion = wall_motion_from_string(text);
  }
  read(j, "top_wall_height", s.top_wall_height);
  read(j, "gravity", s.gravity);
  if (j.contains("law")) {
    const json& l = j.at("law");
    if (!l.is_object()) throw ParameterError("law", l.dump(), "a JSON object");
    reject_unknown(l, known.at("law"), "law.");
    read(l, "k_n", s.law.k_n, "law.");
    read(l, "kappa", s.law.kappa, "law.");
    read(l, "e_n", s.law.e_n, "law.");
    read(l, "mu", s.law.mu, "law.");
    read(l, "gamma_t_ratio", s.law.gamma_t_ratio, "law.");
    if (l.contains("end_rule")) {
      read(l, "end_rule", text, "law.");
      try {
        s.law.end_rule = contact::end_rule_from_string(text);
      } catch (const ParameterError& e) {
        throw e.renamed("law.end_rule");
      }
    }
    if (l.contains("damping_input")) {
      read(l, "damping_input", text, "law.");
      s.law.damping_input = damping_input_from_string(text);
    }
    read(l, "gamma_n", s.law.gamma_n, "law.");
    read(l, "gamma_n_wall", s.gamma_n_wall, "law.");
    read(l, "mass", s.law.mass, "law.");
    read(l, "diameter", s.law.diameter, "law.");
  }
  if (j.contains("tc_contact")) {
    read(j, "tc_contact", text);
    try {
      s.tc_contact = contact::contact_kind_from_string(text);
    } catch (const ParameterError& e) {
      throw e.renamed("tc_contact");
    }
  }
  if (j.contains("engine")) {
    read(j, "engine", text);
    if (text == "soft")
      s.engine = EngineKind::soft;
    else if (text == "event")
      s.engine = EngineKind::event;
    else
      throw ParameterError("engine", text, "soft | event");
  }
  if (j.contains("event_map")) {
    read(j, "event_map", text);
    if (text == "reference")
      s.event_map = EventMap::reference;
    else if (text == "verlet")
      s.event_map = EventMap::verlet;
    else
      throw ParameterError("event_map", text, "reference | verlet");
  }
  read(j, "event_map_steps_per_tc", s.event_map_steps_per_tc);
  read(j, "event_table", s.event_table);
  if (j.contains("stages")) {
    const json& st = j.at("stages");
    if (!st.is_array() || st.empty()) throw ParameterError("stages", st.dump(), "a non-empty array of stages");
    s.stages.clear();
    const json known_stage = to_json(default_scene()).at("stages").at(0);
    for (std::size_t i = 0; i < st.size(); ++i) {
      const std::string prefix = "stages." + std::to_string(i) + ".";
      if (!st[i].is_object()) throw ParameterError(prefix.substr(0, prefix.size() - 1), st[i].dump(), "a JSON object");
      reject_unknown(st[i], known_stage, prefix);
      Stage stage;
      read(st[i], "name", stage.name, prefix);
      read(st[i], "duration", stage.duration, prefix);
      read(st[i], "steps_per_tc", stage.steps_per_tc, prefix);
      read(st[i], "sample", stage.sample, prefix);
      s.stages.push_back(stage);
    }
  }
  read(j, "sample_interval", s.sample_interval);
  read(j, "bin_width", s.bin_width);
  read(j, "blocks", s.blocks);
  read(j, "bed_height", s.bed_height);
  read(j, "fit_min_fraction", s.fit_min_fraction);
  read(j, "fit_min_count", s.fit_min_count);
  read(j, "max_contact_records", s.max_contact_records);
  read(j, "seed", s.seed);
  read(j, "initial_spacing", s.initial_spacing);
  read(j, "initial_speed", s.initial_speed);
  read(j, "initial_energy_ratio", s.initial_energy_ratio);
  read(j, "skin", s.skin);
  read(j, "checkpoint_interval", s.checkpoint_interval);
  return s;
}

Scene load_scene(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ParameterError("scene", path, "a JSON scene file (this is a directory)");
  std::ifstream in(path);
  if (!in) throw ParameterError("scene", path, "a readable JSON scene file");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  check_json_numbers(text);  // 1e-400 would parse to 0 and 1e400 be refused by the file's name only
  json j;
  try {
    j = json::parse(text, nullptr, true, /*ignore_comments=*/true);
  } catch (const json::exception& e) {  // also out_of_range: a number beyond a double, e.g. 1e400
    throw ParameterError("scene", path, std::string("valid JSON with finite numbers (") + e.what() + ")");
  }
  return scene_from_json(j);
}

void apply_setting(json& scene_json, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ParameterError("--set", assignment, "key=value with key a dotted scene path, e.g. law.mu=0.5");
  const std::string key = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  json value;
  try {
    value = json::parse(text);
  } catch (const json::exception&) {  // not JSON, or a number beyond a double (1e400): a string
    value = text;
  }
  // A number below the normal doubles (1e-400 parses to 0, 1e-310 to a subnormal with few digits) is
  // not the value written: refused, not run as 0 (law.mu = 1e-400 ran as mu = 0).
  if (value.is_number_float()) require_representable(key, text, value.get<double>());
  json* node = &scene_json;
  std::stringstream path(key);
  std::string part;
  std::vector<std::string> parts;
  while (std::getline(path, part, '.')) parts.push_back(part);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& p = parts[i];
    json* next = nullptr;
    if (node->is_object() && node->contains(p)) {
      next = &(*node)[p];
    } else if (node->is_array() && !p.empty() && p.find_first_not_of("0123456789") == std::string::npos &&
               std::stoul(p) < node->size()) {
      next = &(*node)[std::stoul(p)];
    }
    if (!next) throw ParameterError(key, text, "a known scene key (see bulk/README.md or bulk/scenes/default.json)");
    node = next;
  }
  if (node->is_number() && !value.is_number()) throw ParameterError(key, text, "a number");
  if (node->is_boolean() && !value.is_boolean()) throw ParameterError(key, text, "true | false");
  if (node->is_number_integer() && value.is_number_float()) throw ParameterError(key, text, "an integer");
  *node = value;
}

namespace {

// Requires a finite v with ok, else a ParameterError naming `name` and the allowed range.
void require(const std::string& name, double v, bool ok, const std::string& allowed) {
  if (!std::isfinite(v) || !ok) throw ParameterError(name, v, allowed);
}

std::string stability_limit(double n_stable) {
  return "> " + std::to_string(n_stable) +
         " (explicit stability limit of velocity Verlet for this law: omega dt < 2(sqrt(1 + zeta^2) - zeta) "
         "on the normal and tangential modes of pair and wall contacts; and a contact ends only for "
         "omega_0 dt < 2(1 - zeta), which binds as e_n -> 0)";
}

// A soft stage of duration > 0 takes duration/dt steps, dt = t_c/steps_per_tc: at least one (else the
// stage would not run at all) and at most kMaxStageSteps (beyond it the count is not a step count
// any machine finishes, and llround of it overflows).
constexpr double kMaxStageSteps = 1e15;
void validate_step_count(const Scene& s, std::size_t i) {
  const Stage& st = s.stages[i];
  if (st.duration <= 0) return;
  const double dt = s.dt(st), steps = st.duration / dt;
  if (steps >= 0.5 && steps <= kMaxStageSteps) return;
  char text[320];
  std::snprintf(text, sizeof text,
                "a contact time t_c = %.3g that makes stage %zu (%s, duration %g) %.3g steps of dt = t_c/%g; "
                "the soft engine needs [1, %.0e] steps per stage",
                s.contact_time(), i, st.name.c_str(), st.duration, steps, st.steps_per_tc, kMaxStageSteps);
  throw ParameterError("law.k_n", s.law.k_n, text);
}

// The event engine's limits. (1) e_n: a particle carried up by the wall leaves each collision at
// e_n times its impact speed, and the TC model keeps that speed (a collision within t_c is elastic),
// so it chatters at intervals of ~2 e_n v/(g + A w^2): 1e6 collisions a period at e_n = 1e-6 (a hang).
// (2) sample_interval: the event engine advances in intervals of sample_interval, so a stage of
// duration T costs T/sample_interval intervals (each a sample of every particle in a sampled stage).
constexpr double kMinEventRestitution = 1e-3;
constexpr double kMaxEventIntervals = 1e8;
void validate_event_engine(const Scene& s) {
  if (!s.event_table.empty()) {  // read now, so that a sweep refuses a bad table before any point runs
    try {
      (void)collision::CollisionMap::from_csv(s.event_table, s.law);
    } catch (const std::exception& e) {
      throw ParameterError("event_table", s.event_table,
                           std::string("a readable collision-map table of this law (") + e.what() + ")");
    }
  }
  require("law.e_n", s.law.e_n, s.law.e_n >= kMinEventRestitution,
          "[1e-3, 1] with engine = event (below it a particle carried by the vibrating wall chatters on it at "
          "e_n times its impact speed, which the TC model keeps: ~1/e_n collisions per period; use engine = soft)");
  for (std::size_t i = 0; i < s.stages.size(); ++i)
    if (s.stages[i].duration / s.sample_interval > kMaxEventIntervals)
      throw ParameterError("sample_interval", s.sample_interval,
                           ">= duration/1e8 = " + ParameterError::format(s.stages[i].duration / kMaxEventIntervals) +
                               " with engine = event (stage " + std::to_string(i) + " would take duration/sample_interval "
                               "intervals, each a sample of every particle)");
}

// The initial kinetic energy per particle, ½ m (s U)² (1 + 1/K_o) (1/K_o only with rotation, μ > 0),
// must stay below the blow-up bound of Bed::run, kBlowUpEnergyFactor m (U²/2 + g (H − min z_w)),
// which would otherwise stop the run at its first check.
void validate_initial_energy(const Scene& s) {
  const double u = s.velocity_unit(), m = s.law.mass;
  const double bound = kBlowUpEnergyFactor * m * (0.5 * u * u + s.gravity * (s.top_wall_height - s.wall_min()));
  const double translation = 0.5 * m * std::pow(s.initial_speed * u, 2);
  require("initial_speed", s.initial_speed, translation < bound,
          "< " + ParameterError::format(std::sqrt(2.0 * bound / m) / u) +
              " U_0 (the initial kinetic energy must stay below the blow-up bound " +
              ParameterError::format(kBlowUpEnergyFactor) + " m(U^2/2 + g H))");
  if (!(s.law.mu > 0.0) || translation <= 0.0) return;
  const double min_ratio = translation / (bound - translation);
  require("initial_energy_ratio", s.initial_energy_ratio, s.initial_energy_ratio > min_ratio,
          "> " + ParameterError::format(min_ratio) +
              " (the initial spin energy KE_T/K_o must keep the kinetic energy below the blow-up bound " +
              ParameterError::format(kBlowUpEnergyFactor) + " m(U^2/2 + g H))");
}

}  // namespace

void validate(const Scene& s, std::size_t first_stepped_stage) {
  try {
    contact::validate(s.law);
  } catch (const ParameterError& e) {
    throw e.renamed("law." + e.name());  // the scene key the user wrote
  }
  require("number_density", s.number_density, s.number_density > 0 && s.number_density <= 50, "(0, 50]");
  // The neighbour grid needs at least 3 columns of width d + skin across the base.
  require("skin", s.skin, s.skin > 0 && s.skin <= 2.0, "(0, 2] d");
  const double min_base = 3.0 * (s.law.diameter + s.skin);
  require("base_length", s.base_length, s.base_length >= min_base && s.base_length <= 1000,
          "[3 (d + skin), 1000] = [" + ParameterError::format(std::round(min_base * 1e9) / 1e9) + ", 1000]");
  const long n = s.particle_count();
  if (n < 1 || n > 10000000) throw ParameterError("number_density", s.number_density, "N = Nd² L² in [1, 1e7]");
  // The outputs are in units of U_0 = 2πAf: a drive below 1e-6 (of d, of √(g/d)) would make v/U_0 of a
  // falling particle overflow in its square (amplitude 1e-160) or dwarf every other energy; a still
  // wall (0) uses √(g d) instead.
  require("amplitude", s.amplitude, s.amplitude == 0 || (s.amplitude >= 1e-6 && s.amplitude <= 10),
          "0 (still wall) or [1e-6, 10] d (the outputs are in units of U_0 = 2 pi A f)");
  require("frequency", s.frequency, s.frequency == 0 || (s.frequency >= 1e-6 && s.frequency <= 1000),
          "0 (still wall) or [1e-6, 1000] (the outputs are in units of U_0 = 2 pi A f)");
  require("gravity", s.gravity, s.gravity >= 0 && s.gravity <= 1000, "[0, 1000]");
  require("law.diameter", s.law.diameter, s.law.diameter == 1.0, "1 (reduced units d = 1)");
  require("law.mass", s.law.mass, s.law.mass == 1.0, "1 (reduced units m = 1)");
  require("law.gamma_n_wall", s.gamma_n_wall, s.gamma_n_wall < 0 || s.gamma_n_wall < 2.0 * std::sqrt(s.law.k_n),
          "< 0 (use the pair's) or below critical damping 2 sqrt(k_n/m)");
  double n_layers = 0;
  {
    const double per_row = std::floor(s.base_length / s.initial_spacing);
    require("initial_spacing", s.initial_spacing, s.initial_spacing >= 1.05 * s.law.diameter && per_row >= 1,
            "[1.05 d, L]");
    n_layers = std::ceil(double(n) / (per_row * per_row));
  }
  const double top = s.wall_max() + s.law.diameter + n_layers * s.initial_spacing;
  require("top_wall_height", s.top_wall_height, s.top_wall_height > top,
          "> " + std::to_string(top) + " (above the initial lattice)");
  require("initial_speed", s.initial_speed, s.initial_speed >= 0 && s.initial_speed <= 100, "[0, 100] U_0");
  require("initial_energy_ratio", s.initial_energy_ratio, s.initial_energy_ratio > 0, "> 0 (KE_T/KE_R at t = 0)");
  validate_initial_energy(s);
  if (s.stages.empty()) throw ParameterError("stages", "[]", "at least one stage");
  // The explicit stability limit of velocity Verlet on one pair and one wall contact, damping
  // included, and the bound below which a contact still ends (collision::verlet_max_dt, the impact solver's limit): dt = t_c/N below it.
  // It is a single contact's limit; a particle pressed by several contacts at once has faster
  // modes, which the run's blow-up checks catch (Bed::run, SoftEngine).
  if (s.engine == EngineKind::event) validate_event_engine(s);
  const double dt_stable = std::min(collision::verlet_max_dt(s.coefficients(contact::ContactKind::pair)),
                                    collision::verlet_max_dt(s.coefficients(contact::ContactKind::wall)));
  const double n_stable = s.contact_time() / dt_stable;
  for (std::size_t i = 0; i < s.stages.size(); ++i) {
    const Stage& st = s.stages[i];
    const std::string prefix = "stages." + std::to_string(i) + ".";
    require(prefix + "duration", st.duration, st.duration >= 0 && st.duration <= 1e7, "[0, 1e7]");
    require(prefix + "steps_per_tc", st.steps_per_tc, st.steps_per_tc >= 5 && st.steps_per_tc <= 1e5, "[5, 1e5]");
    // The event engine has no time step: only the soft engine (and a verlet map, below) is bound by it.
    if (s.engine == EngineKind::soft && i >= first_stepped_stage) {
      require(prefix + "steps_per_tc", st.steps_per_tc, st.steps_per_tc > n_stable, stability_limit(n_stable));
      validate_step_count(s, i);
    }
  }
  // The verlet map solves ~700 angles × tens of phase nodes × 2 contact kinds, each impact N steps:
  // ~20 s of CPU at N = 1e4, minutes beyond, where it is within 2e-3 in β of the reference map.
  require("event_map_steps_per_tc", s.event_map_steps_per_tc,
          s.event_map_steps_per_tc >= 5 && s.event_map_steps_per_tc <= 1e4,
          "[5, 1e4] (the verlet map takes ~20 s of CPU to build at 1e4 and minutes beyond; at 1e4 it is within "
          "2e-3 in beta of event_map = reference, the dt -> 0 limit)");
  if (s.engine == EngineKind::event && s.event_table.empty()) {
    try {
      (void)collision::map_grazing_gap_deg(s.law);  // the map must slide before grazing incidence
    } catch (const ParameterError& e) {
      throw e.renamed("law." + e.name());
    }
  }
  if (s.engine == EngineKind::event && s.event_map == EventMap::verlet)
    require("event_map_steps_per_tc", s.event_map_steps_per_tc, s.event_map_steps_per_tc > n_stable,
            stability_limit(n_stable));
  require("sample_interval", s.sample_interval, s.sample_interval > 0, "> 0");
  require("bin_width", s.bin_width, s.bin_width >= 0.01 && s.bin_width <= 100, "[0.01, 100] d");
  require("blocks", s.blocks, s.blocks >= 2 && s.blocks <= 1000, "[2, 1000]");
  require("bed_height", s.bed_height, s.bed_height >= 0 && s.bed_height <= s.top_wall_height, "[0, H] (0: automatic)");
  require("fit_min_fraction", s.fit_min_fraction, s.fit_min_fraction > 0 && s.fit_min_fraction < 1, "(0, 1)");
  require("fit_min_count", double(s.fit_min_count), s.fit_min_count >= 1, ">= 1");
  require("max_contact_records", double(s.max_contact_records), s.max_contact_records >= 0, ">= 0");
  // GSL's MT19937 takes the low 32 bits of its seed and maps 0 to 4357: only [1, 2^32 − 1] is unique.
  require("seed", static_cast<double>(s.seed), s.seed >= 1 && s.seed <= 0xffffffffULL, "[1, 4294967295]");
  require("checkpoint_interval", s.checkpoint_interval, s.checkpoint_interval >= 0, ">= 0 (0: only at the end)");
}

void set_total_time(Scene& s, double total) {
  if (!std::isfinite(total) || total <= 0) throw ParameterError("--time", total, "> 0");
  const double now = s.total_time();
  if (now <= 0) {
    s.stages.back().duration = total;
    return;
  }
  for (auto& st : s.stages) st.duration *= total / now;
}

}  // namespace stickslip::bulk
