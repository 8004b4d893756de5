#pragma once
// LAMMPS as a further engine of the bed (bulk/README.md "LAMMPS"): `stickslip bed --export-lammps`
// writes the scene and the bed's state as a LAMMPS deck whose dumps hold what the analysis needs,
// and `stickslip analyze --lammps` reads the dumps back into the bed's own Sampler and ContactLog,
// so that LAMMPS runs get the outputs of bulk/io/output.hpp through the same code as the soft DEM
// and the event engine.
//
// The deck records its plan on one comment line `# stickslip-deck: {json}`: the scene, the stages
// as LAMMPS runs them (dt, first step, steps, start time, the time t_0 of the wiggle wall's phase),
// the box, the dumps and their sizes.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bulk/bed/bed.hpp"
#include "bulk/io/output.hpp"

namespace stickslip::bulk {

inline constexpr int kLammpsDeckFormat = 1;
inline constexpr const char* kLammpsDeckTag = "stickslip-deck:";
inline constexpr const char* kLammpsDeckFirstLine = "# LAMMPS input deck written by stickslip";

struct LammpsExportOptions {
  // Simulated time, from the start of the first sampling stage, over which every step is dumped
  // (the atoms within near_gap of a contact) so that contacts are followed from touch to
  // separation; 0: no contact dump.
  double contact_window = 0.01;
  double dump_limit_bytes = 4e9;  // the dumps' planned size may not exceed this (refused by name)
};

// The deck's plan (without the scene) for the bed's remaining stages; throws ParameterError
// naming --lammps-contact-window (or --lammps-dump-limit) when the dumps would exceed the limit.
nlohmann::json lammps_deck_plan(const Bed& bed, const LammpsExportOptions& options, const std::string& deck_name);

// The LAMMPS input deck of the bed's remaining stages (pair gran/hooke/history, fix wall/gran
// hooke/history with wiggle, fix nve/sphere) and its data file `path + ".data"` with the bed's
// current state; the dumps are written beside the deck, named `deck.states.dump` and
// `deck.contacts.dump`. Nothing is written when refused.
void export_lammps(const std::string& path, const Bed& bed, const RunInfo& info, const LammpsExportOptions& options);

// A dump or deck that cannot be read: the message names the file and line.
class DumpError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One snapshot of a LAMMPS text dump (dump custom with id x y z vx vy vz omegax omegay omegaz, in
// any column order; TIME and UNITS items as dump_modify time yes units yes write them).
struct DumpFrame {
  long step = 0;
  double time = 0.0;
  std::vector<long> id;
  std::vector<Vec3> x, v, omega;
  long line = 0;  // of the frame's first item
};

// Reads a text dump frame by frame, checking each against the deck: units lj, the box, at most
// (exactly, with `all_atoms`) N atoms with ids 1..N, the columns, whole frames, increasing steps.
class DumpReader {
 public:
  DumpReader(const std::filesystem::path& path, const nlohmann::json& plan, bool all_atoms);
  bool next(DumpFrame& frame);  // false at the end of the file; throws DumpError
  const std::string& path() const { return name_; }

 private:
  [[noreturn]] void fail(const std::string& what) const;
  bool getline(std::string& s);
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_{nullptr, &std::fclose};
  std::string name_;
  long line_ = 0;
  long atoms_ = 0;
  bool all_atoms_ = false;
  long last_step_ = -1;
  std::vector<double> box_;
};

struct LammpsDeck {
  std::filesystem::path deck;  // the input deck
  nlohmann::json plan;
  Scene scene;
};
// The deck at `path` (the deck file, or a directory holding exactly one stickslip deck), its plan
// and scene (`scene_override`, when given, must have the deck's particle count and box).
LammpsDeck read_lammps_deck(const std::string& path, const std::optional<Scene>& scene_override);

// The wiggle wall of the deck at LAMMPS time t: height and velocity.
struct DeckWall {
  double lo = 0.0, amplitude = 0.0, period = 1e30;
  const nlohmann::json* stages = nullptr;
  int stage_of_step(long step) const;
  double time_of_step(long step) const;
  double z(long step) const;
  double velocity(long step) const;
};
DeckWall deck_wall(const nlohmann::json& plan);

// What the dumps of a LAMMPS run make of the bed: its Sampler (every states snapshot of the
// sampling stages) and ContactLog (the contacts of the every-step window).
struct LammpsRun {
  Scene scene;
  Sampler sampler;
  ContactLog log;
  double time = 0.0;  // simulated time at the end (the exported bed's time + LAMMPS's)
  long steps = 0;     // LAMMPS steps
  long snapshots = 0, contact_frames = 0;
  long contacts_without_states = 0;  // began or ended where an atom was missing from the dump
  double contact_window = 0.0;
  EngineDescription engine() const;
  RunRecord record() const { return {scene, sampler, log, time, steps, engine()}; }
};

// Contacts of consecutive every-step frames (each holding the atoms near a contact) into `log`:
// overlap |r_ij| < d (periodic in x, y), bottom wall z − z_w < R, top wall H − z < R; the record
// of each contact through begin_contact / log_contact_step / finish_contact (the soft DEM's),
// pre = the last frame before touch, post = the first after separation, binary as the soft DEM.
class ContactTracker {
 public:
  ContactTracker(const Scene& scene, const DeckWall& wall, long atoms, ContactLog& log);
  ~ContactTracker();
  void add(const DumpFrame& frame);  // frames of consecutive steps; contacts open at the first are not followed
  long without_states() const { return without_states_; }
  long open() const;  // contacts in progress (not ended in the frames so far)

 private:
  struct Open;
  void continue_contact(Open& c, const DumpFrame& f, double dt, double vw);
  Open begin(long i, long j, const DumpFrame& f, double t, double dt) const;
  void mark_overlapping(const std::vector<std::size_t>& opened);
  void close_ended(const DumpFrame& f, double dt, double vw);
  const Scene& scene_;
  DeckWall wall_;
  ContactLog& log_;
  std::vector<int> slot_prev_, slot_cur_;  // id -> row in prev_ / the current frame, -1 absent
  DumpFrame prev_;
  bool have_prev_ = false;
  std::vector<Open> open_;
  long without_states_ = 0;
};

LammpsRun analyse_lammps(const LammpsDeck& deck);

}  // namespace stickslip::bulk
