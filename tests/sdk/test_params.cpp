#include "protoplan/params.h"

#include <gtest/gtest.h>

namespace {

using namespace protoplan::sdk;
using nlohmann::json;

std::vector<ParamSpec> specs() {
    return {param("max_iterations", ParamType::Int, "cap").withDefault(30).range(1, 1000),
            param("tolerance", ParamType::Double, "tol").withDefault(1e-9).above(0).inUnit("m"),
            param("mode", ParamType::Enum, "how").withDefault("fast").oneOf({"fast", "exact"}),
            param("robot", ParamType::RobotName, "which robot"),
            param("offset", ParamType::Vec3, "where").optional()};
}

std::string firstError(const json& given, const NameContext* names = nullptr) {
    Diagnostics d;
    resolveParams(specs(), given, "/components/solver", {"name"}, names, "solver \"gs\"", d);
    return d.items().empty() ? std::string() : d.items().front().pointer + " | " + d.items().front().message;
}

TEST(Params, DefaultsAreFilledAndReservedKeysDropped) {
    Diagnostics d;
    const NameContext names{{"peg"}, {"peg", "block"}};
    const ParamValues v = resolveParams(specs(), json{{"name", "gs"}, {"robot", "peg"}}, "", {"name"}, &names, "s", d);
    EXPECT_FALSE(d.hasErrors()) << d.format();
    EXPECT_EQ(v.getInt("max_iterations"), 30);
    EXPECT_EQ(v.getString("mode"), "fast");
    EXPECT_FALSE(v.has("offset"));
    EXPECT_FALSE(v.has("name"));
    EXPECT_THROW(v.getDouble("nonexistent"), std::logic_error);
}

TEST(Params, UnknownKeyListsTheValidOnes) {
    EXPECT_EQ(firstError(json{{"robot", "peg"}, {"max_iteration", 3}}),
              "/components/solver/max_iteration | unknown key \"max_iteration\" in solver \"gs\"; valid keys: "
              "name, max_iterations, tolerance, mode, robot, offset");
}

TEST(Params, WrongTypeNamesTheExpectedType) {
    EXPECT_EQ(firstError(json{{"robot", "peg"}, {"max_iterations", "thirty"}}),
              "/components/solver/max_iterations | solver \"gs\": \"max_iterations\" must be an integer, got string \"thirty\"");
    EXPECT_NE(firstError(json{{"robot", "peg"}, {"max_iterations", 2.5}}).find("must be an integer"), std::string::npos);
    EXPECT_EQ(firstError(json{{"robot", "peg"}, {"max_iterations", 3.0}}), "");  // integral number is an integer
}

TEST(Params, OutOfRangeStatesTheRangeAndUnit) {
    EXPECT_EQ(firstError(json{{"robot", "peg"}, {"max_iterations", 0}}),
              "/components/solver/max_iterations | solver \"gs\": \"max_iterations\" must be in [1, 1000], got 0");
    EXPECT_EQ(firstError(json{{"robot", "peg"}, {"tolerance", 0}}),
              "/components/solver/tolerance | solver \"gs\": \"tolerance\" must be in (0, inf) m, got 0");
}

TEST(Params, EnumListsItsValues) {
    EXPECT_EQ(firstError(json{{"robot", "peg"}, {"mode", "slow"}}),
              "/components/solver/mode | solver \"gs\": \"mode\" has no value \"slow\"; valid values: fast, exact");
}

TEST(Params, RequiredAndNames) {
    EXPECT_NE(firstError(json::object()).find("missing required key \"robot\""), std::string::npos);
    const NameContext names{{"peg", "bolt"}, {}};
    EXPECT_EQ(firstError(json{{"robot", "washer"}}, &names),
              "/components/solver/robot | solver \"gs\": \"robot\": no robot named \"washer\"; robots in this "
              "study: peg, bolt");
}

TEST(Params, NotAnObject) {
    EXPECT_EQ(firstError(json::array()), "/components/solver | solver \"gs\" parameters must be an object, got array []");
}

TEST(Params, PointerEscaping) {
    EXPECT_EQ(childPointer("/a", "b/c~d"), "/a/b~1c~0d");
    EXPECT_EQ(childPointer("", std::size_t(3)), "/3");
}

TEST(Params, DescribeListsEveryDeclaration) {
    const json d = describeParams(specs());
    ASSERT_EQ(d.size(), 5u);
    EXPECT_EQ(d[0]["default"], 30);
    EXPECT_EQ(d[1]["exclusive_minimum"], 0.0);
    EXPECT_EQ(d[3]["required"], true);
    EXPECT_EQ(d[4]["required"], false);
    EXPECT_FALSE(d[4].contains("default"));
}

TEST(Diagnostics, FormatsFileLineColumnPointer) {
    Diagnostic d{Severity::Error, "study.json", 14, 9, "/components/collision", "unknown collision backend \"fcll\"; available: fcl"};
    EXPECT_EQ(d.format(), "study.json:14:9: error: /components/collision: unknown collision backend \"fcll\"; available: fcl");
    d.line = 0;
    EXPECT_EQ(d.format(), "study.json: error: /components/collision: unknown collision backend \"fcll\"; available: fcl");
}

}  // namespace
