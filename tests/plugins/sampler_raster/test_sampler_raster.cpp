#include "raster_layout.h"
#include "raster_sampler.h"

#include "protoplan/testing/null_world.h"
#include "protoplan/testing/scene_builders.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace protoplan;
using plugins::sampler_raster::RasterLayout;
using plugins::sampler_raster::RasterSampler;
using plugins::sampler_raster::RasterSamplerProvider;
using plugins::sampler_raster::strokeLines;
using protoplan::testing::at;

// The sampler never queries collisions; the world only has to exist.
using EmptyWorld = protoplan::testing::NullCollisionWorld;

class AlwaysStop final : public sdk::Termination {
public:
    bool shouldStop() const override { return true; }
};

sdk::SurfaceRegion region(const std::string& name, const sdk::Aabb& box, const sdk::Vec3& facing, double maxAngleDeg) {
    sdk::SurfaceRegion r;
    r.name = name;
    r.box = box;
    r.facing = facing.normalized();
    r.maxAngle = maxAngleDeg * M_PI / 180;
    return r;
}

const sdk::Aabb kEverywhere{sdk::Vec3::Constant(-10), sdk::Vec3::Constant(10)};

// A scene with a small robot (the tool) and one obstacle, the painted "car".
struct Scene {
    sdk::SceneModel model;

    Scene(const sdk::Mesh& car, const sdk::Pose& pose, std::vector<sdk::SurfaceRegion> regions) {
        model.bodies.push_back(protoplan::testing::makeTestBody("tool", sdk::makeBox({0.05, 0.05, 0.05}), at(0, 0, 3), true));
        model.bodies[0].robot = 0;
        sdk::Robot r;
        r.name = "arm";
        r.type = "rigid";
        r.bodies = {0};
        r.referenceBody = 0;
        r.start = model.bodies[0].initialPose;
        r.goal.endOfPath = true;
        model.robots.push_back(r);
        model.bodies.push_back(protoplan::testing::makeTestBody("car", car, pose, false));
        model.bodies[1].regions = std::move(regions);
    }

    // The parameters as the host hands them over: checked against the declarations, defaults in.
    sdk::ParamValues params(const nlohmann::json& given, sdk::Diagnostics& diag) const {
        sdk::NameContext names;
        for (const auto& b : model.bodies) names.bodies.push_back(b.name);
        for (const auto& r : model.robots) names.robots.push_back(r.name);
        return sdk::resolveParams(RasterSamplerProvider().info().parameters, given, "", {"name"}, &names,
                                  "sampler \"raster_strokes\"", diag);
    }
    std::unique_ptr<sdk::Sampler> create(const nlohmann::json& given, sdk::Diagnostics& diag) const {
        const auto p = params(given, diag);
        EXPECT_FALSE(diag.hasErrors()) << diag.format();
        return RasterSamplerProvider().create(model, p, diag);
    }
    sdk::SamplerResult plan(sdk::Sampler& s, const sdk::Termination& stop = sdk::NeverTerminate()) const {
        EmptyWorld world(model);
        sdk::Rng rng(1);
        sdk::SamplerQuery q{model, 0, model.robots[0].start, world, rng, stop};
        return s.plan(q);
    }
    RasterLayout layout(sdk::Sampler& s) const { return dynamic_cast<RasterSampler&>(s).layout(sdk::NeverTerminate()); }
};

nlohmann::json paint(double standoff = 0.2, double sprayWidth = 0.15) {
    return {{"target", "car"}, {"region", "top"}, {"standoff", standoff}, {"spray_width", sprayWidth}};
}

// A 1.0 x 0.6 x 0.1 plate, turned and tilted, its top face the region: the tool points lie
// exactly one stand-off above the face's plane, on the stroke lines of the spacing formula.
TEST(RasterStrokes, FlatPlateStandsOffExactlyOnTheFormulaStrokes) {
    sdk::Pose pose = at(2, -1, 0.5);
    pose.orientation = sdk::Quat(Eigen::AngleAxisd(0.5, sdk::Vec3::UnitZ()) * Eigen::AngleAxisd(0.3, sdk::Vec3::UnitX()));
    Scene s(sdk::makeBox({1.0, 0.6, 0.1}), pose, {region("top", kEverywhere, sdk::Vec3::UnitZ(), 40)});
    sdk::Diagnostics diag;
    auto sampler = s.create(paint(), diag);
    ASSERT_TRUE(sampler) << diag.format();
    const auto result = s.plan(*sampler);
    ASSERT_EQ(result.status, sdk::SamplerStatus::Found) << result.message;
    const auto l = s.layout(*sampler);

    const sdk::Vec3 n = pose.transformVector(sdk::Vec3::UnitZ()), top = pose.transformPoint({0, 0, 0.05});
    EXPECT_NEAR(l.normal.dot(n), 1, 1e-12);
    // The long side of the plate is the default stroke direction.
    EXPECT_NEAR(std::abs(l.u.dot(pose.transformVector(sdk::Vec3::UnitX()))), 1, 1e-12);
    EXPECT_NEAR(l.uMax - l.uMin, 1.0, 1e-12);
    EXPECT_NEAR(l.vMax - l.vMin, 0.6, 1e-12);
    for (const auto& m : result.path.milestones) EXPECT_NEAR(n.dot(m - top), 0.2, 1e-12);

    // spacing = 0.15 (1 - 0.25) = 0.1125 m; lines at vMin + 0.05625 + k 0.1125 <= 0.6 - 0.05625:
    // k = 0..4 (4.33 spacings fit), five strokes, each one segment.
    const double spacing = 0.1125, step = spacing / 2;
    ASSERT_EQ(l.strokeV.size(), 5u);
    EXPECT_EQ(l.strokesHit, 5);
    ASSERT_EQ(l.segments.size(), 5u);
    EXPECT_NE(result.message.find("5 strokes"), std::string::npos) << result.message;
    for (int k = 0; k < 5; ++k) {
        const auto& seg = l.segments[std::size_t(k)];
        EXPECT_EQ(seg.stroke, k);
        // Samples every <= step from edge to edge: ceil(1.0 / 0.05625) = 18 intervals.
        ASSERT_EQ(seg.tool.size(), 19u);
        for (const auto& p : seg.tool) EXPECT_NEAR(l.v.dot(p) - l.vMin, spacing / 2 + k * spacing, 1e-12);
        // Boustrophedon: even strokes run along +u, odd ones back; both ends on the region's edges.
        const double first = l.u.dot(seg.tool.front()), last = l.u.dot(seg.tool.back());
        EXPECT_NEAR(first, k % 2 == 0 ? l.uMin : l.uMax, 1e-12);
        EXPECT_NEAR(last, k % 2 == 0 ? l.uMax : l.uMin, 1e-12);
    }
    // The path starts on the first stroke; the turns between strokes (one spacing = two steps
    // long) get one connecting milestone each: 5 * 19 + 4 = 99, no gap longer than a step.
    const auto& path = result.path.milestones;
    ASSERT_EQ(path.size(), 99u);
    EXPECT_EQ(path.front(), l.segments[0].tool.front());
    EXPECT_EQ(path.back(), l.segments[4].tool.back());
    for (std::size_t i = 1; i < path.size(); ++i) EXPECT_LE((path[i] - path[i - 1]).norm(), step * (1 + 1e-12));
    EXPECT_EQ(path, l.milestones);
    // Deterministic: a second plan gives the same bytes.
    EXPECT_EQ(s.plan(*sampler).path.milestones, path);
}

TEST(RasterStrokes, StrokeLinesFollowTheSpacingFormula) {
    // 4.33 spacings: five lines from half a spacing in.
    auto a = strokeLines(0, 0.6, 0.1125);
    ASSERT_EQ(a.size(), 5u);
    for (std::size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(a[k], 0.05625 + double(k) * 0.1125, 1e-15);
    // Exactly four spacings: the last line lies half a spacing from the far edge.
    auto b = strokeLines(-0.3, 0.3, 0.2 * (1 - 0.25));
    ASSERT_EQ(b.size(), 4u);
    EXPECT_NEAR(b.back(), 0.3 - 0.075, 1e-15);
    // Narrower than one spacing: one centred line.
    auto c = strokeLines(1.0, 1.05, 0.15);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_DOUBLE_EQ(c[0], 1.025);

    // The same through the sampler: spray 0.2 m at 25 % overlap over the 0.6 m plate.
    Scene s(sdk::makeBox({1.0, 0.6, 0.1}), at(0, 0, 0.5), {region("top", kEverywhere, sdk::Vec3::UnitZ(), 40)});
    sdk::Diagnostics diag;
    auto sampler = s.create(paint(0.2, 0.2), diag);
    ASSERT_TRUE(sampler);
    const auto l = s.layout(*sampler);
    ASSERT_EQ(l.status, RasterLayout::Status::Laid);
    ASSERT_EQ(l.segments.size(), 4u);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(l.v.dot(l.segments[std::size_t(k)].tool.front()) - l.vMin, 0.075 + k * 0.15, 1e-12);
}

TEST(RasterStrokes, FacingFilterKeepsTheSidesOut) {
    const sdk::Mesh plate = sdk::makeBox({1.0, 0.6, 0.1});
    auto areaOf = [&](const sdk::SurfaceRegion& r) {
        Scene s(plate, at(0, 0, 0.5), {r});
        sdk::Diagnostics diag;
        auto sampler = s.create(paint(), diag);
        return s.layout(*sampler);
    };
    // Within 40 degrees of +z: the top face only (two triangles, 0.6 m^2).
    const sdk::SurfaceRegion top = region("top", kEverywhere, sdk::Vec3::UnitZ(), 40);
    EXPECT_EQ(sdk::regionTriangles(plate, top).size(), 2u);
    const auto l40 = areaOf(top);
    EXPECT_NEAR(l40.area, 0.6, 1e-12);
    for (const auto& m : l40.milestones) EXPECT_NEAR(m.z(), 0.55 + 0.2, 1e-12);
    // Within 100 degrees: the four sides too (0.6 + 2 * 0.1 + 2 * 0.06 m^2). Seen edge-on from
    // above they are never hit, so the strokes stay on the top (near the edges their normals
    // join the smoothing, within normal_radius).
    const auto l100 = areaOf(region("top", kEverywhere, sdk::Vec3::UnitZ(), 100));
    EXPECT_NEAR(l100.area, 0.92, 1e-12);
    EXPECT_NEAR(l100.normal.z(), 1, 1e-12);
    ASSERT_EQ(l100.segments.size(), l40.segments.size());
    for (std::size_t k = 0; k < l40.segments.size(); ++k) {
        ASSERT_EQ(l100.segments[k].surface.size(), l40.segments[k].surface.size());
        for (std::size_t i = 0; i < l40.segments[k].surface.size(); ++i)
            EXPECT_NEAR((l100.segments[k].surface[i] - l40.segments[k].surface[i]).norm(), 0, 1e-12);
    }
    // Facing down: the bottom face, stood off below it.
    const auto below = areaOf(region("top", kEverywhere, -sdk::Vec3::UnitZ(), 40));
    ASSERT_EQ(below.status, RasterLayout::Status::Laid);
    EXPECT_NEAR(below.normal.z(), -1, 1e-12);
    for (const auto& m : below.milestones) EXPECT_NEAR(m.z(), 0.45 - 0.2, 1e-12);
    // Every face: the outward normals of the closed box cancel; there is no side to paint from.
    Scene s(plate, at(0, 0, 0.5), {region("top", kEverywhere, sdk::Vec3::UnitZ(), 180)});
    sdk::Diagnostics diag;
    auto sampler = s.create(paint(), diag);
    const auto r = s.plan(*sampler);
    EXPECT_EQ(r.status, sdk::SamplerStatus::NotFound);
    EXPECT_NE(r.message.find("cancel"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("\"top\" of \"car\""), std::string::npos) << r.message;
}

// A cylinder of radius r = 0.5 m and N = 64 sides lying along world x, its upper side (within
// 60 degrees of +z) the region; stand-off s = 0.2 m, spray 0.1 m (spacing 0.075 m, normal
// radius R = 0.05 m). Hit points h lie on the inscribed 64-gon, r cos(pi/N) <= |h - axis| <= r.
// The normal m used at h is a positive mix of facet normals: the hit facet's (within pi/N of the
// radial direction at h) and those of facets with their centroid within R of h (whose angular
// offset d satisfies 2 r cos(pi/N) sin(d/2) <= R), so the angle t between m and the radial
// direction is at most T = max(pi/N, 2 asin(R / (2 r cos(pi/N)))). With d = |h - axis|:
// |h + s m - axis|^2 = d^2 + s^2 + 2 d s cos t, which lies between (d + s)^2 - 2 d s (1 - cos T)
// and (d + s)^2, so |h + s m - axis| - r - s lies in
//   [-(r (1 - cos(pi/N)) + 2 s (1 - cos T)), 0]  (the sagitta plus the smoothing term).
TEST(RasterStrokes, CylinderStandsOffWithinTheTessellationError) {
    const double r = 0.5, length = 1.2, s = 0.2, spray = 0.1, radius = spray / 2;
    const int n = 64;
    sdk::Pose pose = at(0.3, 0.2, 1.0);
    pose.orientation = sdk::Quat(Eigen::AngleAxisd(M_PI / 2, sdk::Vec3::UnitY()));  // mesh z -> world x
    const sdk::Vec3 facing = pose.orientation.conjugate() * sdk::Vec3::UnitZ();     // world up, mesh frame
    Scene sc(sdk::makeCylinder(r, length, n), pose, {region("top", kEverywhere, facing, 60)});
    sdk::Diagnostics diag;
    auto sampler = sc.create(paint(s, spray), diag);
    ASSERT_TRUE(sampler) << diag.format();
    const auto result = sc.plan(*sampler);
    ASSERT_EQ(result.status, sdk::SamplerStatus::Found) << result.message;
    const auto l = sc.layout(*sampler);

    const sdk::Vec3 axisPoint = pose.position, axis = sdk::Vec3::UnitX();
    auto fromAxis = [&](const sdk::Vec3& p) {
        const sdk::Vec3 d = p - axisPoint;
        return (d - axis * axis.dot(d)).norm();
    };
    const double c = std::cos(M_PI / n);
    const double T = std::max(M_PI / n, 2 * std::asin(radius / (2 * r * c)));
    const double bound = r * (1 - c) + 2 * s * (1 - std::cos(T));  // 6.0e-4 + 2.0e-3 m
    EXPECT_NEAR(l.normal.z(), 1, 1e-12);
    EXPECT_NEAR(std::abs(l.u.x()), 1, 1e-9);  // along the axis, the long way (1.2 m against 0.88 m)
    // The region is the 22 facets within 60 degrees of the top; its projection is
    // 2 r sin(22 pi / 64) wide, and the strokes follow the formula over it.
    EXPECT_NEAR(l.vMax - l.vMin, 2 * r * std::sin(22 * M_PI / 64), 1e-12);
    const std::size_t strokes = std::size_t(std::floor((l.vMax - l.vMin - 0.075) / 0.075)) + 1;
    EXPECT_EQ(strokes, 11u);
    EXPECT_EQ(l.strokeV.size(), strokes);
    ASSERT_EQ(l.segments.size(), strokes);
    double worst = 0;
    for (const auto& seg : l.segments) {
        ASSERT_EQ(seg.tool.size(), seg.surface.size());
        for (std::size_t i = 0; i < seg.tool.size(); ++i) {
            EXPECT_NEAR(l.v.dot(seg.surface[i]), l.strokeV[std::size_t(seg.stroke)], 1e-12);  // on its stroke line
            EXPECT_GE(fromAxis(seg.surface[i]), r * c - 1e-12);
            EXPECT_LE(fromAxis(seg.surface[i]), r + 1e-12);
            const double err = fromAxis(seg.tool[i]) - r - s;
            EXPECT_LE(err, 1e-12);
            EXPECT_GE(err, -bound);
            worst = std::max(worst, -err);
        }
        // From one end of the cylinder to the other.
        EXPECT_NEAR(std::abs(seg.u.back() - seg.u.front()), length, 1e-12);
    }
    EXPECT_GT(worst, 0);
    // Connecting milestones are chords between tool points: never farther out than the stand-off.
    for (const auto& m : result.path.milestones) EXPECT_LE(fromAxis(m), r + s + 1e-12);
}

TEST(RasterStrokes, DirectionIsProjectedOntoTheSurfacePlane) {
    Scene s(sdk::makeBox({1.0, 0.6, 0.1}), at(0, 0, 0.5), {region("top", kEverywhere, sdk::Vec3::UnitZ(), 40)});
    sdk::Diagnostics diag;
    auto given = paint();
    given["direction"] = {1, 1, 5};
    auto sampler = s.create(given, diag);
    ASSERT_TRUE(sampler) << diag.format();
    const auto l = s.layout(*sampler);
    ASSERT_EQ(l.status, RasterLayout::Status::Laid) << l.message;
    const sdk::Vec3 u = sdk::Vec3(1, 1, 0).normalized();
    EXPECT_NEAR((l.u - u).norm(), 0, 1e-12);
    // Across the diagonal strokes the rectangle is (1.0 + 0.6) / sqrt(2) wide.
    EXPECT_NEAR(l.vMax - l.vMin, 1.6 / std::sqrt(2.0), 1e-12);
    EXPECT_EQ(l.strokeV.size(), strokeLines(l.vMin, l.vMax, 0.1125).size());
    ASSERT_EQ(l.segments.size(), l.strokeV.size());  // a convex region: one piece per stroke
    for (const auto& seg : l.segments) {
        for (std::size_t i = 1; i < seg.tool.size(); ++i) {
            const sdk::Vec3 d = seg.tool[i] - seg.tool[i - 1];
            EXPECT_LT(d.cross(u).norm(), 1e-12);
            EXPECT_GT(d.norm(), 0);
        }
        for (const auto& p : seg.tool) {
            EXPECT_NEAR(p.z(), 0.75, 1e-12);
            EXPECT_LE(std::abs(p.x()), 0.5 + 1e-9);
            EXPECT_LE(std::abs(p.y()), 0.3 + 1e-9);
        }
    }
    // Along the normal there is no stroke direction: an error at the parameter.
    sdk::Diagnostics bad;
    given["direction"] = {0, 0, -2};
    EXPECT_FALSE(s.create(given, bad));
    ASSERT_EQ(bad.errorCount(), 1);
    EXPECT_EQ(bad.items()[0].pointer, "/direction");
    EXPECT_NE(bad.items()[0].message.find("parallel"), std::string::npos);
}

// Two plates side by side with a 0.2 m gap, and a block on one of them: strokes break over the
// gap (and are joined by straight milestones), and a ray takes the outermost surface.
TEST(RasterStrokes, GapsSplitStrokesAndTheOutermostSurfaceWins) {
    sdk::Mesh m = sdk::transformed(sdk::makeBox({0.4, 0.3, 0.1}), at(-0.3));
    sdk::append(m, sdk::transformed(sdk::makeBox({0.4, 0.3, 0.1}), at(0.3)));
    sdk::append(m, sdk::transformed(sdk::makeBox({0.1, 0.1, 0.1}), at(0.3, 0, 0.1)));  // top at z = 0.15
    Scene s(m, at(0, 0, 0), {region("top", kEverywhere, sdk::Vec3::UnitZ(), 40)});
    sdk::Diagnostics diag;
    auto given = paint(0.2, 0.1);
    given["direction"] = {1, 0, 0};
    given["step"] = 0.01;
    auto sampler = s.create(given, diag);
    ASSERT_TRUE(sampler) << diag.format();
    const auto result = s.plan(*sampler);
    ASSERT_EQ(result.status, sdk::SamplerStatus::Found) << result.message;
    const auto l = s.layout(*sampler);
    // 0.3 m across at spacing 0.075: four strokes, each in two pieces.
    ASSERT_EQ(l.strokeV.size(), 4u);
    ASSERT_EQ(l.segments.size(), 8u);
    for (std::size_t i = 0; i < l.segments.size(); ++i) {
        const auto& seg = l.segments[i];
        EXPECT_EQ(seg.stroke, int(i / 2));
        // Boustrophedon: the first stroke starts on the left plate, the second on the right.
        const bool leftPlate = seg.surface.front().x() < 0;
        EXPECT_EQ(leftPlate, (i / 2) % 2 == i % 2) << i;
        for (const auto& h : seg.surface) {
            EXPECT_LE(std::abs(h.x()) , 0.5 + 1e-9);
            EXPECT_GE(std::abs(h.x()), 0.1 - 1e-9);
            const bool onBlock = std::abs(h.x() - 0.3) < 0.05 - 1e-9 && std::abs(h.y()) < 0.05 - 1e-9;
            const bool offBlock = std::abs(h.x() - 0.3) > 0.05 + 1e-9 || std::abs(h.y()) > 0.05 + 1e-9;
            if (onBlock) {
                EXPECT_NEAR(h.z(), 0.15, 1e-12);
            } else if (offBlock) {
                EXPECT_NEAR(h.z(), 0.05, 1e-12);
            }
        }
    }
    // The middle strokes (at v = -0.0375 and 0.0375) cross the block.
    int onBlock = 0;
    for (const auto& seg : l.segments)
        for (const auto& h : seg.surface) onBlock += std::abs(h.z() - 0.15) < 1e-12;
    EXPECT_GT(onBlock, 0);
    // Across the gap the path goes straight, no milestone farther than a step from the last.
    const auto& path = result.path.milestones;
    for (std::size_t i = 1; i < path.size(); ++i) EXPECT_LE((path[i] - path[i - 1]).norm(), 0.01 * (1 + 1e-9) + 0.1) << i;
    for (std::size_t i = 0; i + 1 < l.segments.size(); ++i)
        if (l.segments[i].stroke == l.segments[i + 1].stroke) {
            const double gap = (l.segments[i + 1].tool.front() - l.segments[i].tool.back()).norm();
            EXPECT_GT(gap, 0.2 - 1e-9);
            EXPECT_LT(gap, 0.2 + 0.02 + 1e-9);  // the gap, give or take a sample on each side
        }
}

TEST(RasterStrokes, UnknownTargetNamesTheBodies) {
    Scene s(sdk::makeBox({1, 1, 1}), at(0), {region("top", kEverywhere, sdk::Vec3::UnitZ(), 40)});
    auto given = paint();
    given["target"] = "truck";
    // The host's check of the body-name parameter...
    sdk::Diagnostics host;
    s.params(given, host);
    ASSERT_EQ(host.errorCount(), 1);
    EXPECT_NE(host.items()[0].message.find("tool, car"), std::string::npos) << host.format();
    // ... and the provider's own, for callers that skip it.
    sdk::Diagnostics diag;
    EXPECT_FALSE(RasterSamplerProvider().create(s.model, sdk::ParamValues(given), diag));
    ASSERT_EQ(diag.errorCount(), 1);
    EXPECT_EQ(diag.items()[0].pointer, "/target");
    EXPECT_NE(diag.items()[0].message.find("no body named \"truck\""), std::string::npos) << diag.format();
    EXPECT_NE(diag.items()[0].message.find("tool, car"), std::string::npos) << diag.format();
    // A robot's own body is no target.
    given["target"] = "tool";
    sdk::Diagnostics robot;
    EXPECT_FALSE(s.create(given, robot));
    ASSERT_EQ(robot.errorCount(), 1);
    EXPECT_EQ(robot.items()[0].pointer, "/target");
    EXPECT_NE(robot.items()[0].message.find("must be an obstacle: car"), std::string::npos) << robot.format();
}

TEST(RasterStrokes, UnknownRegionListsTheRegions) {
    Scene s(sdk::makeBox({1, 1, 1}), at(0),
            {region("door", kEverywhere, sdk::Vec3::UnitX(), 40), region("bonnet", kEverywhere, sdk::Vec3::UnitZ(), 40)});
    auto given = paint();
    given["region"] = "roof";
    sdk::Diagnostics diag;
    EXPECT_FALSE(s.create(given, diag));
    ASSERT_EQ(diag.errorCount(), 1);
    EXPECT_EQ(diag.items()[0].pointer, "/region");
    EXPECT_NE(diag.items()[0].message.find("no region named \"roof\"; its regions: door, bonnet"), std::string::npos)
        << diag.format();
}

TEST(RasterStrokes, EmptyRegionIsNotFound) {
    Scene s(sdk::makeBox({1, 1, 1}), at(0), {region("top", {sdk::Vec3(5, 5, 5), sdk::Vec3(6, 6, 6)}, sdk::Vec3::UnitZ(), 40)});
    sdk::Diagnostics diag;
    auto sampler = s.create(paint(), diag);
    ASSERT_TRUE(sampler) << diag.format();
    const auto r = s.plan(*sampler);
    EXPECT_EQ(r.status, sdk::SamplerStatus::NotFound);
    EXPECT_TRUE(r.path.milestones.empty());
    EXPECT_NE(r.message.find("region \"top\" of \"car\" has no triangles"), std::string::npos) << r.message;
}

TEST(RasterStrokes, MovingTargetIsNotFound) {
    Scene s(sdk::makeBox({1, 1, 1}), at(0), {region("top", kEverywhere, sdk::Vec3::UnitZ(), 40)});
    s.model.bodies[1].motion.type = sdk::MotionScript::Type::Velocity;
    s.model.bodies[1].motion.linearVelocity = {0.1, 0, 0};
    sdk::Diagnostics diag;
    auto sampler = s.create(paint(), diag);
    ASSERT_TRUE(sampler) << diag.format();
    const auto r = s.plan(*sampler);
    EXPECT_EQ(r.status, sdk::SamplerStatus::NotFound);
    EXPECT_NE(r.message.find("\"car\" moves"), std::string::npos) << r.message;
}

TEST(RasterStrokes, StopsWhenTerminatedAndDeclaresUnits) {
    Scene s(sdk::makeBox({1, 1, 1}), at(0), {region("top", kEverywhere, sdk::Vec3::UnitZ(), 40)});
    sdk::Diagnostics diag;
    auto sampler = s.create(paint(), diag);
    ASSERT_TRUE(sampler);
    EXPECT_EQ(s.plan(*sampler, AlwaysStop()).status, sdk::SamplerStatus::Interrupted);
    for (const auto& p : RasterSamplerProvider().info().parameters) {
        if (p.type == sdk::ParamType::Double) {
            EXPECT_EQ(p.unit, p.name == "overlap" ? "" : "m") << p.name;
        }
    }
}

}  // namespace
