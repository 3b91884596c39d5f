#include "sim/scene_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace tacksim {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;

const std::string kScenes = std::string(TACKSIM_SOURCE_DIR) + "/scenes";

// the message of the InputError that loading `yaml` (as if it sat in scenes/) throws.
std::string ErrorOf(const std::string& yaml, const std::vector<SceneOverride>& sets = {}) {
  try {
    LoadSceneFromString(yaml, "t.yaml", kScenes, sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SceneLoaderTest, LoadsTheDefaultSceneAndItsBoat) {
  const Scene s = LoadScene(kScenes + "/testbed.yaml");
  EXPECT_EQ(s.name, "testbed");
  EXPECT_EQ(s.wind.blowers.size(), 8u);
  EXPECT_EQ(s.obstacles.size(), 1u);
  EXPECT_NEAR(s.boat.hull.length_m, 0.465, 1e-15);
  EXPECT_NEAR(s.wind.blowers[0].direction_rad, -0.5 * kPi, 1e-15);  // degrees at the edge only
  EXPECT_NEAR(s.control.rudder.max_rad, 45.0 * kDegToRad, 1e-15);
}

TEST(SceneLoaderTest, ExtendsOverridesOnlyWhatDiffers) {
  const Scene base = LoadScene(kScenes + "/testbed.yaml");
  const Scene open = LoadScene(kScenes + "/open_water.yaml");
  EXPECT_EQ(open.name, "open_water");
  EXPECT_FALSE(open.pool.walls);
  EXPECT_TRUE(open.wind.blowers.empty());
  EXPECT_NEAR(open.wind.ambient_mps.y(), -3.0, 1e-15);
  EXPECT_EQ(open.control.pid.kp, base.control.pid.kp);
  EXPECT_EQ(open.boat.sail.area_m2, base.boat.sail.area_m2);
}

TEST(SceneLoaderTest, SetOverridesAnyScalarIncludingListElements) {
  const Scene s = LoadScene(kScenes + "/testbed.yaml",
                            {ParseOverride("wind.blowers[1].speed_mps=3.5"), ParseOverride("boat.inertia_scale=2"),
                             ParseOverride("control.latency_s=0.2"), ParseOverride("wind.gusts.enabled=false"),
                             ParseOverride("start.position_m[1]=1.5")});
  EXPECT_EQ(s.wind.blowers[1].speed_mps, 3.5);
  EXPECT_EQ(s.wind.blowers[0].speed_mps, 2.5);
  EXPECT_EQ(s.boat.inertia_scale, 2.0);
  EXPECT_EQ(s.control.latency_s, 0.2);
  EXPECT_FALSE(s.wind.gusts.enabled);
  EXPECT_EQ(s.start.position_m, Eigen::Vector2d(1.8, 1.5));
}

TEST(SceneLoaderTest, HashFollowsTheResolvedSceneNotTheText) {
  const Scene a = LoadScene(kScenes + "/testbed.yaml");
  const Scene b = LoadSceneFromString("extends: testbed.yaml\n", "same.yaml", kScenes);
  EXPECT_EQ(SceneSha256(a), SceneSha256(b));
  const Scene c = LoadScene(kScenes + "/testbed.yaml", {ParseOverride("goal.radius_m=0.3")});
  EXPECT_NE(SceneSha256(a), SceneSha256(c));
  EXPECT_EQ(SceneSha256(a).size(), 64u);
  // pinned: the shipped scenario 3 as every batch since 2026-12-18 has named it in summary.json;
  // a key added since with its default (physics.preset) leaves it so, and a fast preset differs.
  const Scene s3 = LoadScene(kScenes + "/scenario3_c2f.yaml");
  EXPECT_EQ(SceneSha256(s3), "b56a8076e3a77c9b02a90cc8bbf990f7e9823b10d245ff99e2540e020659ecf1");
  EXPECT_NE(SceneSha256(LoadScene(kScenes + "/scenario3_c2f.yaml", {ParseOverride("physics.preset=fast")})),
            SceneSha256(LoadScene(kScenes + "/scenario3_c2f.yaml", {ParseOverride("physics.rate_hz=120")})));
}

TEST(SceneLoaderTest, SyntaxErrorNamesFileLineAndColumn) {
  EXPECT_THAT(ErrorOf("pool:\n  width_m: [1, 2\n"), HasSubstr("t.yaml:3:1: syntax error"));
}

TEST(SceneKeysTest, EveryKeyIsListedWithItsTypeUnitDefaultAndRangeAndTheReferenceIsCurrent) {
  const std::vector<SceneKey> keys = SceneKeys();
  const auto find = [&](const std::string& k) {
    for (const SceneKey& s : keys)
      if (s.key == k) return s;
    return SceneKey{};
  };
  EXPECT_EQ(find("boat.sail.luff_deg").type, "angle");
  EXPECT_EQ(find("boat.sail.luff_deg").range, "in [0, 45)");
  EXPECT_EQ(find("control.rudder.rate_deg_s").unit, "°/s");
  EXPECT_EQ(find("control.rudder.rate_deg_s").default_value, "360");
  EXPECT_EQ(find("wind.blowers[i].speed_mps").unit, "m/s");
  EXPECT_EQ(find("capture.heading").range, "one of pose, course");
  EXPECT_EQ(find("boat.file").type, "string");
  // every number has a physical range, bounded on both sides, and says why (issue 15).
  for (const SceneKey& k : keys) {
    if (k.type != "number" && k.type != "angle" && k.type != "integer" && k.type.rfind("vector", 0) != 0 &&
        k.type != "list of numbers")
      continue;
    const std::string r = k.range.rfind("each ", 0) == 0 ? k.range.substr(5) : k.range;
    EXPECT_TRUE(r.rfind("in [", 0) == 0 || r.rfind("in (", 0) == 0) << k.key << ": " << k.range;
    EXPECT_FALSE(k.why.empty()) << k.key;
  }
  // every key listed loads through --set (a list element's through [0] of testbed's lists).
  for (const SceneKey& k : keys) {
    if (k.type == "list" || k.key == "boat.file" || k.key == "extends" || k.key.find("obstacles[i]") != std::string::npos)
      continue;
    std::string key = k.key;
    if (const size_t i = key.find("[i]"); i != std::string::npos) key.replace(i, 3, "[0]");
    std::string value = k.default_value;
    if (k.type.rfind("vector", 0) == 0 || k.type == "list of numbers") continue;  // set element-wise
    if (value == "\"\"") value = "x";
    if (k.type == "choice") value = k.range.substr(7, k.range.find(',') == std::string::npos ? std::string::npos : k.range.find(',') - 7);
    try {
      LoadScene(kScenes + "/testbed.yaml", {{key, value}});
    } catch (const InputError& e) {
      // a value can be out of a cross-field rule for testbed's other values; never an unknown key.
      EXPECT_EQ(std::string(e.what()).find("unknown key"), std::string::npos) << e.what();
    }
  }
  // docs/scene-reference.md is this table: regenerate it with tacksim keys --markdown.
  std::ifstream f(std::string(TACKSIM_SOURCE_DIR) + "/docs/scene-reference.md");
  std::stringstream text;
  text << f.rdbuf();
  EXPECT_EQ(text.str(), SceneReferenceMarkdown())
      << "docs/scene-reference.md is stale: build/cli/tacksim keys --markdown > docs/scene-reference.md";
}

TEST(SceneLoaderTest, UnknownKeyIsAnError) {
  // with the nearest key of that mapping, when one is near.
  EXPECT_EQ(ErrorOf("pool:\n  widht_m: 8\n"), "t.yaml:2:3: pool.widht_m: unknown key (did you mean width_m?)");
  EXPECT_EQ(ErrorOf("pool:\n  colour: blue\n"), "t.yaml:2:3: pool.colour: unknown key");
}

TEST(SceneLoaderTest, DuplicateKeyIsAnError) {
  EXPECT_EQ(ErrorOf("pool:\n  width_m: 8\n  width_m: 9\n"), "t.yaml:3:3: pool.width_m: duplicate key");
}

TEST(SceneLoaderTest, WrongTypeIsAnError) {
  EXPECT_EQ(ErrorOf("pool:\n  width_m: wide\n"), "t.yaml:2:12: pool.width_m: must be a number");
  EXPECT_EQ(ErrorOf("pool:\n  walls: maybe\n"), "t.yaml:2:10: pool.walls: must be true or false");
  EXPECT_EQ(ErrorOf("start: {position_m: [1]}\n"), "t.yaml:1:21: start.position_m: must be a list of 2 numbers");
  EXPECT_EQ(ErrorOf("obstacles: 3\n"), "t.yaml:1:12: obstacles: must be a list");
}

TEST(SceneLoaderTest, NanAndOutOfRangeAreErrors) {
  EXPECT_EQ(ErrorOf("physics: {gravity_mps2: .nan}\n"), "t.yaml:1:25: physics.gravity_mps2: must be finite");
  EXPECT_EQ(ErrorOf("wind:\n  blowers:\n    - {speed_mps: 3}\n    - {speed_mps: -1}\n"),
            "t.yaml:4:19: wind.blowers[1].speed_mps: must be in (0, 30]");
  EXPECT_EQ(ErrorOf("boat: {hull: {columns_long: 2.5}}\n"), "t.yaml:1:29: boat.hull.columns_long: must be an integer (digits, no decimal point)");
  EXPECT_EQ(ErrorOf("obstacles: [{shape: cone}]\n"), "t.yaml:1:21: obstacles[0].shape: must be one of box, cylinder");
}

TEST(SceneLoaderTest, CrossFieldProblemsPointAtTheKey) {
  EXPECT_EQ(ErrorOf("control:\n  rate_hz: 7\n"),
            "t.yaml:2:12: control.rate_hz: must divide physics.rate_hz (240) a whole number of times");
  EXPECT_EQ(ErrorOf("goal: {position_m: [9, 5]}\n"), "t.yaml:1:20: goal.position_m: must lie inside the pool");
  EXPECT_THAT(ErrorOf("boat: {bulb_mass_kg: 50}\n"), HasSubstr("t.yaml:1:22: boat.bulb_mass_kg: the boat sinks"));
  EXPECT_THAT(ErrorOf("boat: {sail: {camber: 0.1, luff_deg: 0}}\n"), HasSubstr("boat.sail.camber: needs luff_deg > 0"));
}

TEST(SceneLoaderTest, TheFastPresetRunsAt120HzWhateverRateTheFilesSet) {
  // testbed.yaml sets physics.rate_hz: 240; the preset replaces it, in a file or from --set.
  EXPECT_EQ(LoadSceneFromString("extends: testbed.yaml\nphysics: {preset: fast}\n", "t.yaml", kScenes).physics.rate_hz,
            kFastPresetRateHz);
  const Scene fast = LoadScene(kScenes + "/testbed.yaml", {ParseOverride("physics.preset=fast")});
  EXPECT_EQ(fast.physics.rate_hz, 120.0);
  EXPECT_EQ(fast.physics.preset, "fast");
  EXPECT_EQ(LoadScene(kScenes + "/testbed.yaml", {ParseOverride("physics.preset=fast"), ParseOverride("physics.rate_hz=120")})
                .physics.rate_hz,
            120.0);
  // another rate from the command line beside it contradicts it, and a rate the preset cannot
  // serve is named at its own key.
  EXPECT_EQ(ErrorOf("physics: {rate_hz: 240}\n", {ParseOverride("physics.preset=fast"), ParseOverride("physics.rate_hz=480")}),
            "--set physics.rate_hz=480: physics.rate_hz: physics.preset fast runs at 120 Hz; set physics.preset=default "
            "to choose another rate");
  EXPECT_EQ(ErrorOf("physics: {preset: fast}\nsensors: {mocap: {rate_hz: 100}}\n"),
            "t.yaml:2:28: sensors.mocap.rate_hz: must divide physics.rate_hz (120) a whole number of times");
  EXPECT_EQ(ErrorOf("physics: {preset: quick}\n"), "t.yaml:1:19: physics.preset: must be one of default, fast");
  // the default keeps the file's rate.
  EXPECT_EQ(LoadScene(kScenes + "/testbed.yaml").physics.rate_hz, 240.0);
}

TEST(SceneLoaderTest, ErrorsInsideAnExtendedFileOrBoatFileNameThatFile) {
  const fs::path dir = fs::temp_directory_path() / "tacksim_scene_test";
  fs::create_directories(dir);
  std::ofstream(dir / "base.yaml") << "pool:\n  width_m: -3\n";
  std::ofstream(dir / "boat.yaml") << "name: x\nsail: {area_m2: 0}\n";
  SetSceneSearchPath({dir.string()});  // t.yaml stands in scenes/: these files lie outside its folder
  EXPECT_THAT(ErrorOf("extends: " + (dir / "base.yaml").string() + "\n"),
              HasSubstr("base.yaml:2:12: pool.width_m: must be in [1, 1000]"));
  EXPECT_THAT(ErrorOf("boat: {file: " + (dir / "boat.yaml").string() + "}\n"),
              HasSubstr("boat.yaml:2:17: boat.sail.area_m2: must be in (0, 10]"));
  EXPECT_THAT(ErrorOf("boat: {file: nope.yaml}\n"), HasSubstr("t.yaml:1:14: boat.file: cannot read file"));
  std::ofstream(dir / "loop.yaml") << "extends: loop.yaml\n";
  EXPECT_THAT(ErrorOf("extends: " + (dir / "loop.yaml").string() + "\n"), HasSubstr("extends: cycle"));
  SetSceneSearchPath({});
  fs::remove_all(dir);
}

TEST(SceneLoaderTest, ReferencesStayInTheScenesFolderTreeUnlessTheSearchPathAllowsAnother) {
  const fs::path dir = fs::temp_directory_path() / "tacksim_scene_confined";
  fs::remove_all(dir);
  fs::create_directories(dir / "mine/boats");
  fs::create_directories(dir / "other");
  std::ofstream(dir / "other/base.yaml") << "name: other\n";
  std::ofstream(dir / "mine/boats/b.yaml") << "name: b\n";
  fs::create_symlink(dir / "other/base.yaml", dir / "mine/link.yaml");
  const auto error = [&](const std::string& yaml) {
    std::ofstream(dir / "mine/s.yaml") << yaml;
    try {
      LoadScene((dir / "mine/s.yaml").string());
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error("boat: {file: boats/b.yaml}\n"), "");  // below the scene's folder: fine
  for (const char* out : {"extends: ../other/base.yaml\n", "extends: link.yaml\n", "extends: /etc/passwd\n",
                          "boat: {file: ../../../../../../etc/shadow}\n"}) {
    const std::string e = error(out);
    EXPECT_THAT(e, HasSubstr("lies outside the scene's folder")) << out;
    EXPECT_THAT(e, HasSubstr("--search-path")) << out;
    EXPECT_THAT(e, Not(HasSubstr("root:"))) << out;  // nothing of the file named is echoed
  }
  SetSceneSearchPath({(dir / "other").string()});
  EXPECT_EQ(error("extends: ../other/base.yaml\n"), "");
  EXPECT_EQ(error("extends: link.yaml\n"), "");
  EXPECT_THAT(error("extends: /etc/passwd\n"), HasSubstr("lies outside"));
  SetSceneSearchPath({});
  // not a regular file, or too big: refused before a byte is read (these hung or ran out of memory).
  SetSceneSearchPath({"/dev"});
  EXPECT_THAT(error("extends: /dev/zero\n"), HasSubstr("is not a regular file"));
  SetSceneSearchPath({});
  std::ofstream(dir / "mine/big.yaml") << "name: big\n" << std::string(2 << 20, '#') << "\n";
  EXPECT_THAT(error("extends: big.yaml\n"), HasSubstr("bytes; the limit is 1048576"));
  fs::remove_all(dir);
}

TEST(SceneLoaderTest, BadSetKeyOrValueNamesTheFlag) {
  const auto err = [](const std::string& set) {
    try {
      LoadScene(kScenes + "/testbed.yaml", {ParseOverride(set)});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(err("boat.inertia_scal=2"),
            "--set boat.inertia_scal=2: boat.inertia_scal: unknown key (did you mean inertia_scale?)");
  EXPECT_EQ(err("boat.inertia_scale=-2"), "--set boat.inertia_scale=-2: boat.inertia_scale: must be in [0.01, 100]");
  EXPECT_EQ(err("boat.inertia_scale=big"), "--set boat.inertia_scale=big: boat.inertia_scale: must be a number");
  EXPECT_EQ(err("wind.blowers[9].speed_mps=1"),
            "--set wind.blowers[9].speed_mps=1: wind.blowers[9]: no such element (the list has 8)");
  EXPECT_EQ(err("control.rate_hz=7"),
            "--set control.rate_hz=7: control.rate_hz: must divide physics.rate_hz (240) a whole number of times");
  EXPECT_EQ(err("start.position_m[2]=1"), "--set start.position_m[2]=1: start.position_m[2]: no such element (the vector has 2)");
  EXPECT_EQ(err("start.position_m=1"), "--set start.position_m=1: start.position_m: must be a list of 2 numbers");
  EXPECT_THROW(ParseOverride("no_equals_sign"), InputError);
}

// the scene or the error message of `f()`.
template <class F>
std::string JsonOrError(F f) {
  try {
    return SceneToJson(f());
  } catch (const InputError& e) {
    return std::string("error: ") + e.what();
  }
}

TEST(SceneSourceTest, OverridesAppliedAgainAndAgainGiveWhatLoadingWithThemGives) {
  const std::string path = kScenes + "/testbed.yaml";
  const SceneSource source(path);
  const std::vector<std::vector<std::string>> sets = {
      {},
      {"wind.blowers[*].speed_mps=3.0"},
      {"goal.radius_m=0.3", "physics.preset=fast"},
      {"obstacles[0].center_m[0]=3.5", "wind.blowers[2].diameter_m=0.2"},
      {"goal.radius_m=abc"},
      {"physics.preset=fast", "physics.rate_hz=240"},
      {"physics.rate_hz=480"},
      {"physics.preset=fast"},  // taken: the rate of the set before is not this set's
      {"wind.blowers[9].speed_mps=3"},
      {"pool.width_m[*]=1"},
      {"wind.blowers[*].speed_mps=3.0"},  // again: nothing carried over from the sets before
  };
  for (const auto& texts : sets) {
    const auto o = ParseOverrides(texts);
    EXPECT_EQ(JsonOrError([&] { return source.With(o); }), JsonOrError([&] { return LoadScene(path, o); }))
        << (texts.empty() ? "(none)" : texts[0]);
  }
  EXPECT_EQ(source.With(ParseOverrides({"wind.blowers[*].speed_mps=3.0"})).wind.blowers[7].speed_mps, 3.0);
  EXPECT_EQ(source.With({}).wind.blowers[7].speed_mps, LoadScene(path).wind.blowers[7].speed_mps);
}

TEST(SceneSourceTest, AValueIsReadAsYamlReadsItWhetherOrNotItsParserIsSkipped) {
  // plain words and numbers skip YAML's parser: each must come out as the parser makes it.
  const SceneSource source(kScenes + "/testbed.yaml");
  for (const std::string v : {"3.0", "-1e-3", ".5", "+2", "7", "true", "box", "a_b-c.d", "null", "Null", "~", "-",
                              "---", "...", "-.inf", ".inf", "1:2", "'3'", "\"x\"", "[1]", "3 # c", "0x10", "", "e5",
                              "1e5e5", "-x"}) {
    YAML::Node parsed;
    bool scalar = false;
    try {
      parsed = YAML::Load(v);
      scalar = parsed.IsScalar();
    } catch (const YAML::Exception&) {
      parsed = YAML::Node(v);
      scalar = true;
    }
    std::string name;
    try {
      name = source.With({SceneOverride{"name", v}}).name;
    } catch (const InputError& e) {
      name = std::string("error: ") + e.what();
    }
    if (!scalar)
      EXPECT_THAT(name, HasSubstr("takes a scalar value")) << "'" << v << "'";
    else if (parsed.Tag() == "!")
      EXPECT_TRUE(name == parsed.Scalar() || name.rfind("error: ", 0) == 0) << "'" << v << "'";
    else
      EXPECT_EQ(name, parsed.Scalar()) << "'" << v << "'";
  }
}

TEST(SceneSourceTest, StarsCountTheListTheyNameAndRefuseWhatIsNoList) {
  const SceneSource source(kScenes + "/testbed.yaml");
  const Scene s = source.With(ParseOverrides({"wind.blowers[*].diameter_m=0.2", "obstacles[*].yaw_deg=10"}));
  for (const BlowerParams& b : s.wind.blowers) EXPECT_EQ(b.diameter_m, 0.2);
  EXPECT_NEAR(s.obstacles[0].yaw_rad, 10.0 * kDegToRad, 1e-15);
  const auto error = [&](const std::string& text) {
    try {
      source.With(ParseOverrides({text}));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_THAT(error("pool.width_m[*]=1"), HasSubstr("pool.width_m is not a list of the scene"));
  EXPECT_THAT(error("wind[*].x=1"), HasSubstr("wind is not a list"));
  EXPECT_THAT(error("nothing[*].x=1"), HasSubstr("nothing is not a list"));
  // a section without the list, and a list of that name elsewhere: not found there.
  EXPECT_THAT(error("wind.obstacles[*].yaw_deg=1"), HasSubstr("wind.obstacles is not a list of the scene"));
  EXPECT_THAT(error("wind.blowers[x][*].speed_mps=1"), HasSubstr("malformed index"));
  const SceneSource open(kScenes + "/scenario1_open.yaml");
  try {
    open.With(ParseOverrides({"obstacles[*].radius_m=1"}));
    ADD_FAILURE() << "an empty list took [*]";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("obstacles is empty"));
  }
}

TEST(SceneLoaderTest, MissingFileIsAnInputError) {
  EXPECT_THROW(LoadScene("/nonexistent/scene.yaml"), InputError);
}

// one document per file, found from the document markers: yaml-cpp 0.7's LoadAll loops for ever
// on a lone "," (found by the scene fuzzer; fuzz/corpus/scene/yaml_cpp_loadall_loop.yaml).
TEST(SceneLoaderTest, OneDocumentPerFileIsFoundFromItsMarkersWithoutLoopingOnMalformedInput) {
  EXPECT_EQ(ErrorOf(",\n"), "t.yaml:1:1: a scene must be a mapping");
  EXPECT_EQ(ErrorOf("name: a\n---\nname: b\n"), "t.yaml:2:1: a second YAML document: a file holds one");
  EXPECT_EQ(ErrorOf("name: a\n...\nname: b\n"), "t.yaml:3:1: a second YAML document: a file holds one");
  EXPECT_EQ(ErrorOf("# a comment\n---\nname: a\n"), "(no error)");
  EXPECT_EQ(ErrorOf("--- {name: a}\n"), "(no error)");
  EXPECT_EQ(ErrorOf("%YAML 1.2\n---\nname: a\n...\n"), "(no error)");
  EXPECT_EQ(ErrorOf("name: '---'\n"), "(no error)");  // a marker only at the start of a line
}

}  // namespace
}  // namespace tacksim
