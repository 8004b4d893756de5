// `stickslip analyze --lammps`: LAMMPS dumps read back into the bed's Sampler and ContactLog.
#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <numbers>
#include <sstream>
#include <unordered_map>

#include "bulk/io/lammps.hpp"

namespace stickslip::bulk {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {
std::vector<std::string> words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> w;
  for (std::string t; in >> t;) w.push_back(t);
  return w;
}
bool close_to(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max({1.0, std::abs(a), std::abs(b)}); }
}  // namespace

// ---------------------------------------------------------------------------------------------
// Dumps

DumpReader::DumpReader(const fs::path& path, const json& plan, bool all_atoms)
    : name_(path.string()), atoms_(plan.at("N").get<long>()), all_atoms_(all_atoms) {
  file_.reset(std::fopen(name_.c_str(), "r"));
  if (!file_) throw DumpError(name_ + ": cannot be read (" + std::strerror(errno) + ")");
  for (const auto& axis : plan.at("box"))
    for (const auto& b : axis) box_.push_back(b.get<double>());
}

void DumpReader::fail(const std::string& what) const {
  throw DumpError(name_ + ":" + std::to_string(line_) + ": " + what);
}

bool DumpReader::getline(std::string& s) {
  s.clear();
  char buf[4096];
  bool any = false;
  while (std::fgets(buf, sizeof buf, file_.get())) {
    any = true;
    s += buf;
    if (!s.empty() && s.back() == '\n') {
      s.pop_back();
      break;
    }
  }
  if (any) ++line_;
  return any;
}

bool DumpReader::next(DumpFrame& f) {
  std::string s;
  bool have_time = false, have_units = false, have_step = false;
  long count = -1;
  f.line = line_ + 1;
  auto value_line = [&](const char* what) {
    if (!getline(s)) fail(std::string("the file ends inside a snapshot: expected the ") + what);
    return s;
  };
  // Items before ATOMS, in the order dump custom writes them.
  if (!getline(s)) return false;
  while (true) {
    if (s.rfind("ITEM: UNITS", 0) == 0) {
      const std::string u = words(value_line("units"))[0];
      if (u != "lj") fail("units " + u + ": the deck runs in lj units (reduced m = d = g = 1)");
      have_units = true;
    } else if (s.rfind("ITEM: TIME", 0) == 0 && s.rfind("ITEM: TIMESTEP", 0) != 0) {
      const std::string t = value_line("time");
      char* end = nullptr;
      f.time = std::strtod(t.c_str(), &end);
      if (end == t.c_str()) fail("time '" + t + "' is not a number");
      have_time = true;
    } else if (s.rfind("ITEM: TIMESTEP", 0) == 0) {
      const std::string t = value_line("timestep");
      char* end = nullptr;
      f.step = std::strtol(t.c_str(), &end, 10);
      if (end == t.c_str()) fail("timestep '" + t + "' is not an integer");
      have_step = true;
    } else if (s.rfind("ITEM: NUMBER OF ATOMS", 0) == 0) {
      const std::string t = value_line("number of atoms");
      count = std::strtol(t.c_str(), nullptr, 10);
      if (all_atoms_ ? count != atoms_ : (count < 0 || count > atoms_))
        fail(std::to_string(count) + " atoms: the deck has " + std::to_string(atoms_) +
             (all_atoms_ ? " and this dump holds every atom" : ""));
    } else if (s.rfind("ITEM: BOX BOUNDS", 0) == 0) {
      const auto flags = words(s);
      if (flags.size() < 6 || flags[3] != "pp" || flags[4] != "pp" || flags[5][0] != 'f')
        fail("box boundaries '" + s.substr(17) + "': the deck's box is periodic in x, y and fixed in z (pp pp ff)");
      for (std::size_t k = 0; k < 3; ++k) {
        const auto b = words(value_line("box bounds"));
        if (b.size() < 2 || !close_to(std::stod(b[0]), box_[2 * k]) || !close_to(std::stod(b[1]), box_[2 * k + 1]))
          fail("box bounds '" + s + "' differ from the deck's [" + std::to_string(box_[2 * k]) + ", " +
               std::to_string(box_[2 * k + 1]) + "]");
      }
    } else if (s.rfind("ITEM: ATOMS", 0) == 0) {
      break;
    } else {
      fail("unexpected line '" + s.substr(0, 60) + "' (not a LAMMPS dump custom snapshot)");
    }
    if (!getline(s)) fail("the file ends inside a snapshot (no ITEM: ATOMS)");
  }
  if (!have_step || count < 0) fail("a snapshot without ITEM: TIMESTEP or NUMBER OF ATOMS");
  if (!have_time) fail("a snapshot without ITEM: TIME (the deck writes dump_modify time yes)");
  if (!have_units && f.line == 1) fail("no ITEM: UNITS in the first snapshot (the deck writes dump_modify units yes)");
  if (f.step <= last_step_)
    fail("timestep " + std::to_string(f.step) + " after " + std::to_string(last_step_) +
         ": snapshots out of time order");
  last_step_ = f.step;
  const auto cols = words(s.substr(11));
  const char* need[10] = {"id", "x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz"};
  int where[10];
  for (int k = 0; k < 10; ++k) {
    const auto it = std::find(cols.begin(), cols.end(), need[k]);
    if (it == cols.end())
      fail(std::string("column ") + need[k] + " missing (need id x y z vx vy vz omegax omegay omegaz)");
    where[k] = static_cast<int>(it - cols.begin());
  }
  f.id.resize(count);
  f.x.resize(count);
  f.v.resize(count);
  f.omega.resize(count);
  std::vector<double> val(cols.size());
  std::vector<char> seen(static_cast<std::size_t>(atoms_) + 1, 0);  // an id twice would count one sphere twice
  for (long a = 0; a < count; ++a) {
    if (!getline(s)) fail("the file ends after " + std::to_string(a) + " of " + std::to_string(count) + " atoms");
    const char* p = s.c_str();
    for (std::size_t c = 0; c < cols.size(); ++c) {
      char* end = nullptr;
      val[c] = std::strtod(p, &end);
      if (end == p)
        fail("atom line with " + std::to_string(c) + " values, the header names " + std::to_string(cols.size()));
      p = end;
    }
    while (*p == ' ' || *p == '\t' || *p == '\r') ++p;
    if (*p != '\0') fail("atom line with more values than the " + std::to_string(cols.size()) + " the header names");
    const double id = val[where[0]];
    if (!(id >= 1 && id <= static_cast<double>(atoms_) && id == std::floor(id))) {
      fail(fmt::format("atom id {:.17g} outside 1..{}", id, atoms_));
    }
    f.id[a] = static_cast<long>(id);
    if (seen[f.id[a]]++) fail("atom id " + std::to_string(f.id[a]) + " twice in one snapshot");
    f.x[a] = {val[where[1]], val[where[2]], val[where[3]]};
    f.v[a] = {val[where[4]], val[where[5]], val[where[6]]};
    f.omega[a] = {val[where[7]], val[where[8]], val[where[9]]};
    if (!std::isfinite(f.x[a].x + f.x[a].y + f.x[a].z + norm2(f.v[a]) + norm2(f.omega[a])))
      fail("atom " + std::to_string(f.id[a]) + " has a value that is not finite");
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// The deck

LammpsDeck read_lammps_deck(const std::string& path, const std::optional<Scene>& scene_override) {
  fs::path deck(path);
  auto plan_line = [](const fs::path& p, std::string& json_text) {
    std::ifstream in(p);
    std::string line;
    // A deck begins with its own first line (a LAMMPS log echoes the deck, but not first).
    if (!std::getline(in, line) || line.rfind(kLammpsDeckFirstLine, 0) != 0) return false;
    for (int k = 0; k < 40 && std::getline(in, line); ++k) {
      const std::string tag = std::string("# ") + kLammpsDeckTag + " ";
      if (line.rfind(tag, 0) == 0) {
        json_text = line.substr(tag.size());
        return true;
      }
    }
    return false;
  };
  std::string text;
  if (fs::is_directory(deck)) {
    std::vector<fs::path> found;
    for (const auto& e : fs::directory_iterator(deck))
      if (e.is_regular_file() && e.path().extension() != ".dump" && e.path().extension() != ".data" &&
          plan_line(e.path(), text))
        found.push_back(e.path());
    if (found.size() != 1)
      throw contact::ParameterError(
          "--lammps", path,
          "a deck written by stickslip bed --export-lammps, or a directory holding exactly one (" +
              std::to_string(found.size()) + " found)");
    deck = found[0];
  } else if (!fs::is_regular_file(deck)) {
    throw contact::ParameterError("--lammps", path, "an existing deck file or directory");
  }
  if (!plan_line(deck, text))
    throw DumpError(deck.string() + ":1: not a deck of stickslip bed --export-lammps (no first line '" +
                    kLammpsDeckFirstLine + "...' followed by a '# " + kLammpsDeckTag + "' line)");
  LammpsDeck d;
  d.deck = deck;
  try {
    d.plan = json::parse(text);
  } catch (const std::exception& e) {
    throw DumpError(deck.string() + ": the " + kLammpsDeckTag + " line is not JSON (" + e.what() + ")");
  }
  if (d.plan.value("format", 0) != kLammpsDeckFormat)
    throw DumpError(deck.string() + ": deck format " + std::to_string(d.plan.value("format", 0)) +
                    ", this stickslip reads " + std::to_string(kLammpsDeckFormat));
  d.scene = scene_from_json(d.plan.at("scene"));
  if (scene_override) {
    const Scene& s = *scene_override;
    if (s.particle_count() != d.plan.at("N").get<long>() || s.base_length != d.scene.base_length ||
        s.top_wall_height != d.scene.top_wall_height)
      throw contact::ParameterError("--scene", "N = " + std::to_string(s.particle_count()),
                                    "the deck's scene: N = " + std::to_string(d.plan.at("N").get<long>()) +
                                        " in the same box (base_length, top_wall_height)");
    d.scene = s;
  }
  return d;
}

DeckWall deck_wall(const json& plan) {
  DeckWall w;
  w.lo = plan.at("wall").at("lo").get<double>();
  w.amplitude = plan.at("wall").at("amplitude").get<double>();
  w.period = plan.at("wall").at("period").get<double>();
  w.stages = &plan.at("stages");
  return w;
}

int DeckWall::stage_of_step(long step) const {
  int k = 0;
  for (int s = 0; s < static_cast<int>(stages->size()); ++s)
    if (step >= (*stages)[s].at("first_step").get<long>()) k = s;
  return k;
}
double DeckWall::time_of_step(long step) const {
  const auto& st = (*stages)[stage_of_step(step)];
  return st.at("start_time").get<double>() +
         static_cast<double>(step - st.at("first_step").get<long>()) * st.at("dt").get<double>();
}
// z_w = lo + A(1 − cos ω(t − t_0)), LAMMPS's wiggle with its phase counted from the stage's fix.
double DeckWall::z(long step) const {
  const double t0 = (*stages)[stage_of_step(step)].at("wall_origin_time").get<double>();
  return lo + amplitude * (1.0 - std::cos(2.0 * std::numbers::pi * (time_of_step(step) - t0) / period));
}
double DeckWall::velocity(long step) const {
  const double t0 = (*stages)[stage_of_step(step)].at("wall_origin_time").get<double>();
  const double omega = 2.0 * std::numbers::pi / period;
  return amplitude * omega * std::sin(omega * (time_of_step(step) - t0));
}

// ---------------------------------------------------------------------------------------------
// Contacts

struct ContactTracker::Open {
  ActiveContact a;
  long i = 0, j = 0;     // atom ids; j = kBottomWall / kTopWall for a wall
  long last_step = 0;    // last frame in which it touched
  bool complete = true;  // its pre state was in the dump
  bool seen = false;     // touches in the current frame
};

ContactTracker::ContactTracker(const Scene& scene, const DeckWall& wall, long atoms, ContactLog& log)
    : scene_(scene), wall_(wall), log_(log), slot_prev_(atoms + 1, -1), slot_cur_(atoms + 1, -1) {}
ContactTracker::~ContactTracker() = default;
long ContactTracker::open() const { return static_cast<long>(open_.size()); }

namespace {
// The touching pairs of a frame (id_i < id_j) and walls (id, kBottomWall / kTopWall), sorted: a
// grid of cells of side >= d over the atoms present (periodic in x, y), the bottom wall at zw.
std::vector<std::pair<long, long>> touching_in(const DumpFrame& f, const Scene& scene, double wall_lo, double zw) {
  const double d = scene.law.diameter, R = 0.5 * d, L = scene.base_length, H = scene.top_wall_height;
  std::vector<std::pair<long, long>> touching;
  const int nc = std::max(1, static_cast<int>(std::floor(L / d)));
  const double cell = L / nc;
  std::unordered_map<long, std::vector<int>> cells;
  auto key = [&](int cx, int cy, long cz) { return (cz * nc + cy) * nc + cx; };
  auto cx_of = [&](double x) {
    return std::clamp(static_cast<int>(std::floor((x - L * std::floor(x / L)) / cell)), 0, nc - 1);
  };
  const double zlo = wall_lo - 2.0;
  for (std::size_t r = 0; r < f.id.size(); ++r)
    cells[key(cx_of(f.x[r].x), cx_of(f.x[r].y), static_cast<long>(std::floor((f.x[r].z - zlo) / cell)))].push_back(
        static_cast<int>(r));
  for (std::size_t r = 0; r < f.id.size(); ++r) {
    const int cx = cx_of(f.x[r].x), cy = cx_of(f.x[r].y);
    const long cz = static_cast<long>(std::floor((f.x[r].z - zlo) / cell));
    for (int ox = -1; ox <= 1; ++ox)
      for (int oy = -1; oy <= 1; ++oy)
        for (long oz = -1; oz <= 1; ++oz) {
          const auto it = cells.find(key((cx + ox + nc) % nc, (cy + oy + nc) % nc, cz + oz));
          if (it == cells.end()) continue;
          for (int q : it->second) {
            if (f.id[q] <= f.id[r]) continue;
            Vec3 dx = f.x[q] - f.x[r];
            dx.x -= L * std::round(dx.x / L);
            dx.y -= L * std::round(dx.y / L);
            if (norm2(dx) < d * d) touching.emplace_back(f.id[r], f.id[q]);
          }
        }
    if (f.x[r].z - zw < R) touching.emplace_back(f.id[r], kBottomWall);
    if (H - f.x[r].z < R) touching.emplace_back(f.id[r], kTopWall);
  }
  std::sort(touching.begin(), touching.end());
  touching.erase(std::unique(touching.begin(), touching.end()), touching.end());
  return touching;
}

// The body state of contact (i, j) in frame fr (slot: id → row, −1 absent), v_i relative to a wall
// moving at wall_v; false if an atom is not in the frame.
bool body_state(const DumpFrame& fr, const std::vector<int>& slot, long i, long j, double wall_v,
                collision::BodyState& s) {
  const int a = slot[i], b = j >= 0 ? slot[j] : 0;
  if (a < 0 || b < 0) return false;
  const Vec3 wall{0, 0, wall_v};
  s = {fr.v[a] - (j < 0 ? wall : Vec3{}), j >= 0 ? fr.v[b] : Vec3{}, fr.omega[a], j >= 0 ? fr.omega[b] : Vec3{}};
  return true;
}

// The contact normal from i to j (or to the wall) in frame f, periodic in x and y with period L.
Vec3 normal_of(const DumpFrame& f, const std::vector<int>& slot, long i, long j, double L) {
  if (j == kBottomWall) return Vec3{0, 0, -1};
  if (j == kTopWall) return Vec3{0, 0, 1};
  Vec3 dx = f.x[slot[j]] - f.x[slot[i]];
  dx.x -= L * std::round(dx.x / L);
  dx.y -= L * std::round(dx.y / L);
  return dx / norm(dx);
}

// v_s = v_ij − v_n n̂ + R(ω_i + ω_j) × n̂ (a wall: R ω_i × n̂).
Vec3 slip_of(const collision::BodyState& s, const Vec3& n, bool pair, double R) {
  const Vec3 v = s.v_i - s.v_j;
  return v - dot(v, n) * n + cross(R * s.omega_i + (pair ? R : 0.0) * s.omega_j, n);
}
}  // namespace

// A step of a contact in progress: the step's force on i from the change of its velocity,
// F = m(Δv/dt + g ẑ) (wall: the wall's own change of velocity is no force on i); sliding where
// |F_t| reaches μ F_n.
void ContactTracker::continue_contact(Open& c, const DumpFrame& f, double dt, double vw) {
  const long i = c.i, j = c.j;
  c.seen = true;
  c.last_step = f.step;
  collision::BodyState now, before;
  if (!(c.complete && body_state(f, slot_cur_, i, j, 0.0, now) && body_state(prev_, slot_prev_, i, j, 0.0, before)))
    return;
  const Vec3 n = normal_of(f, slot_cur_, i, j, scene_.base_length);
  const Vec3 F = scene_.law.mass * ((now.v_i - before.v_i) / dt + Vec3{0, 0, scene_.gravity});
  const double Fn = -dot(F, n);
  const double Ft = norm(F - dot(F, n) * n);
  const bool sliding = Fn > 0 && Ft >= scene_.law.mu * Fn * (1.0 - 1e-3);
  collision::BodyState rel;
  body_state(f, slot_cur_, i, j, j < 0 ? vw : 0.0, rel);
  const double R = 0.5 * scene_.law.diameter;
  log_contact_step(c.a, dt, sliding, Fn, [&] { return slip_of(rel, c.a.rec.normal, j >= 0, R); });
}

// A contact that touches first in frame f (at t), its pre state from the previous frame.
ContactTracker::Open ContactTracker::begin(long i, long j, const DumpFrame& f, double t, double dt) const {
  Open c;
  c.i = i;
  c.j = j;
  c.last_step = f.step;
  c.seen = true;
  collision::BodyState pre;
  c.complete = body_state(prev_, slot_prev_, i, j, j < 0 ? wall_.velocity(prev_.step) : 0.0, pre);
  const Vec3 n = normal_of(f, slot_cur_, i, j, scene_.base_length);
  c.a = begin_contact(static_cast<int>(i - 1), j >= 0 ? static_cast<int>(j - 1) : static_cast<int>(j), n, pre,
                      slip_of(pre, n, j >= 0, 0.5 * scene_.law.diameter), t - 0.5 * dt);
  return c;
}

// Binary, as the soft DEM: a contact opened now shares a particle with another touching now.
void ContactTracker::mark_overlapping(const std::vector<std::size_t>& opened) {
  for (std::size_t k : opened)
    for (std::size_t o = 0; o < open_.size(); ++o) {
      if (o == k || !open_[o].seen) continue;
      const Open &a = open_[k], &b = open_[o];
      const bool shares = b.i == a.i || b.i == a.j || (b.j >= 0 && (b.j == a.i || b.j == a.j));
      if (shares) open_[k].a.rec.binary = open_[o].a.rec.binary = false;
    }
}

// Ended: not touching in frame f; post = this frame. Recorded in the log, or counted without states.
void ContactTracker::close_ended(const DumpFrame& f, double dt, double vw) {
  std::vector<Open> still;
  for (auto& c : open_) {
    if (c.seen) {
      still.push_back(std::move(c));
      continue;
    }
    collision::BodyState post;
    const bool have_post = body_state(f, slot_cur_, c.i, c.j, c.j < 0 ? vw : 0.0, post);
    if (!c.complete || !have_post) {
      ++without_states_;
      continue;
    }
    c.a.rec.post = post;
    c.a.rec.t_end = wall_.time_of_step(c.last_step) + 0.5 * dt;
    if (log_.count_ended()) {
      finish_contact(c.a, scene_);
      log_.keep(c.a.rec);
    }
  }
  open_ = std::move(still);
}

void ContactTracker::add(const DumpFrame& f) {
  if (have_prev_ && f.step != prev_.step + 1)
    throw DumpError(fmt::format("contact dump: timestep {} follows {} (line {}): the contact window needs every step",
                                f.step, prev_.step, f.line));
  for (std::size_t r = 0; r < f.id.size(); ++r) slot_cur_[f.id[r]] = static_cast<int>(r);
  const double zw = wall_.z(f.step), vw = wall_.velocity(f.step);
  const double dt = (*wall_.stages)[wall_.stage_of_step(f.step)].at("dt").get<double>();
  const double t = wall_.time_of_step(f.step);

  // Continue, open and close.
  for (auto& c : open_) c.seen = false;
  std::map<std::pair<long, long>, std::size_t> index;
  for (std::size_t k = 0; k < open_.size(); ++k) index[{open_[k].i, open_[k].j}] = k;
  std::vector<std::size_t> opened;
  for (const auto& [i, j] : touching_in(f, scene_, wall_.lo, zw)) {
    const auto it = index.find({i, j});
    if (it != index.end()) {
      continue_contact(open_[it->second], f, dt, vw);
      continue;
    }
    if (!have_prev_) continue;  // touching at the window's first frame: not followed
    index[{i, j}] = open_.size();
    opened.push_back(open_.size());
    open_.push_back(begin(i, j, f, t, dt));
  }
  mark_overlapping(opened);
  close_ended(f, dt, vw);
  // This frame becomes the previous one.
  for (long id : prev_.id) slot_prev_[id] = -1;
  for (long id : f.id) slot_cur_[id] = -1;
  prev_ = f;
  for (std::size_t r = 0; r < prev_.id.size(); ++r) slot_prev_[prev_.id[r]] = static_cast<int>(r);
  have_prev_ = true;
}

// ---------------------------------------------------------------------------------------------
// The run

EngineDescription LammpsRun::engine() const {
  EngineDescription e;
  e.name = "lammps";
  e.integrator =
      "LAMMPS fix nve/sphere with pair gran/hooke/history and fix wall/gran hooke/history (velocity Verlet "
      "with rotation), read back from its dumps by stickslip analyze";
  std::string o;
  for (std::size_t i = 0; i < scene.stages.size(); ++i) {
    const Stage& st = scene.stages[i];
    o += fmt::format("{}{}: dt = t_c/{:.10g} = {:.10g} for {:.10g}{}", i ? "; " : "", st.name, st.steps_per_tc,
                     scene.dt(st), st.duration, st.sample ? " (sampled)" : "");
  }
  e.time_step_text = o;
  double steps_per_tc = scene.stages.back().steps_per_tc;
  for (const auto& st : scene.stages)
    if (st.sample) steps_per_tc = st.steps_per_tc;
  e.pair_map = verlet_at_scene_dt(scene, steps_per_tc, contact::ContactKind::pair);
  e.wall_map = verlet_at_scene_dt(scene, steps_per_tc, contact::ContactKind::wall);
  const long snaps = snapshots, frames = contact_frames, missing = contacts_without_states;
  const double window = contact_window;
  e.summarize = [snaps, frames, missing, window](json& j, double) {
    j["lammps_snapshots"] = snaps;
    j["lammps_contact_frames"] = frames;
    j["lammps_contact_window"] = window;
    j["lammps_contacts_without_states"] = missing;
  };
  return e;
}

LammpsRun analyse_lammps(const LammpsDeck& deck) {
  const json& plan = deck.plan;
  LammpsRun run;
  run.scene = deck.scene;
  const DeckWall wall = deck_wall(plan);
  const fs::path dir = deck.deck.parent_path();
  long planned = 0;
  for (const auto& st : plan.at("stages"))
    if (st.at("sample").get<bool>()) {
      const long e = st.at("sample_every").get<long>(), a = st.at("first_step").get<long>(),
                 b = a + st.at("steps").get<long>();
      planned += b / e - a / e;
    }
  run.sampler.init(run.scene, planned);
  run.log.capacity = run.scene.max_contact_records;
  const auto& stages = plan.at("stages");
  run.steps = stages.empty() ? 0 : stages.back().at("first_step").get<long>() + stages.back().at("steps").get<long>();
  run.time = plan.at("start_time").get<double>() + plan.at("end_time").get<double>();
  auto check_time = [&](const DumpReader& r, const DumpFrame& f) {
    const double t = wall.time_of_step(f.step);
    const double dt = stages[wall.stage_of_step(f.step)].at("dt").get<double>();
    if (std::abs(f.time - t) > 1e-3 * dt + 1e-9 * std::max(1.0, t))
      throw DumpError(r.path() + ":" + std::to_string(f.line) + ": time " + std::to_string(f.time) + " at step " +
                      std::to_string(f.step) + ", the deck's stage plan has " + std::to_string(t) +
                      " (a dump of another deck?)");
  };
  if (planned > 0) {
    DumpReader states(dir / plan.at("states_dump").get<std::string>(), plan, true);
    DumpFrame f;
    std::vector<Vec3> x(run.scene.particle_count()), v(x.size()), w(x.size());
    while (states.next(f)) {
      check_time(states, f);
      const auto& st = stages[wall.stage_of_step(f.step)];
      const long first = st.at("first_step").get<long>();
      // The bed samples after the stage's steps, not at its first instant.
      if (!st.at("sample").get<bool>() || f.step == first) continue;
      for (std::size_t r = 0; r < f.id.size(); ++r) {
        x[f.id[r] - 1] = f.x[r];
        v[f.id[r] - 1] = f.v[r];
        w[f.id[r] - 1] = f.omega[r];
      }
      if (run.sampler.samples() < planned) run.sampler.add(x, v, w, wall.z(f.step));
      ++run.snapshots;
    }
    if (run.snapshots != planned)
      throw DumpError(states.path() + ": " + std::to_string(run.snapshots) +
                      " snapshots in sampling stages, the deck plans " + std::to_string(planned) +
                      " (a truncated or unfinished run?)");
  }
  if (!plan.at("contact_dump").is_null()) {
    DumpReader contacts(dir / plan.at("contact_dump").get<std::string>(), plan, false);
    ContactTracker tracker(run.scene, wall, plan.at("N").get<long>(), run.log);
    DumpFrame f;
    const long first = plan.at("contact_window").at("first_step").get<long>();
    const long last = plan.at("contact_window").at("last_step").get<long>();
    while (contacts.next(f)) {
      check_time(contacts, f);
      if (f.step < first || f.step > last)
        throw DumpError(contacts.path() + ":" + std::to_string(f.line) + ": step " + std::to_string(f.step) +
                        " outside the deck's contact window [" + std::to_string(first) + ", " + std::to_string(last) +
                        "]");
      tracker.add(f);
      ++run.contact_frames;
    }
    if (run.contact_frames != last - first + 1)
      throw DumpError(contacts.path() + ": " + std::to_string(run.contact_frames) + " frames, the deck's window has " +
                      std::to_string(last - first + 1) + " (a truncated or unfinished run?)");
    run.contacts_without_states = tracker.without_states();
    run.contact_window = plan.at("contact_window").at("time").get<double>();
  }
  return run;
}

}  // namespace stickslip::bulk
