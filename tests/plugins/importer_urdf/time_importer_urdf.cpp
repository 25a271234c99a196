// Times importer_urdf and writes what it read, so that two builds of it (tinyxml2 and urdfdom)
// can be compared on the same files (docs/importers_libraries.md):
//
//   time_importer_urdf [--runs N] [--dump OUT] [--compare OTHER] FILE.urdf[=ROOT] ...
//
// For each file: the median over N runs (default 20) of parseUrdf alone and of the whole
// import (meshes through assimp, as the host does). --dump writes every body (pose as a
// rotation matrix and position, collision and visual vertices and triangles, inertial,
// colour) and joint with 17 digits; --compare reads such a dump and reports the largest
// difference of any number and the first differing name or count.
#include "assimp_importer.h"
#include "urdf_importer.h"
#include "urdf_model.h"

#include "protoplan/util/io.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

namespace {

using namespace protoplan;
namespace fs = std::filesystem;

double medianMs(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

template <class F>
double timeMs(int runs, F&& f) {
    std::vector<double> ms;
    for (int i = 0; i < runs; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        f();
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    return medianMs(ms);
}

std::string num(double x) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", x);
    return b;
}

void dumpMesh(std::ostream& o, const char* tag, const sdk::Mesh& m) {
    o << tag << ' ' << m.vertices.size() << ' ' << m.triangles.size() << '\n';
    for (const auto& v : m.vertices) o << num(v.x()) << ' ' << num(v.y()) << ' ' << num(v.z()) << '\n';
    for (const auto& t : m.triangles) o << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
}

void dumpPose(std::ostream& o, const sdk::Pose& p) {
    const sdk::Mat3 r = p.orientation.toRotationMatrix();  // a quaternion's sign is arbitrary
    for (int i = 0; i < 9; ++i) o << ' ' << num(r(i / 3, i % 3));
    o << ' ' << num(p.position.x()) << ' ' << num(p.position.y()) << ' ' << num(p.position.z()) << '\n';
}

void dump(std::ostream& o, const std::string& file, const sdk::SceneDescription& s) {
    o << "file " << fs::path(file).filename().string() << " name " << s.name << " bodies " << s.bodies.size() << " joints "
      << s.joints.size() << " disabled " << s.disabledCollisions.size() << '\n';
    for (const auto& b : s.bodies) {
        o << "body " << b.name;
        dumpPose(o, b.pose);
        dumpMesh(o, "mesh", b.mesh);
        if (b.visual) dumpMesh(o, "visual", *b.visual);
        if (b.color) o << "color " << num((*b.color)[0]) << ' ' << num((*b.color)[1]) << ' ' << num((*b.color)[2]) << ' ' << num((*b.color)[3]) << '\n';
        if (b.inertial) {
            o << "inertial " << num(b.inertial->mass);
            for (int i = 0; i < 3; ++i) o << ' ' << num(b.inertial->centerOfMass[i]);
            for (int i = 0; i < 9; ++i) o << ' ' << num(b.inertial->inertia(i / 3, i % 3));
            o << '\n';
        }
    }
    for (const auto& j : s.joints) {
        o << "joint " << j.name << ' ' << int(j.type) << ' ' << j.parent << ' ' << j.child << ' ' << j.limited << ' ' << num(j.lower)
          << ' ' << num(j.upper) << ' ' << num(j.axis.x()) << ' ' << num(j.axis.y()) << ' ' << num(j.axis.z());
        dumpPose(o, j.origin);
    }
    for (const auto& [a, b] : s.disabledCollisions) o << "disabled " << a << ' ' << b << '\n';
}

// Token by token: numbers within the largest difference reported, everything else equal.
int compare(const std::string& mine, const std::string& otherFile) {
    std::ifstream in(otherFile);
    if (!in) {
        std::cerr << "cannot read " << otherFile << "\n";
        return 2;
    }
    std::stringstream other;
    other << in.rdbuf();
    std::istringstream a(mine), b(other.str());
    std::string x, y;
    double worst = 0;
    long tokens = 0;
    while (true) {
        const bool ha = bool(a >> x), hb = bool(b >> y);
        if (!ha || !hb) {
            if (ha != hb) {
                std::cout << "compare: the dumps differ in length after " << tokens << " tokens\n";
                return 1;
            }
            break;
        }
        ++tokens;
        if (x == y) continue;
        char* ex = nullptr;
        char* ey = nullptr;
        const double dx = std::strtod(x.c_str(), &ex), dy = std::strtod(y.c_str(), &ey);
        if (*ex || *ey) {
            std::cout << "compare: token " << tokens << " differs: \"" << x << "\" vs \"" << y << "\"\n";
            return 1;
        }
        worst = std::max(worst, std::abs(dx - dy));
    }
    std::cout << "compare: " << tokens << " tokens, largest difference of a number " << worst << "\n";
    return worst <= 1e-12 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
    int runs = 20;
    std::string dumpFile, compareFile;
    std::vector<std::string> inputs;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--runs" && i + 1 < argc) runs = std::max(1, std::atoi(argv[++i]));
        else if (a == "--dump" && i + 1 < argc) dumpFile = argv[++i];
        else if (a == "--compare" && i + 1 < argc) compareFile = argv[++i];
        else inputs.push_back(a);
    }
    if (inputs.empty()) {
        std::cerr << "usage: time_importer_urdf [--runs N] [--dump OUT] [--compare OTHER] FILE.urdf[=ROOT] ...\n";
        return 2;
    }
    std::ostringstream all;
    std::printf("%-34s %6s %6s %9s %11s %11s\n", "file", "bodies", "joints", "triangles", "parse ms", "import ms");
    for (const auto& input : inputs) {
        const auto eq = input.find('=');
        const std::string file = input.substr(0, eq);
        std::vector<fs::path> roots;
        if (eq != std::string::npos) roots.push_back(input.substr(eq + 1));
        sdk::ImportRequest req;
        req.file = file;
        req.searchRoots = roots;
        req.importNested = [](const sdk::ImportRequest& r) { return plugins::importer_assimp::AssimpImporter().import(r); };
        const auto text = sdk::readFile(file);
        if (!text) {
            std::cerr << "cannot read " << file << "\n";
            return 2;
        }
        const double parse = timeMs(runs, [&] {
            sdk::Diagnostics d;
            if (!plugins::importer_urdf::parseUrdf(*text, file, d)) std::cerr << d.format();
        });
        sdk::ImportResult r;
        const double import = timeMs(runs, [&] { r = plugins::importer_urdf::UrdfImporter().import(req); });
        if (r.status != sdk::ImportStatus::Loaded) std::cerr << r.diagnostics.format();
        std::size_t triangles = 0;
        for (const auto& b : r.scene.bodies) triangles += b.mesh.triangles.size();
        std::printf("%-34s %6zu %6zu %9zu %11.3f %11.3f\n", fs::path(file).filename().string().c_str(), r.scene.bodies.size(),
                    r.scene.joints.size(), triangles, parse, import);
        dump(all, file, r.scene);
    }
    if (!dumpFile.empty()) std::ofstream(dumpFile) << all.str();
    return compareFile.empty() ? 0 : compare(all.str(), compareFile);
}
