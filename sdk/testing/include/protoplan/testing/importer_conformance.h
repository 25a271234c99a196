#pragma once

/// @file
/// Conformance suite for importers (GoogleTest). Every importer provider, first- or
/// third-party, instantiates it once with three files: one of its format that it reads, one of
/// its format that is broken, and one of another format:
///
///     #include "protoplan/testing/importer_conformance.h"
///     PROTOPLAN_IMPORTER_CONFORMANCE(MyImporter, (protoplan::testing::ImporterUnderTest{
///         "mine", [] { return std::make_unique<MyImporterProvider>(); }, {},
///         "data/box.mine", "data/broken.mine", "data/box.stl"}));
///
/// What it checks is the importer kind's contract (protoplan/importer.h), which the host relies
/// on when it asks its importers in turn: "not mine" is not an error — a file of another format
/// is NotHandled, without an error, and canImport() says no to it; a file of its format that
/// does not exist is NotFound (so that the host can say "no such file" instead of blaming the
/// format); a broken file is Error with at least one error diagnostic, and the formatted
/// diagnostics name the file (the user must be able to find it: a URDF's meshes, a world's
/// models); the good file is Loaded, with bodies whose meshes are well formed (finite
/// vertices, triangle indices in range); and import() never throws, whatever it is handed (it
/// reports bad input, it does not crash the study's compilation). The missing file is the good
/// file's name with a prefix, in the same folder (so its extension is the format's); an empty
/// file of the same name is written to GoogleTest's temporary folder.

#include "protoplan/importer.h"
#include "protoplan/testing/conformance_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace protoplan::testing {

/// One importer to test and its files (absolute, or relative to the working directory).
struct ImporterUnderTest {
    std::string name;
    std::function<std::unique_ptr<sdk::ImporterProvider>()> make;
    nlohmann::json params =
        nlohmann::json::object();  ///< its parameters, as components.importers gives them
    std::filesystem::path good;    ///< a file of its format that it reads
    std::filesystem::path broken;  ///< a file of its format that it must refuse (Error)
    std::filesystem::path other;   ///< an existing file of a format it does not read
    std::vector<std::filesystem::path> searchRoots =
        {};  ///< ImportRequest::searchRoots for every request
    /// ImportRequest::importNested for every request (the host's other importers); empty: none.
    std::function<sdk::ImportResult(const sdk::ImportRequest&)> importNested = {};
};

inline void PrintTo(const ImporterUnderTest& i, std::ostream* os) {
    *os << i.name;
}

class ImporterConformance : public ::testing::TestWithParam<ImporterUnderTest> {
protected:
    void SetUp() override {
        const auto& p = GetParam();
        provider_ = p.make();
        ASSERT_TRUE(provider_);
        sdk::Diagnostics d;
        const sdk::ParamValues params = resolvedParams(*provider_, p.params, nullptr, d);
        ASSERT_FALSE(d.hasErrors()) << d.format();
        importer_ = provider_->create(params);
        ASSERT_TRUE(importer_) << "importer \"" << p.name << "\" created nothing";
        for (const auto* f : {&p.good, &p.broken, &p.other})
            ASSERT_TRUE(std::filesystem::is_regular_file(*f))
                << "test file " << *f << " does not exist";
    }

    sdk::ImportRequest request(const std::filesystem::path& file) const {
        sdk::ImportRequest r;
        r.file = file;
        r.searchRoots = GetParam().searchRoots;
        r.importNested = GetParam().importNested;
        return r;
    }

    /// import() of `file`; a throw is a failure of this case (import reports, it never throws).
    sdk::ImportResult importOf(const std::filesystem::path& file) const {
        try {
            return importer_->import(request(file));
        } catch (const std::exception& e) {
            ADD_FAILURE() << "import(" << file << ") threw: " << e.what();
        } catch (...) {
            ADD_FAILURE() << "import(" << file << ") threw something that is not a std::exception";
        }
        return {};
    }

    bool canImportOf(const std::filesystem::path& file) const {
        try {
            return importer_->canImport(request(file));
        } catch (const std::exception& e) {
            ADD_FAILURE() << "canImport(" << file << ") threw: " << e.what();
        }
        return false;
    }

    /// A name of its format that does not exist: the good file's, prefixed.
    std::filesystem::path missing() const {
        const auto& good = GetParam().good;
        return good.parent_path() / ("protoplan_missing_" + good.filename().string());
    }

    std::unique_ptr<sdk::ImporterProvider> provider_;
    std::unique_ptr<sdk::Importer> importer_;
};

/// The status' name, for messages.
inline const char* importStatusName(sdk::ImportStatus s) {
    switch (s) {
        case sdk::ImportStatus::NotHandled:
            return "NotHandled";
        case sdk::ImportStatus::NotFound:
            return "NotFound";
        case sdk::ImportStatus::Error:
            return "Error";
        case sdk::ImportStatus::Loaded:
            return "Loaded";
    }
    return "?";
}

/// What every result must keep: Error has an error that names the file, Loaded has none.
inline void expectResultContract(const sdk::ImportResult& r, const std::filesystem::path& file) {
    const std::string text = r.diagnostics.format();
    if (r.status == sdk::ImportStatus::Error) {
        EXPECT_TRUE(r.diagnostics.hasErrors()) << "Error without an error diagnostic for " << file;
        EXPECT_NE(text.find(file.filename().string()), std::string::npos)
            << "the diagnostics of a broken file must name it (" << file.filename().string()
            << "):\n"
            << text;
    }
    if (r.status == sdk::ImportStatus::Loaded) {
        EXPECT_FALSE(r.diagnostics.hasErrors()) << text;
    }
}

TEST_P(ImporterConformance, CanImportItsFormatAndNotTheOther) {
    EXPECT_TRUE(canImportOf(GetParam().good)) << GetParam().good;
    EXPECT_TRUE(canImportOf(GetParam().broken)) << GetParam().broken;
    EXPECT_TRUE(canImportOf(missing()))
        << "canImport decides by the name, the file need not exist: " << missing();
    EXPECT_FALSE(canImportOf(GetParam().other)) << GetParam().other;
}

TEST_P(ImporterConformance, AnotherFormatIsNotHandledAndNoError) {
    const auto r = importOf(GetParam().other);
    EXPECT_EQ(r.status, sdk::ImportStatus::NotHandled)
        << "got " << importStatusName(r.status) << " for " << GetParam().other << ":\n"
        << r.diagnostics.format();
    EXPECT_FALSE(r.diagnostics.hasErrors()) << "\"not mine\" is not an error:\n"
                                            << r.diagnostics.format();
}

TEST_P(ImporterConformance, AMissingFileOfItsFormatIsNotFound) {
    ASSERT_FALSE(std::filesystem::exists(missing())) << missing();
    const auto r = importOf(missing());
    EXPECT_EQ(r.status, sdk::ImportStatus::NotFound)
        << "got " << importStatusName(r.status) << " for " << missing() << ":\n"
        << r.diagnostics.format();
    EXPECT_TRUE(r.scene.bodies.empty());
}

TEST_P(ImporterConformance, ABrokenFileIsAnErrorThatNamesTheFile) {
    const auto r = importOf(GetParam().broken);
    ASSERT_EQ(r.status, sdk::ImportStatus::Error)
        << "got " << importStatusName(r.status) << " for " << GetParam().broken << ":\n"
        << r.diagnostics.format();
    expectResultContract(r, GetParam().broken);
}

TEST_P(ImporterConformance, TheGoodFileIsLoadedWithWellFormedMeshes) {
    const auto r = importOf(GetParam().good);
    ASSERT_EQ(r.status, sdk::ImportStatus::Loaded)
        << "got " << importStatusName(r.status) << " for " << GetParam().good << ":\n"
        << r.diagnostics.format();
    expectResultContract(r, GetParam().good);
    ASSERT_FALSE(r.scene.bodies.empty());
    std::size_t triangles = 0;
    for (const auto& b : r.scene.bodies) {
        EXPECT_TRUE(b.pose.position.allFinite() && b.pose.orientation.coeffs().allFinite())
            << b.name;
        const int n = int(b.mesh.vertices.size());
        for (const auto& v : b.mesh.vertices) EXPECT_TRUE(v.allFinite()) << b.name;
        for (const auto& t : b.mesh.triangles)
            for (int k : t)
                ASSERT_TRUE(k >= 0 && k < n)
                    << b.name << ": triangle index " << k << " of " << n << " vertices";
        triangles += b.mesh.triangles.size();
    }
    EXPECT_GT(triangles, 0u) << "the good file has geometry";
    for (const auto& j : r.scene.joints) {
        EXPECT_TRUE(j.child >= 0 && j.child < int(r.scene.bodies.size())) << j.name;
        EXPECT_TRUE(j.parent >= -1 && j.parent < int(r.scene.bodies.size())) << j.name;
    }
    // Importers are stateless: the same file twice gives the same description.
    const auto again = importOf(GetParam().good);
    ASSERT_EQ(again.scene.bodies.size(), r.scene.bodies.size());
    for (std::size_t i = 0; i < r.scene.bodies.size(); ++i)
        EXPECT_EQ(again.scene.bodies[i].mesh.vertices, r.scene.bodies[i].mesh.vertices)
            << r.scene.bodies[i].name;
}

TEST_P(ImporterConformance, ImportNeverThrows) {
    // An empty file and a folder, each named like a file of its format: refused, not thrown.
    const std::filesystem::path dir =
        std::filesystem::path(::testing::TempDir()) / ("protoplan_" + GetParam().name);
    std::filesystem::create_directories(dir);
    const std::filesystem::path empty = dir / ("empty_" + GetParam().good.filename().string());
    std::ofstream(empty).close();
    const std::filesystem::path folder = dir / ("folder_" + GetParam().good.filename().string());
    std::filesystem::create_directories(folder);
    for (const auto& f :
         {empty, folder, missing(), GetParam().broken, GetParam().other, GetParam().good}) {
        const auto r = importOf(f);
        expectResultContract(r, f);
    }
    for (const auto& f : {empty, folder}) {
        const auto r = importOf(f);
        EXPECT_NE(r.status, sdk::ImportStatus::Loaded) << f << " has nothing to load";
    }
}

}  // namespace protoplan::testing

/// Instantiates the suite for one importer (or several: more ImporterUnderTest values).
#define PROTOPLAN_IMPORTER_CONFORMANCE(Name, ...)                                       \
    namespace protoplan::testing {                                                      \
    INSTANTIATE_TEST_SUITE_P(Name, ImporterConformance, ::testing::Values(__VA_ARGS__), \
                             PROTOPLAN_CONFORMANCE_TEST_NAME);                          \
    }
