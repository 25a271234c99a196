#pragma once

/// @file
/// Conformance suite for robot builders (robot kinds, GoogleTest). Every robot-builder
/// provider, first- or third-party, instantiates it with a valid robot entry of its kind and
/// one malformed value:
///
///     #include "protoplan/testing/robot_builder_conformance.h"
///     PROTOPLAN_ROBOT_BUILDER_CONFORMANCE(MyKind, (protoplan::testing::RobotBuilderUnderTest{
///         "box", [] { return std::make_unique<BoxRobotBuilder>(); },
///         {{"name", "crate"}, {"box", {{"size", {0.1, 0.1, 0.1}}}}, {"goal", {{"position", {1, 0,
///         0}}}}}, "box", 42, "box"}));
///
/// What it checks is the robot kind's contract (protoplan/robot_builder.h), which the host's
/// compiler relies on when it appends what a builder returns to the model:
///  - a valid entry builds, with no error, through RobotBuilderProvider::build, whose own checks
///    (bodies and joints where the request says they land, robot bodies of this robot with
///    meshes, finite poses, a reference body of the robot) throw std::logic_error when the
///    builder breaks them; the request's indices are not zero, so that a builder that assumes
///    it is the first robot fails. On top of that: positive masses and positive-definite
///    inertias (the dynamics divide by them), a finite goal, and the name the request gives;
///  - an unknown key is an error at that key's place in the entry whose text names the key and
///    lists the valid ones — every parameter the provider documents (ProviderInfo::parameters)
///    among them — and build returns nothing;
///  - a malformed value is an error within the entry that says what was wrong, and build
///    returns nothing;
///  - build() of an entry that is not a JSON object is a logic error (the host never does it).
///
/// The builder imports through the test's RobotBuildServices: TestBuildServices answers every
/// mesh with one box and descriptions with the importers it is given (a URDF builder needs the
/// urdf importer).

#include "protoplan/importer.h"
#include "protoplan/mesh.h"
#include "protoplan/robot_builder.h"
#include "protoplan/testing/conformance_support.h"

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace protoplan::testing {

/// The host's build services for tests: a mesh entry (a file name or {file, ...}) is always
/// `mesh` (a 0.1 m box unless set), the same object for the same file; a missing "file" is an
/// error at the entry. Descriptions are imported by `importers`, asked in order. Problems are
/// written to the Diagnostics given at construction, where the request's are.
class TestBuildServices : public sdk::RobotBuildServices {
public:
    explicit TestBuildServices(sdk::Diagnostics& diag) : diag_(diag) {}

    /// Named importers for importDescription(), asked in this order.
    std::vector<std::pair<std::string, std::unique_ptr<sdk::Importer>>> importers;
    sdk::Mesh mesh = sdk::makeBox({0.1, 0.1, 0.1});
    /// Every file importMesh() was asked for, in order.
    std::vector<std::string> meshFiles;

    std::shared_ptr<const sdk::Mesh> importMesh(const nlohmann::json& entry,
                                                const std::string& pointer,
                                                const std::string& owner,
                                                std::string& file) override {
        file = entry.is_string() ? entry.get<std::string>()
               : entry.is_object() && entry.contains("file") && entry["file"].is_string()
                   ? entry["file"].get<std::string>()
                   : "";
        if (file.empty()) {
            diag_.error(pointer, owner + ": a mesh is a file name or {file, scale, up_axis}");
            return nullptr;
        }
        meshFiles.push_back(file);
        auto& m = meshes_[file];
        if (!m) m = std::make_shared<const sdk::Mesh>(mesh);
        return m;
    }

    sdk::ImportResult importDescription(const sdk::ImportRequest& request,
                                        const std::string& capability, std::string& importer,
                                        std::vector<std::string>& tried) override {
        (void)capability;
        for (const auto& [name, imp] : importers) {
            tried.push_back(name);
            if (!imp->canImport(request)) continue;
            sdk::ImportResult r = imp->import(request);
            if (r.status == sdk::ImportStatus::NotHandled) continue;
            importer = name;
            return r;
        }
        sdk::ImportResult none;
        std::error_code ec;
        none.status = std::filesystem::exists(request.file, ec) ? sdk::ImportStatus::NotHandled
                                                                : sdk::ImportStatus::NotFound;
        return none;
    }

    void reportImport(const sdk::Diagnostics& diagnostics, const std::string& pointer,
                      const std::string& owner, const std::string& file,
                      const std::string& importer, const std::string& what) override {
        for (sdk::Diagnostic d : diagnostics.items()) {
            if (d.file.empty()) {
                d.pointer = pointer;
                d.message = owner + ": " + d.message + " (file \"" + file + "\", importer " +
                            importer + ")";
            } else {
                d.message = owner + " " + what + " (importer " + importer + "): " + d.message;
            }
            diag_.add(std::move(d));
        }
    }

private:
    sdk::Diagnostics& diag_;
    std::map<std::string, std::shared_ptr<const sdk::Mesh>> meshes_;
};

/// One robot builder to test.
struct RobotBuilderUnderTest {
    std::string name;
    std::function<std::unique_ptr<sdk::RobotBuilderProvider>()> make;
    nlohmann::json entry;                 ///< a valid robot entry of its kind, with "name"
    std::string malformedKey;             ///< a key its entries may hold...
    nlohmann::json malformedValue;        ///< ...given this value, which the builder must refuse
    std::string malformedMessage;         ///< text its error must contain
    std::filesystem::path studyDir = {};  ///< files the entry names are relative to it
    /// Adds what the builder needs to the services (the importers of descriptions).
    std::function<void(TestBuildServices&)> prepare = {};
};

inline void PrintTo(const RobotBuilderUnderTest& b, std::ostream* os) {
    *os << b.name;
}

class RobotBuilderConformance : public ::testing::TestWithParam<RobotBuilderUnderTest> {
protected:
    // Where the request says the robot lands: not the first of anything.
    static constexpr int kRobot = 2, kFirstBody = 5, kFirstJoint = 3;
    static constexpr const char* kPointer = "/scene/robots/2";

    void SetUp() override {
        provider_ = GetParam().make();
        ASSERT_TRUE(provider_);
        ASSERT_TRUE(GetParam().entry.is_object());
        ASSERT_TRUE(GetParam().entry.contains("name"));
        ASSERT_TRUE(GetParam().entry.contains(GetParam().name))
            << "an entry of this kind holds the provider's name as a key: \"" << GetParam().name
            << "\"";
        names_.robots = {"first", "second", GetParam().entry["name"].get<std::string>()};
        names_.bodies = {"first", "second_link", "block", "table"};
        services_ = std::make_unique<TestBuildServices>(diag_);
        if (GetParam().prepare) GetParam().prepare(*services_);
    }

    /// build() of `entry` as the host calls it.
    std::optional<sdk::RobotBuild> build(const nlohmann::json& entry) {
        const std::string name =
            entry.is_object() && entry.contains("name") && entry["name"].is_string()
                ? entry["name"].get<std::string>()
                : "robot " + std::to_string(kRobot);
        const sdk::RobotBuildRequest request{
            entry,  kPointer,   name, kRobot, kFirstBody, kFirstJoint, GetParam().studyDir,
            names_, *services_, diag_};
        return provider_->build(request);
    }

    /// The first error whose pointer is `pointer` or below it; null when none.
    const sdk::Diagnostic* errorAt(const std::string& pointer) const {
        for (const auto& d : diag_.items())
            if (d.severity == sdk::Severity::Error &&
                (d.pointer == pointer || d.pointer.rfind(pointer + "/", 0) == 0))
                return &d;
        return nullptr;
    }

    std::unique_ptr<sdk::RobotBuilderProvider> provider_;
    sdk::Diagnostics diag_;
    sdk::NameContext names_;
    std::unique_ptr<TestBuildServices> services_;
};

TEST_P(RobotBuilderConformance, AValidEntryBuildsAndKeepsTheContract) {
    std::optional<sdk::RobotBuild> built;
    ASSERT_NO_THROW(built = build(GetParam().entry))
        << "RobotBuilderProvider::build's checks: the builder broke its contract";
    ASSERT_TRUE(built) << diag_.format();
    EXPECT_FALSE(diag_.hasErrors()) << diag_.format();
    const sdk::Robot& robot = built->robot;
    EXPECT_EQ(robot.name, GetParam().entry["name"].get<std::string>());
    EXPECT_FALSE(robot.type.empty()) << "the robot type selects its dynamics";
    EXPECT_TRUE(robot.goal.position.allFinite());
    EXPECT_TRUE(robot.start.position.allFinite() && robot.start.orientation.coeffs().allFinite());
    for (const auto& b : built->bodies) {
        EXPECT_GT(b.mass, 0) << b.name;
        EXPECT_TRUE(b.centerOfMass.allFinite()) << b.name;
        EXPECT_GT(Eigen::SelfAdjointEigenSolver<sdk::Mat3>(b.inertia).eigenvalues().minCoeff(), 0)
            << b.name << ": inertia\n"
            << b.inertia;
        EXPECT_FALSE(b.mesh->triangles.empty()) << b.name;
    }
    if (robot.properties.reducedCoordinates) {
        EXPECT_EQ(robot.joints.size() + (robot.properties.freeBase ? 1 : 0), robot.bodies.size())
            << "reduced coordinates: one joint per body, but a free base's";
    }
}

TEST_P(RobotBuilderConformance, AnUnknownKeyIsAnErrorThatListsTheValidKeys) {
    nlohmann::json entry = GetParam().entry;
    entry["colour_of_the_sky"] = "blue";
    std::optional<sdk::RobotBuild> built;
    ASSERT_NO_THROW(built = build(entry));
    EXPECT_FALSE(built) << "an entry with an error builds nothing";
    const std::string ptr = std::string(kPointer) + "/colour_of_the_sky";
    const sdk::Diagnostic* e = errorAt(ptr);
    ASSERT_TRUE(e) << "no error at " << ptr << ":\n" << diag_.format();
    EXPECT_NE(e->message.find("unknown key \"colour_of_the_sky\""), std::string::npos)
        << e->message;
    for (const auto& p : provider_->info().parameters)
        EXPECT_NE(e->message.find(p.name), std::string::npos)
            << "the valid keys listed lack \"" << p.name << "\": " << e->message;
}

TEST_P(RobotBuilderConformance, AMalformedValueIsAnErrorAndBuildsNothing) {
    nlohmann::json entry = GetParam().entry;
    entry[GetParam().malformedKey] = GetParam().malformedValue;
    std::optional<sdk::RobotBuild> built;
    ASSERT_NO_THROW(built = build(entry));
    EXPECT_FALSE(built) << "an entry with an error builds nothing";
    const sdk::Diagnostic* e = errorAt(std::string(kPointer) + "/" + GetParam().malformedKey);
    ASSERT_TRUE(e) << "no error at " << kPointer << "/" << GetParam().malformedKey << ":\n"
                   << diag_.format();
    EXPECT_NE(e->message.find(GetParam().malformedMessage), std::string::npos)
        << "the error does not say \"" << GetParam().malformedMessage << "\": " << e->message;
}

TEST_P(RobotBuilderConformance, BuildOfAnEntryThatIsNoObjectIsALogicError) {
    PROTOPLAN_EXPECT_THROW_MESSAGE(build(nlohmann::json::array({GetParam().entry})),
                                   std::logic_error, "the entry is not a JSON object");
}

}  // namespace protoplan::testing

/// Instantiates the suite for one robot builder (or several: more RobotBuilderUnderTest values).
#define PROTOPLAN_ROBOT_BUILDER_CONFORMANCE(Name, ...)                                      \
    namespace protoplan::testing {                                                          \
    INSTANTIATE_TEST_SUITE_P(Name, RobotBuilderConformance, ::testing::Values(__VA_ARGS__), \
                             PROTOPLAN_CONFORMANCE_TEST_NAME);                              \
    }
