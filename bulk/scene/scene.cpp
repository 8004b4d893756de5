#include "bulk/scene/scene.hpp"

#include "collision/tables/collision_map.hpp"
#include "collision/solver/integrators.hpp"
#include "common/json_number_check.hpp"

#include <cstdio>
#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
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

long Scene::particle_count() const { return std::lround(number_density * base_length * base_length); }

double Scene::base_velocity() const { return 2.0 * std::numbers::pi * amplitude * frequency; }

double Scene::contact_time() const { return contact::timescales(law, tc_contact).contact_duration(law.end_rule); }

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

namespace {

// The scene's own enums as (value, name) tables: to_string and the parsing of a scene file both
// read them, and a refusal lists the allowed names.
template <class E>
struct EnumName {
  E value;
  std::string_view name;
};
constexpr EnumName<WallMotion> kWallMotions[] = {{WallMotion::sine, "sine"}, {WallMotion::wiggle, "wiggle"}};
constexpr EnumName<EngineKind> kEngines[] = {{EngineKind::soft, "soft"}, {EngineKind::event, "event"}};
constexpr EnumName<EventMap> kEventMaps[] = {{EventMap::reference, "reference"}, {EventMap::verlet, "verlet"}};

template <class E, std::size_t N>
std::string_view name_of(const EnumName<E> (&names)[N], E value) {
  for (const auto& n : names)
    if (n.value == value) return n.name;
  return "?";
}

// Parses `text` as one of `names`; throws ParameterError(key, text, "a | b").
template <class E, std::size_t N>
E parse_enum(const EnumName<E> (&names)[N], const std::string& key, const std::string& text) {
  std::string allowed;
  for (const auto& n : names) {
    if (text == n.name) return n.value;
    allowed += (allowed.empty() ? "" : " | ") + std::string(n.name);
  }
  throw ParameterError(key, text, allowed);
}

}  // namespace

std::string_view to_string(WallMotion m) { return name_of(kWallMotions, m); }
std::string_view to_string(EngineKind e) { return name_of(kEngines, e); }
std::string_view to_string(EventMap m) { return name_of(kEventMaps, m); }

namespace {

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

// One key of the scene JSON and how its value is written and read: the one list of fields that
// to_json and scene_from_json both walk (in this order, which is also the order of refusals).
template <class Owner>
struct Field {
  const char* key;
  std::function<json(const Owner&)> write;
  // Reads the key from the enclosing object `j` (absent: the value stays); `prefix` ("law.",
  // "stages.0.") makes the name of a refusal the key as written in the scene.
  std::function<void(const json& j, Owner&, const std::string& prefix)> read;
};

// A number, integer, bool or string member, reached by `get` (a generic lambda returning a reference).
template <class Owner, class Get>
Field<Owner> value_field(const char* key, Get get) {
  return {key, [get](const Owner& o) { return json(get(o)); },
          [key, get](const json& j, Owner& o, const std::string& prefix) { read(j, key, get(o), prefix); }};
}

// An enum member written as its name; `parse` throws ParameterError, renamed to the scene key.
template <class Owner, class Get, class ToString, class Parse>
Field<Owner> enum_field(const char* key, Get get, ToString name, Parse parse) {
  return {key, [get, name](const Owner& o) { return json(std::string(name(get(o)))); },
          [key, get, parse](const json& j, Owner& o, const std::string& prefix) {
            if (!j.contains(key)) return;
            std::string text;
            read(j, key, text, prefix);
            try {
              get(o) = parse(text);
            } catch (const ParameterError& e) {
              throw e.renamed(prefix + key);
            }
          }};
}

template <class E, std::size_t N>
auto scene_enum(const EnumName<E> (&names)[N]) {
  return [&names](const std::string& text) { return parse_enum(names, "", text); };
}

const std::vector<Field<Scene>>& top_fields() {
  static const std::vector<Field<Scene>> fields = {
      value_field<Scene>(
          "number_density", [](auto& s) -> auto& { return s.number_density; }),
      value_field<Scene>(
          "base_length", [](auto& s) -> auto& { return s.base_length; }),
      value_field<Scene>(
          "amplitude", [](auto& s) -> auto& { return s.amplitude; }),
      value_field<Scene>(
          "frequency", [](auto& s) -> auto& { return s.frequency; }),
      enum_field<Scene>(
          "wall_motion", [](auto& s) -> auto& { return s.wall_motion; }, [](WallMotion m) { return to_string(m); },
          scene_enum(kWallMotions)),
      value_field<Scene>(
          "top_wall_height", [](auto& s) -> auto& { return s.top_wall_height; }),
      value_field<Scene>(
          "gravity", [](auto& s) -> auto& { return s.gravity; }),
  };
  return fields;
}

// The keys after "law" and before "stages", and those after "stages".
const std::vector<Field<Scene>>& engine_fields() {
  static const std::vector<Field<Scene>> fields = {
      enum_field<Scene>(
          "tc_contact", [](auto& s) -> auto& { return s.tc_contact; },
          [](contact::ContactKind k) { return contact::to_string(k); },
          [](const std::string& t) { return contact::contact_kind_from_string(t); }),
      enum_field<Scene>(
          "engine", [](auto& s) -> auto& { return s.engine; }, [](EngineKind e) { return to_string(e); },
          scene_enum(kEngines)),
      enum_field<Scene>(
          "event_map", [](auto& s) -> auto& { return s.event_map; }, [](EventMap m) { return to_string(m); },
          scene_enum(kEventMaps)),
      value_field<Scene>(
          "event_map_steps_per_tc", [](auto& s) -> auto& { return s.event_map_steps_per_tc; }),
      value_field<Scene>(
          "event_table", [](auto& s) -> auto& { return s.event_table; }),
  };
  return fields;
}

const std::vector<Field<Scene>>& sampling_fields() {
  static const std::vector<Field<Scene>> fields = {
      value_field<Scene>(
          "sample_interval", [](auto& s) -> auto& { return s.sample_interval; }),
      value_field<Scene>(
          "bin_width", [](auto& s) -> auto& { return s.bin_width; }),
      value_field<Scene>(
          "blocks", [](auto& s) -> auto& { return s.blocks; }),
      value_field<Scene>(
          "bed_height", [](auto& s) -> auto& { return s.bed_height; }),
      value_field<Scene>(
          "fit_min_fraction", [](auto& s) -> auto& { return s.fit_min_fraction; }),
      value_field<Scene>(
          "fit_min_count", [](auto& s) -> auto& { return s.fit_min_count; }),
      value_field<Scene>(
          "max_contact_records", [](auto& s) -> auto& { return s.max_contact_records; }),
      value_field<Scene>(
          "seed", [](auto& s) -> auto& { return s.seed; }),
      value_field<Scene>(
          "initial_spacing", [](auto& s) -> auto& { return s.initial_spacing; }),
      value_field<Scene>(
          "initial_speed", [](auto& s) -> auto& { return s.initial_speed; }),
      value_field<Scene>(
          "initial_energy_ratio", [](auto& s) -> auto& { return s.initial_energy_ratio; }),
      value_field<Scene>(
          "skin", [](auto& s) -> auto& { return s.skin; }),
      value_field<Scene>(
          "checkpoint_interval", [](auto& s) -> auto& { return s.checkpoint_interval; }),
  };
  return fields;
}

// The keys of "law" (γ_n of the wall is the scene's, the rest the contact law's).
const std::vector<Field<Scene>>& law_fields() {
  static const std::vector<Field<Scene>> fields = {
      value_field<Scene>(
          "k_n", [](auto& s) -> auto& { return s.law.k_n; }),
      value_field<Scene>(
          "kappa", [](auto& s) -> auto& { return s.law.kappa; }),
      value_field<Scene>(
          "e_n", [](auto& s) -> auto& { return s.law.e_n; }),
      value_field<Scene>(
          "mu", [](auto& s) -> auto& { return s.law.mu; }),
      value_field<Scene>(
          "gamma_t_ratio", [](auto& s) -> auto& { return s.law.gamma_t_ratio; }),
      enum_field<Scene>(
          "end_rule", [](auto& s) -> auto& { return s.law.end_rule; },
          [](contact::EndRule r) { return contact::to_string(r); },
          [](const std::string& t) { return contact::end_rule_from_string(t); }),
      enum_field<Scene>(
          "damping_input", [](auto& s) -> auto& { return s.law.damping_input; },
          [](contact::DampingInput d) { return contact::to_string(d); },
          [](const std::string& t) { return contact::damping_input_from_string(t); }),
      value_field<Scene>(
          "gamma_n", [](auto& s) -> auto& { return s.law.gamma_n; }),
      value_field<Scene>(
          "gamma_n_wall", [](auto& s) -> auto& { return s.gamma_n_wall; }),
      value_field<Scene>(
          "mass", [](auto& s) -> auto& { return s.law.mass; }),
      value_field<Scene>(
          "diameter", [](auto& s) -> auto& { return s.law.diameter; }),
  };
  return fields;
}

const std::vector<Field<Stage>>& stage_fields() {
  static const std::vector<Field<Stage>> fields = {
      value_field<Stage>(
          "name", [](auto& s) -> auto& { return s.name; }),
      value_field<Stage>(
          "duration", [](auto& s) -> auto& { return s.duration; }),
      value_field<Stage>(
          "steps_per_tc", [](auto& s) -> auto& { return s.steps_per_tc; }),
      value_field<Stage>(
          "sample", [](auto& s) -> auto& { return s.sample; }),
  };
  return fields;
}

template <class Owner>
void write_fields(json& j, const std::vector<Field<Owner>>& fields, const Owner& o) {
  for (const auto& f : fields) j[f.key] = f.write(o);
}
template <class Owner>
void read_fields(const json& j, const std::vector<Field<Owner>>& fields, Owner& o, const std::string& prefix) {
  for (const auto& f : fields) f.read(j, o, prefix);
}

}  // namespace

json to_json(const Scene& s) {
  json j = json::object(), law = json::object(), stages = json::array();
  write_fields(j, top_fields(), s);
  write_fields(law, law_fields(), s);
  j["law"] = law;
  write_fields(j, engine_fields(), s);
  for (const Stage& st : s.stages) {
    json stage = json::object();
    write_fields(stage, stage_fields(), st);
    stages.push_back(stage);
  }
  j["stages"] = stages;
  write_fields(j, sampling_fields(), s);
  return j;
}

Scene scene_from_json(const json& j) {
  if (!j.is_object()) throw ParameterError("scene", j.dump(), "a JSON object");
  Scene s = default_scene();
  json known = to_json(s);
  known["provenance"] = nullptr;  // where a scene file came from (e.g. `stickslip calibrate`'s law.json): not read
  reject_unknown(j, known, "");
  read_fields(j, top_fields(), s, "");
  if (j.contains("law")) {
    const json& l = j.at("law");
    if (!l.is_object()) throw ParameterError("law", l.dump(), "a JSON object");
    reject_unknown(l, known.at("law"), "law.");
    read_fields(l, law_fields(), s, "law.");
  }
  read_fields(j, engine_fields(), s, "");
  if (j.contains("stages")) {
    const json& st = j.at("stages");
    if (!st.is_array() || st.empty()) throw ParameterError("stages", st.dump(), "a non-empty array of stages");
    s.stages.clear();
    const json known_stage = known.at("stages").at(0);
    for (std::size_t i = 0; i < st.size(); ++i) {
      const std::string prefix = "stages." + std::to_string(i) + ".";
      if (!st[i].is_object()) throw ParameterError(prefix.substr(0, prefix.size() - 1), st[i].dump(), "a JSON object");
      reject_unknown(st[i], known_stage, prefix);
      Stage stage;
      read_fields(st[i], stage_fields(), stage, prefix);
      s.stages.push_back(stage);
    }
  }
  read_fields(j, sampling_fields(), s, "");
  return s;
}

Scene load_scene(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ParameterError("scene", path, "a JSON scene file (this is a directory)");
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
    if (!next)
      throw ParameterError(key, text, "a known scene key (see bulk/README.md or bulk/scene/scenes/default.json)");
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
  const std::string text = fmt::format(
      "a contact time t_c = {:.3g} that makes stage {} ({}, duration {:g}) {:.3g} steps of dt = t_c/{:g}; "
      "the soft engine needs [1, {:.0e}] steps per stage",
      s.contact_time(), i, st.name, st.duration, steps, st.steps_per_tc, kMaxStageSteps);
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
                               " with engine = event (stage " + std::to_string(i) +
                               " would take duration/sample_interval "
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
  // included, and the bound below which a contact still ends (collision::verlet_max_dt, the impact solver's limit): dt
  // = t_c/N below it. It is a single contact's limit; a particle pressed by several contacts at once has faster modes,
  // which the run's blow-up checks catch (Bed::run, SoftEngine).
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
