// Scene files are read as strictly as --set: a wrong type, a number beyond a double or a directory is
// a ParameterError naming the key the user wrote.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "bulk/scene/scene.hpp"

namespace {
using namespace stickslip;
using namespace stickslip::bulk;
using nlohmann::json;

template <class F>
std::string refused_name(F&& f) {
  try {
    f();
  } catch (const ParameterError& e) {
    return e.name();
  }
  return "(accepted)";
}

json scene_with(const std::string& key, const json& value) {
  json j = json::object();
  j[key] = value;
  return j;
}

// "blocks": 10.5 was truncated to 10, "seed": -5 wrapped to 18446744073709551611.
TEST(SceneTypes, NumbersMustHaveTheKeysType) {
  EXPECT_EQ(refused_name([] { scene_from_json(scene_with("blocks", 10.5)); }), "blocks");
  EXPECT_EQ(refused_name([] { scene_from_json(scene_with("seed", -5)); }), "seed");
  EXPECT_EQ(refused_name([] { scene_from_json(scene_with("seed", 2.5)); }), "seed");
  EXPECT_EQ(refused_name([] { scene_from_json(scene_with("max_contact_records", 1e30)); }), "max_contact_records");
  EXPECT_EQ(refused_name([] { scene_from_json(scene_with("amplitude", "big")); }), "amplitude");
  EXPECT_EQ(refused_name([] { scene_from_json(json{{"stages", json::array({{{"sample", 1}}})}}); }), "stages.0.sample");
  EXPECT_EQ(scene_from_json(scene_with("blocks", 12)).blocks, 12);
  EXPECT_EQ(scene_from_json(scene_with("seed", 7)).seed, 7u);
  EXPECT_DOUBLE_EQ(scene_from_json(scene_with("amplitude", 1)).amplitude, 1.0);  // an integer is a number
}

// A number beyond a double gave a raw "[json.exception.out_of_range.406]", then a refusal of the whole
// file ("scene"); it names its key now, and so does one that underflows (1e-400 was read as 0). A
// directory gave "basic_filebuf::underflow error".
TEST(SceneFiles, OverflowingNumberAndDirectoryAreRefusedAsTheScene) {
  const auto dir = std::filesystem::temp_directory_path() / "stickslip_test_scene_files";
  std::filesystem::create_directories(dir);
  const auto file = dir / "huge.json";
  std::ofstream(file) << R"({"amplitude": 1e400})";
  EXPECT_EQ(refused_name([&] { load_scene(file.string()); }), "amplitude");
  std::ofstream(file) << R"({"stages": [{"duration": 1}, {"duration": 1e-400}]})";
  EXPECT_EQ(refused_name([&] { load_scene(file.string()); }), "stages.1.duration");
  std::ofstream(file) << R"({"law": {"mu": 0e-400}, "amplitude": [1, 2})";  // a zero as written; malformed
  EXPECT_EQ(refused_name([&] { load_scene(file.string()); }), "scene");
  EXPECT_EQ(refused_name([&] { load_scene(dir.string()); }), "scene");
  json j = to_json(default_scene());
  EXPECT_EQ(refused_name([&] { apply_setting(j, "amplitude=1e400"); }), "amplitude");
  std::filesystem::remove_all(dir);
}

// Law errors carry the scene's law. prefix; tc_contact=foo reported "contact".
TEST(SceneNames, ErrorsNameTheKeyAsWritten) {
  EXPECT_EQ(refused_name([] { scene_from_json(json{{"tc_contact", "foo"}}); }), "tc_contact");
  EXPECT_EQ(refused_name([] { scene_from_json(json{{"law", {{"end_rule", "foo"}}}}); }), "law.end_rule");
  EXPECT_EQ(refused_name([] { validate(scene_from_json(json{{"law", {{"kappa", -1}}}})); }), "law.kappa");
  EXPECT_EQ(refused_name([] { validate(scene_from_json(json{{"law", {{"e_n", 2}}}})); }), "law.e_n");
}

// base_length = 3 was refused with an error naming skin: the base needs 3 neighbour columns of d + skin.
TEST(SceneNames, TooSmallABaseNamesTheBaseAndItsRealMinimum) {
  try {
    validate(scene_from_json(json{{"base_length", 3}, {"number_density", 0.5}}));
    FAIL() << "base_length = 3 with skin = 0.2 accepted";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.name(), "base_length");
    EXPECT_NE(std::string(e.what()).find("3 (d + skin)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("3.6"), std::string::npos) << e.what();
  }
  EXPECT_EQ(refused_name([] {
              validate(scene_from_json(json{{"base_length", 3.6}, {"number_density", 0.5}}));
            }),
            "(accepted)");
  EXPECT_EQ(refused_name([] { validate(scene_from_json(json{{"skin", 0}})); }), "skin");
}

}  // namespace

namespace {
// Defect: the event engine at μ = 1e4 failed with exit 1 ("angle series: the last node (89.99 deg)
// is sticking"); at μ = 1e300 it cannot be mapped at all and is now refused by name before anything
// runs. A verlet map beyond 1e4 steps per t_c took minutes to build in silence.
TEST(SceneNames, EventEngineRefusesAFrictionItsMapCannotReachGrazingWith) {
  EXPECT_EQ(refused_name([] {
              validate(scene_from_json(json{{"engine", "event"}, {"law", {{"mu", 1e4}}}}));
            }),
            "(accepted)");
  EXPECT_EQ(refused_name([] {
              validate(scene_from_json(json{{"engine", "event"}, {"law", {{"mu", 1e300}}}}));
            }),
            "law.mu");
  EXPECT_EQ(refused_name([] { validate(scene_from_json(json{{"law", {{"mu", 1e300}}}})); }), "(accepted)");  // soft
  EXPECT_EQ(
      refused_name([] {
        validate(scene_from_json(json{{"engine", "event"}, {"event_map", "verlet"}, {"event_map_steps_per_tc", 2e4}}));
      }),
      "event_map_steps_per_tc");
}
}  // namespace
