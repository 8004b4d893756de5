// The LAMMPS read-back (bulk/io/lammps.hpp): text dumps refused by file and line, and contacts of
// hand-made frames measured as the bed's own records.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "bulk/io/lammps.hpp"

namespace stickslip::bulk {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

Scene two_sphere_scene() {
  Scene s = default_scene();
  s.amplitude = 0.5;
  s.wall_motion = WallMotion::wiggle;
  return s;
}

json plan_of(const Scene& s, long n, double dt, long steps) {
  json p;
  p["N"] = n;
  p["box"] = {{0.0, s.base_length}, {0.0, s.base_length}, {s.wall_min() - 1.0, s.top_wall_height + 1.0}};
  p["wall"] = {{"lo", 0.0}, {"amplitude", s.amplitude}, {"period", 1.0 / s.frequency}};
  p["stages"] = json::array({{{"name", "sample"},
                              {"sample", true},
                              {"dt", dt},
                              {"first_step", 0},
                              {"steps", steps},
                              {"start_time", 0.0},
                              {"wall_origin_time", 0.0},
                              {"sample_every", 1}}});
  return p;
}

struct Atom {
  long id;
  Vec3 x, v, w;
};

std::string frame_text(const json& plan, long step, double time, const std::vector<Atom>& atoms,
                       const std::string& columns = "id x y z vx vy vz omegax omegay omegaz", bool units = true) {
  std::ostringstream o;
  o.precision(17);
  if (units) o << "ITEM: UNITS\nlj\n";
  o << "ITEM: TIME\n"
    << time << "\nITEM: TIMESTEP\n"
    << step << "\nITEM: NUMBER OF ATOMS\n"
    << atoms.size() << "\nITEM: BOX BOUNDS pp pp ff\n";
  for (const auto& b : plan["box"]) o << b[0].get<double>() << ' ' << b[1].get<double>() << '\n';
  o << "ITEM: ATOMS " << columns << '\n';
  for (const auto& a : atoms)
    o << a.id << ' ' << a.x.x << ' ' << a.x.y << ' ' << a.x.z << ' ' << a.v.x << ' ' << a.v.y << ' ' << a.v.z << ' '
      << a.w.x << ' ' << a.w.y << ' ' << a.w.z << '\n';
  return o.str();
}

fs::path write_dump(const std::string& name, const std::string& text) {
  fs::path p = fs::temp_directory_path() / ("stickslip_test_lammps_" + name + ".dump");
  std::ofstream(p) << text;
  return p;
}

// The error of reading the whole of `text` as a dump of `plan`.
std::string read_error(const std::string& name, const std::string& text, const json& plan, bool all_atoms) {
  const fs::path p = write_dump(name, text);
  try {
    DumpReader r(p, plan, all_atoms);
    DumpFrame f;
    while (r.next(f)) {
    }
  } catch (const DumpError& e) {
    return e.what();
  }
  return "";
}

const std::vector<Atom> kTwo = {{1, {5, 5, 50}, {1, 0, 0}, {}}, {2, {6.5, 5, 50}, {-1, 0, 0}, {}}};

TEST(LammpsDump, AWellFormedDumpIsReadFrameByFrame) {
  const Scene s = two_sphere_scene();
  const json plan = plan_of(s, 2, 1e-3, 2);
  const fs::path p = write_dump("good", frame_text(plan, 0, 0.0, kTwo) + frame_text(plan, 1, 1e-3, kTwo));
  DumpReader r(p, plan, true);
  DumpFrame f;
  ASSERT_TRUE(r.next(f));
  EXPECT_EQ(f.step, 0);
  ASSERT_TRUE(r.next(f));
  EXPECT_EQ(f.step, 1);
  EXPECT_DOUBLE_EQ(f.x[1].x, 6.5);
  EXPECT_DOUBLE_EQ(f.v[1].x, -1.0);
  EXPECT_FALSE(r.next(f));
}

TEST(LammpsDump, MalformedDumpsAreRefusedWithFileAndLine) {
  const Scene s = two_sphere_scene();
  const json plan = plan_of(s, 2, 1e-3, 2);
  const std::string good = frame_text(plan, 0, 0.0, kTwo);
  // A missing column, named; the line is the ATOMS header's (line 13 of the frame).
  std::string e = read_error("column", frame_text(plan, 0, 0.0, kTwo, "id x y z vx vy vz omegax omegay"), plan, true);
  EXPECT_NE(e.find("stickslip_test_lammps_column.dump:13:"), std::string::npos) << e;
  EXPECT_NE(e.find("column omegaz missing"), std::string::npos) << e;
  // Truncated: the second atom's line is gone.
  e = read_error("truncated", good.substr(0, good.rfind("2 6.5")), plan, true);
  EXPECT_NE(e.find("ends after 1 of 2 atoms"), std::string::npos) << e;
  // Atom count of a states dump against the deck's N.
  e = read_error("count", good, plan_of(s, 3, 1e-3, 2), true);
  EXPECT_NE(e.find(":8: 2 atoms: the deck has 3"), std::string::npos) << e;
  // Box.
  json other = plan;
  other["box"][0][1] = s.base_length + 1;
  e = read_error("box", good, other, true);
  EXPECT_NE(e.find(":10: box bounds"), std::string::npos) << e;
  // Units.
  std::string real = good;
  real.replace(real.find("\nlj\n"), 4, "\nreal\n");
  e = read_error("units", real, plan, true);
  EXPECT_NE(e.find(":2: units real"), std::string::npos) << e;
  // Time order.
  e = read_error(
      "order",
      frame_text(plan, 1, 1e-3, kTwo) + frame_text(plan, 0, 0.0, kTwo, "id x y z vx vy vz omegax omegay omegaz", false),
      plan, true);
  EXPECT_NE(e.find("timestep 0 after 1"), std::string::npos) << e;
  // An atom id outside 1..N.
  std::vector<Atom> bad = kTwo;
  bad[1].id = 7;
  e = read_error("id", frame_text(plan, 0, 0.0, bad), plan, true);
  EXPECT_NE(e.find(":15: atom id 7 outside 1..2"), std::string::npos) << e;
}

// An atom id twice in one snapshot (one sphere counted twice: K 1.1276 against 1.1104 when atom 8
// became a second 10), and an atom line with a value more than the header names, were read.
TEST(LammpsDump, ADuplicateAtomIdAndAnExtraValueAreRefused) {
  const Scene s = two_sphere_scene();
  const json plan = plan_of(s, 2, 1e-3, 2);
  std::vector<Atom> twice = kTwo;
  twice[1].id = 1;
  for (bool all : {true, false}) {  // states dump (every atom) and contacts dump (a subset)
    const std::string e = read_error("twice", frame_text(plan, 0, 0.0, twice), plan, all);
    EXPECT_NE(e.find(":15: atom id 1 twice"), std::string::npos) << e;
  }
  std::string extra = frame_text(plan, 0, 0.0, kTwo);
  extra.insert(extra.find('\n', extra.rfind("2 6.5")), " 0.5");
  const std::string e = read_error("extra", extra, plan, true);
  EXPECT_NE(e.find(":15: atom line with more values"), std::string::npos) << e;
}

// Frames of one collision of spheres 1 and 2 (normal +x): apart at step 0, touching at 1, apart
// at 2 with the post-collision state.
std::vector<DumpFrame> collision_frames(const Vec3& vi, const Vec3& vj, const Vec3& vi2, const Vec3& vj2,
                                        const Vec3& wi2, const Vec3& wj2, const std::vector<Atom>& extra = {}) {
  auto frame = [&](long step, std::vector<Atom> atoms) {
    DumpFrame f;
    f.step = step;
    for (auto a : extra) atoms.push_back(a);
    for (const auto& a : atoms) {
      f.id.push_back(a.id);
      f.x.push_back(a.x);
      f.v.push_back(a.v);
      f.omega.push_back(a.w);
    }
    return f;
  };
  return {frame(0, {{1, {5, 5, 50}, vi, {}}, {2, {6.05, 5, 50}, vj, {}}}),
          frame(1, {{1, {5, 5, 50}, vi, {}}, {2, {5.99, 5, 50}, vj, {}}}),
          frame(2, {{1, {4.9, 5, 50}, vi2, wi2}, {2, {6.2, 5, 50}, vj2, wj2}})};
}

ContactLog track(const std::vector<DumpFrame>& frames, const Scene& s, long atoms, long* missing = nullptr) {
  const json plan = plan_of(s, atoms, 1e-3, 2);
  ContactLog log;
  log.capacity = 10;
  ContactTracker t(s, deck_wall(plan), atoms, log);
  for (const auto& f : frames) t.add(f);
  if (missing) *missing = t.without_states();
  return log;
}

TEST(LammpsContacts, HeadOnCollisionGivesItsRestitution) {
  const Scene s = two_sphere_scene();
  // e_n = −v_n'/v_n: v_n = 2 before, −1.8 after.
  const auto log = track(collision_frames({1, 0, 0}, {-1, 0, 0}, {-0.9, 0, 0}, {0.9, 0, 0}, {}, {}), s, 2);
  ASSERT_EQ(log.records.size(), 1u);
  const ContactRecord& r = log.records[0];
  EXPECT_EQ(r.i, 0);
  EXPECT_EQ(r.j, 1);
  EXPECT_TRUE(r.binary);
  EXPECT_NEAR(r.normal.x, 1.0, 1e-12);
  EXPECT_NEAR(r.e_n, 0.9, 1e-12);
  EXPECT_NEAR(r.impact_angle_deg, 0.0, 1e-9);
}

TEST(LammpsContacts, ObliqueCollisionGivesItsRestitutionAndBeta) {
  const Scene s = two_sphere_scene();
  // Pre: v_ij = (2, 1, 0), no spin: v_n = 2, slip (0, 1, 0). A tangential impulse J_t on i (−J_t
  // on j) changes the slip by J_t (2/m + 2R²/I) = 7 J_t (I = m d²/10); β = 1/2 needs
  // Δv_s = −1.5 ŷ, J_t = −1.5/7 ŷ, Δω_i = Δω_j = (R/I) n̂ × J_t. e_n = 0.9.
  const double J = -1.5 / 7.0, dw = 5.0 * J;
  const auto log = track(
      collision_frames({1, 0.5, 0}, {-1, -0.5, 0}, {-0.9, 0.5 + J, 0}, {0.9, -0.5 - J, 0}, {0, 0, dw}, {0, 0, dw}), s,
      2);
  ASSERT_EQ(log.records.size(), 1u);
  const ContactRecord& r = log.records[0];
  EXPECT_NEAR(r.e_n, 0.9, 1e-12);
  EXPECT_NEAR(r.beta, 0.5, 1e-12);
  EXPECT_NEAR(r.impact_angle_deg, std::atan(0.5) * 180.0 / M_PI, 1e-9);
}

TEST(LammpsContacts, AThirdSphereTouchingMakesTheContactNotBinary) {
  const Scene s = two_sphere_scene();
  // Sphere 3 rests against sphere 1 (overlapping it) in every frame.
  const auto log = track(
      collision_frames({1, 0, 0}, {-1, 0, 0}, {-0.9, 0, 0}, {0.9, 0, 0}, {}, {}, {{3, {4.01, 5, 50}, {}, {}}}), s, 3);
  ASSERT_EQ(log.records.size(), 1u);  // the 1–3 contact was open at the first frame: not followed
  EXPECT_FALSE(log.records[0].binary);
}

TEST(LammpsContacts, AContactWhoseStateBeforeTouchIsNotDumpedIsCountedWithoutARecord) {
  const Scene s = two_sphere_scene();
  auto frames = collision_frames({1, 0, 0}, {-1, 0, 0}, {-0.9, 0, 0}, {0.9, 0, 0}, {}, {});
  frames[0].id.pop_back();  // sphere 2 was not near enough to be dumped before the touch
  frames[0].x.pop_back();
  frames[0].v.pop_back();
  frames[0].omega.pop_back();
  long missing = 0;
  const auto log = track(frames, s, 2, &missing);
  EXPECT_TRUE(log.records.empty());
  EXPECT_EQ(missing, 1);
}

TEST(LammpsContacts, FramesThatSkipAStepAreRefused) {
  const Scene s = two_sphere_scene();
  auto frames = collision_frames({1, 0, 0}, {-1, 0, 0}, {-0.9, 0, 0}, {0.9, 0, 0}, {}, {});
  frames[2].step = 3;
  EXPECT_THROW(track(frames, s, 2), DumpError);
}

}  // namespace
}  // namespace stickslip::bulk
