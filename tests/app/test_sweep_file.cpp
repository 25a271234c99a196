// Sweep files (app/sweep/sweep_file.h, variants.h): values from lists, grids and seeded draws,
// grid and zip combinations, the variant studies, and bad input located in the sweep file.
#include "sweep/axis_values.h"
#include "sweep/sweep_file.h"
#include "sweep/variants.h"

#include "study/study_loader.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace {

using namespace protoplan;
using namespace protoplan::app::sweep;
namespace fs = std::filesystem;

const std::string kShort = std::string(PROTOPLAN_TEST_DATA_DIR) + "/sweeps/peg_short.json";

fs::path tempDir() {
    static const fs::path d = [] {
        const fs::path p = fs::temp_directory_path() / ("protoplan_sweep_test_" + std::to_string(::getpid()));
        fs::remove_all(p);
        fs::create_directories(p);
        return p;
    }();
    return d;
}

// Writes a sweep over the short peg study; `axes` is the JSON text of the axes array.
std::string writeSweep(const std::string& name, const std::string& axes, const std::string& extra = "") {
    const std::string path = (tempDir() / (name + ".json")).string();
    std::ofstream(path) << "{\n  \"protoplan_sweep\": 1,\n  \"name\": \"" << name << "\",\n  \"study\": \"" << kShort << "\",\n"
                        << extra << "  \"axes\": " << axes << "\n}\n";
    return path;
}

std::optional<SweepFile> read(const std::string& path, std::string& errors) {
    sdk::Diagnostics d;
    auto f = readSweepFile(path, d);
    errors = d.format();
    return f;
}

void expectContains(const std::string& text, const std::string& part) {
    EXPECT_NE(text.find(part), std::string::npos) << "expected\n  " << part << "\nin\n" << text;
}

class SweepFiles : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        registry_ = new app::PluginRegistry;
        registry_->loadDirectories({PROTOPLAN_PLUGIN_DIR});
    }
    static void TearDownTestSuite() { delete registry_; }
    static app::PluginRegistry* registry_;
};
app::PluginRegistry* SweepFiles::registry_ = nullptr;

TEST_F(SweepFiles, GridEndsAreExactAndRandomDrawsRepeatWithTheirSeed) {
    std::string e;
    const auto f = read(writeSweep("values", R"([
    { "name": "scale", "pointer": "/scene/robots/0/mesh/scale", "grid": { "from": 0.99, "to": 1.0175, "steps": 8 } },
    { "pointer": "/scene/robots/0/start/position/0", "mode": "add",
      "random": { "distribution": "uniform", "low": -0.0005, "high": 0.0005, "count": 5, "seed": 4 } },
    { "pointer": "/scene/robots/0/start/position/1", "mode": "add",
      "random": { "distribution": "normal", "mean": 0, "stddev": 0.001, "count": 5, "seed": 4 } }])",
                                      "  \"combine\": \"grid\",\n"),
                           e);
    ASSERT_TRUE(f) << e;
    ASSERT_EQ(f->axes.size(), 3u);
    const auto& g = f->axes[0].values;
    ASSERT_EQ(g.size(), 8u);
    EXPECT_EQ(g.front().get<double>(), 0.99);
    EXPECT_EQ(g.back().get<double>(), 1.0175);
    EXPECT_NEAR(g[1].get<double>() - g[0].get<double>(), 0.0275 / 7, 1e-15);
    EXPECT_EQ(f->axes[1].name, "/scene/robots/0/start/position/0");  // the pointer when unnamed
    for (const auto& v : f->axes[1].values) {
        EXPECT_GE(v.get<double>(), -0.0005);
        EXPECT_LT(v.get<double>(), 0.0005);
    }
    // Another read, the same values to the bit; a draw from another distribution differs.
    const auto again = read(writeSweep("values_again", R"([
    { "pointer": "/scene/robots/0/start/position/0", "mode": "add",
      "random": { "distribution": "uniform", "low": -0.0005, "high": 0.0005, "count": 5, "seed": 4 } },
    { "pointer": "/scene/robots/0/start/position/2", "mode": "add",
      "random": { "distribution": "uniform", "low": -0.0005, "high": 0.0005, "count": 5, "seed": 5 } }])"),
                            e);
    ASSERT_TRUE(again) << e;
    EXPECT_EQ(again->axes[0].values, f->axes[1].values);
    EXPECT_NE(again->axes[1].values, f->axes[1].values);
    EXPECT_NE(f->axes[2].values, f->axes[1].values);
    EXPECT_EQ(variantCount(*f), 8u * 5u * 5u);
}

TEST_F(SweepFiles, GridVariesTheFirstAxisSlowestZipAndGroupsPairValues) {
    std::string e;
    const std::string axes = R"([
    { "name": "a", "pointer": "/seed", "values": [1, 2] },
    { "name": "b", "pointer": "/scene/robots/0/mesh/scale", "values": [0.99, 1.0, 1.01], "group": "g" },
    { "name": "c", "pointer": "/scene/robots/0/density", "values": [7000, 8000, 9000], "group": "g" }])";
    const auto grid = read(writeSweep("grouped", axes), e);
    ASSERT_TRUE(grid) << e;
    // a x (b zip c): 2 x 3.
    const auto combos = combinations(*grid);
    ASSERT_EQ(combos.size(), 6u);
    EXPECT_EQ(combos[0], (std::vector<std::size_t>{0, 0, 0}));
    EXPECT_EQ(combos[1], (std::vector<std::size_t>{0, 1, 1}));
    EXPECT_EQ(combos[3], (std::vector<std::size_t>{1, 0, 0}));
    EXPECT_EQ(combos[5], (std::vector<std::size_t>{1, 2, 2}));
    // Zipping all three needs three values each.
    const auto zip = read(writeSweep("zipped", axes, "  \"combine\": \"zip\",\n"), e);
    EXPECT_FALSE(zip);
    expectContains(e, "zipped.json:8:5: error: /axes/1: has 3 values, but axis 0 (\"a\"), zipped with it (\"combine\": \"zip\"), "
                      "has 2; zipped axes need as many values each");
}

TEST_F(SweepFiles, VariantStudiesAreTheSameBytesAndValidAwayFromTheBaseStudy) {
    std::string e;
    const auto f = read(writeSweep("variants", R"([
    { "name": "z", "pointer": ["/scene/robots/0/start/position/2", "/scene/robots/0/goal/position/2"], "mode": "add",
      "values": [0.0, 0.001] },
    { "name": "density", "pointer": "/scene/robots/0/density", "mode": "multiply", "values": [0.5] }])",
                                      "  \"set\": { \"/simulation/max_steps\": 77 },\n"),
                           e);
    ASSERT_TRUE(f) << e;
    const std::string out = (tempDir() / "variants_out").string();
    const auto a = buildVariants(*f, out), b = buildVariants(*f, out);
    ASSERT_EQ(a.size(), 2u);
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].studyText, b[i].studyText);
    EXPECT_EQ(a[1].id, "v0001");
    EXPECT_EQ(a[1].studyPath, out + "/v0001/study.json");
    const auto j = nlohmann::json::parse(a[1].studyText);
    EXPECT_EQ(j["scene"]["robots"][0]["start"]["position"][2], 0.001);
    EXPECT_EQ(j["scene"]["robots"][0]["goal"]["position"][2], 0.015 + 0.001);
    EXPECT_EQ(j["scene"]["robots"][0]["density"], 4000.0);
    EXPECT_EQ(j["simulation"]["max_steps"], 77);
    EXPECT_EQ(j["name"], "Peg lifted 15 mm (short study for the sweep tests) [variants: v0001]");
    EXPECT_EQ(describe(*f, a[1]), "z = 0.001, density = 0.5");
    // The base's key order is kept (the text reads like the study it came from).
    EXPECT_LT(a[1].studyText.find("\"protoplan\""), a[1].studyText.find("\"scene\""));
    // Checked where it will be written: its meshes resolve through base_dir.
    sdk::Diagnostics d;
    EXPECT_TRUE(validateVariants(*f, a, *registry_, d)) << d.format();
    const auto s = app::loadStudyText(a[0].studyPath, a[0].studyText, *registry_);
    EXPECT_TRUE(s.ok()) << s.diagnostics.format();
}

TEST_F(SweepFiles, APointerThatNamesNothingIsLocatedInTheSweepFile) {
    std::string e;
    EXPECT_FALSE(read(writeSweep("nothing", R"([
    { "pointer": "/scene/robots/3/mesh/scale", "values": [1] }])"),
                      e));
    expectContains(e, "nothing.json:6:18: error: /axes/0/pointer: \"/scene/robots/3/mesh/scale\" names nothing in " + kShort +
                          ": /scene/robots is an array of 1 entry (0); \"3\" is not one of its indices");
    EXPECT_FALSE(read(writeSweep("scalar", R"([{ "pointer": "/seed/x", "values": [1] }])"), e));
    expectContains(e, "/seed is an integer (1), not an object or array: \"x\" names nothing inside it");
    EXPECT_FALSE(read(writeSweep("key", R"([{ "pointer": "/scene/robotz/0", "values": [1] }])"), e));
    expectContains(e, "/scene has no key \"robotz\"; its keys: obstacles, robots");
}

TEST_F(SweepFiles, ValuesOfTheWrongTypeAreTheStudyValidatorsErrorsAtTheValue) {
    std::string e;
    const auto f = read(writeSweep("types", R"([
    { "name": "scale", "pointer": "/scene/robots/0/mesh/scale",
      "values": [1.0, "big", -1] }])"),
                        e);
    ASSERT_TRUE(f) << e;
    sdk::Diagnostics d;
    EXPECT_FALSE(validateVariants(*f, buildVariants(*f, (tempDir() / "types_out").string()), *registry_, d));
    const std::string text = d.format();
    expectContains(text, "types.json:7:23: error: /axes/0/values/1: scale = big: /scene/robots/0/mesh/scale: robot \"peg\" mesh: \"scale\" must be a number, got string \"big\" (variant v0001)");
    expectContains(text, "types.json:7:30: error: /axes/0/values/2: scale = -1: /scene/robots/0/mesh/scale: robot \"peg\" mesh: \"scale\" must be in [1e-06, 1e+06], got -1 (variant v0002)");
    expectContains(text, "(variant v0001)");
    EXPECT_EQ(text.find("/axes/0/values/0"), std::string::npos) << text;
    // add / multiply act on numbers only.
    EXPECT_FALSE(read(writeSweep("mode", R"([{ "pointer": "/name", "mode": "add", "values": [1] }])"), e));
    expectContains(e, "mode.json:5:60: error: /axes/0/values/0: \"mode\": \"add\" acts on numbers, but /name in the study is a string");
}

TEST_F(SweepFiles, AVariantThatFailsValidationNamesItsValueAndVariant) {
    std::string e;
    const auto f = read(writeSweep("collides", R"([
    { "name": "scale", "pointer": "/scene/robots/0/mesh/scale", "values": [1.0, 1.03] },
    { "name": "seed", "pointer": "/seed", "values": [1, 2] }])"),
                        e);
    ASSERT_TRUE(f) << e;
    sdk::Diagnostics d;
    EXPECT_FALSE(validateVariants(*f, buildVariants(*f, (tempDir() / "collides_out").string()), *registry_, d));
    // One error for both variants of the bad scale, at that value.
    EXPECT_EQ(d.errorCount(), 1) << d.format();
    expectContains(d.format(), "collides.json:6:81: error: /axes/0/values/1: scale = 1.03: /scene/robots/0/start: robot \"peg\" "
                               "starts in collision with \"hole_block\"");
    expectContains(d.format(), "(variants v0002, v0003)");
}

TEST_F(SweepFiles, StructureErrorsAreLocatedAndListTheValidChoices) {
    std::string e;
    EXPECT_FALSE(read(writeSweep("unknown", R"([{ "pointer": "/seed", "valuez": [1] }])"), e));
    expectContains(e, "unknown.json:5:34: error: /axes/0/valuez: unknown key \"valuez\" in sweep axis; valid keys: pointer, name, mode, "
                      "group, values, grid, random");
    EXPECT_FALSE(read(writeSweep("none", R"([{ "pointer": "/seed" }])"), e));
    expectContains(e, "/axes/0: the axis has no values: give one of \"values\" (a list), \"grid\"");
    EXPECT_FALSE(read(writeSweep("normal", R"([{ "pointer": "/seed", "random": { "distribution": "normal", "count": 2, "seed": 1 } }])"), e));
    expectContains(e, "/axes/0/random: normal draws need \"mean\" and \"stddev\"");
    EXPECT_FALSE(read(writeSweep("combine", "[]", "  \"combine\": \"product\",\n"), e));
    expectContains(e, "combine.json:5:14: error: /combine: ");
    EXPECT_FALSE(read(kShort, e));
    expectContains(e, "peg_short.json:1:1: error: this is a study, not a sweep file");
    EXPECT_FALSE(read((tempDir() / "absent.json").string(), e));
    expectContains(e, "absent.json: error: sweep file does not exist");
}

// A sweep file is read as a study is (sdk::JsonText): a key given twice, nesting beyond the
// study's 32 levels and a number beyond a double are errors at their place, never resolved
// silently (the last "name" winning) or thrown.
TEST_F(SweepFiles, DuplicateKeysDeepNestingAndHugeNumbersAreLocatedErrors) {
    std::string e;
    EXPECT_FALSE(read(writeSweep("twice", R"([{ "pointer": "/seed", "values": [1, 2] }])", "  \"name\": \"again\",\n"), e));
    expectContains(e, "twice.json:5:3: error: /name: duplicate key \"name\" (first at line 3, column 3); a key may appear only once in an object");
    EXPECT_FALSE(read(writeSweep("deep", "[{ \"pointer\": \"/seed\", \"values\": " + std::string(40, '[') + std::string(40, ']') + " }]"), e));
    expectContains(e, "deep.json:");
    expectContains(e, "arrays and objects nested deeper than 32 levels, the limit for a sweep file");
    EXPECT_FALSE(read(writeSweep("huge", R"([{ "pointer": "/seed", "values": [1e999] }])"), e));
    expectContains(e, "huge.json:5:");
}

TEST_F(SweepFiles, SharedSeedsAreWarnedAbout) {
    std::string e;
    const auto f = read(writeSweep("shared", R"([
    { "pointer": "/scene/robots/0/start/position/0", "mode": "add",
      "random": { "distribution": "uniform", "low": -0.001, "high": 0.001, "count": 3, "seed": 9 } },
    { "pointer": "/scene/robots/0/start/position/1", "mode": "add",
      "random": { "distribution": "uniform", "low": -0.001, "high": 0.001, "count": 3, "seed": 9 } }])",
                                      "  \"combine\": \"zip\",\n"),
                        e);
    ASSERT_TRUE(f) << e;
    expectContains(e, "warning: /axes/1/random/seed: axes 0 and 1 draw the same values (same distribution and seed)");
}

}  // namespace
