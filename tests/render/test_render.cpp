// Rendering: golden images with a tolerance, a camera looking at a sphere whose projected size
// is known in closed form, and the video file (decodes, frame count, size).
#include "render/frames.h"
#include "render/image_io.h"
#include "render/renderer.h"
#include "protoplan/testing/scene_builders.h"

#include <gtest/gtest.h>

#include <opencv2/videoio.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>

namespace {

using namespace protoplan;
using namespace protoplan::app;
namespace fs = std::filesystem;

const std::string kGolden = std::string(PROTOPLAN_SOURCE_DIR) + "/tests/golden/";

// Mean absolute difference per channel (0..255) and the share of pixels off by more than 48.
struct Diff {
    double mean = 0, outliers = 0;
};
Diff compare(const Image& a, const Image& b) {
    Diff d;
    std::size_t bad = 0;
    for (std::size_t i = 0; i < a.rgb.size(); i += 3) {
        int worst = 0;
        for (int c = 0; c < 3; ++c) {
            const int e = std::abs(int(a.rgb[i + c]) - int(b.rgb[i + c]));
            d.mean += e;
            worst = std::max(worst, e);
        }
        bad += worst > 48;
    }
    d.mean /= double(a.rgb.size());
    d.outliers = double(bad) / double(a.rgb.size() / 3);
    return d;
}

// Renders `scene`; compares with tests/golden/<name>.png (PROTOPLAN_UPDATE_GOLDEN=1 rewrites it).
void expectGolden(const std::string& name, const RenderScene& scene, const Camera& cam, int w = 160, int h = 120) {
    std::string error;
    auto r = Renderer::create(w, h, 4, error);
    ASSERT_TRUE(r) << error;
    Image img;
    ASSERT_TRUE(r->render(scene, cam, img, error)) << error;
    const std::string path = kGolden + name + ".png";
    if (std::getenv("PROTOPLAN_UPDATE_GOLDEN")) ASSERT_EQ(writePng(path, img), "");
    Image golden;
    ASSERT_TRUE(readImage(path, golden)) << path;
    ASSERT_EQ(golden.width, w);
    ASSERT_EQ(golden.height, h);
    const Diff d = compare(img, golden);
    // Same rasteriser, same machine: tiny differences only (edge samples, rounding).
    EXPECT_LT(d.mean, 1.0) << name;
    EXPECT_LT(d.outliers, 0.005) << name;
    writePng((fs::temp_directory_path() / ("protoplan_" + name + ".png")).string(), img);  // for a look when it fails
}

RenderScene single(const sdk::Mesh& mesh, const sdk::Pose& pose, Rgba color) {
    RenderScene s;
    s.meshes.push_back(std::make_shared<const sdk::Mesh>(mesh));
    s.objects.push_back({0, pose, color});
    s.background = {1, 1, 1, 1};
    return s;
}

TEST(Render, GoldenBox) {
    Camera cam;
    cam.eye = {2, -3, 2};
    cam.target = {0, 0, 0};
    sdk::Pose p;
    p.orientation = sdk::Quat(Eigen::AngleAxisd(0.3, sdk::Vec3::UnitZ()));
    expectGolden("box", single(sdk::makeBox({1, 0.6, 0.4}), p, {0.93f, 0.55f, 0.13f, 1}), cam);
}

TEST(Render, GoldenLinesAndMarkers) {
    RenderScene s = single(sdk::makeIcosphere(0.5, 2), {}, {0.62f, 0.64f, 0.68f, 1});
    s.lines.push_back({{{-1, -1, -0.5}, {1, -1, -0.5}, {1, 1, -0.5}, {-1, 1, 0.5}}, {0.85f, 0.15f, 0.1f, 1}, true});
    s.markers.push_back({{{-1, -1, -0.5}, {1, 1, -0.5}}, {0.15f, 0.45f, 0.85f, 1}, 8});
    Camera cam;
    cam.eye = {0, -4, 2};
    expectGolden("sphere_lines_markers", s, cam);
}

TEST(Render, GoldenSceneSnapshot) {
    // A robot box over an obstacle plate, with a two-state trajectory: trace, guide and grid.
    sdk::SceneModel m;
    m.bodies.push_back(protoplan::testing::makeTestBody("robot", sdk::makeBox({0.2, 0.2, 0.2}), protoplan::testing::at(0, 0, 0.3), true));
    m.bodies[0].color = {0.93f, 0.55f, 0.13f, 1};
    m.bodies.push_back(protoplan::testing::makeTestBody("plate", sdk::makeBox({1, 1, 0.05}), {}, false));
    m.bodies[1].color = {0.62f, 0.64f, 0.68f, 1};
    sdk::Robot r;
    r.name = "robot";
    r.bodies = {0};
    r.referenceBody = 0;
    r.start = m.bodies[0].initialPose;
    m.robots.push_back(r);
    Trajectory t;
    t.bodies = {"robot", "plate"};
    t.guides = {{{0.3, 0.2, 0.3}, {0.4, 0.3, 0.5}}};
    t.states.push_back({0, 0.0, {m.bodies[0].initialPose, {}}, 0.0, {}});
    t.states.push_back({1, 0.1, {protoplan::testing::at(0.3, 0.2, 0.3), {}}, 0.0, {sdk::Vec3(0.3, 0.2, 0.2)}});
    RenderSettings settings;
    settings.width = 160;
    settings.height = 120;
    const sdk::Aabb bounds = sceneBounds(m, t);
    const RenderScene s = snapshot(m, t, 1, settings, bounds);
    EXPECT_EQ(s.objects.size(), 2u);
    EXPECT_EQ(s.lines.size(), 3u);    // grid, trace, guide
    EXPECT_EQ(s.markers.size(), 2u);  // milestones, contacts
    expectGolden("scene_snapshot", s, autoCamera(bounds, 160.0 / 120.0));
}

Image renderOne(const RenderScene& s, const Camera& cam, int w = 80, int h = 60) {
    std::string error;
    auto r = Renderer::create(w, h, 1, error);
    EXPECT_TRUE(r) << error;
    Image img;
    if (r) {
        EXPECT_TRUE(r->render(s, cam, img, error)) << error;
    }
    return img;
}

// Opacity a over a white background: every channel is a * opaque + (1 - a) * 255.
TEST(Render, SeeThroughObjectsBlendOverWhatIsBehind) {
    Camera cam;
    cam.eye = {0, -3, 0};
    RenderScene s = single(sdk::makeBox({1, 1, 1}), {}, {0.8f, 0.2f, 0.1f, 1});
    const Image opaque = renderOne(s, cam);
    s.objects[0].color[3] = 0.25f;
    const Image seeThrough = renderOne(s, cam);
    ASSERT_EQ(opaque.rgb.size(), seeThrough.rgb.size());
    const std::size_t centre = (std::size_t(30) * 80 + 40) * 3;
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(seeThrough.rgb[centre + c], 0.25 * opaque.rgb[centre + c] + 0.75 * 255, 1.5) << c;  // 8-bit rounding
    EXPECT_LT(opaque.rgb[centre + 2], 128);  // the box is really there
}

// A mirror-like highlight (specular 1, the half vector along the normal) brightens the face the
// camera looks straight at; specular 0 leaves only the diffuse colour.
TEST(Render, SpecularStrengthAndShininessShapeTheHighlight) {
    Camera cam;
    cam.eye = {0, -3, 0};
    RenderScene s = single(sdk::makeBox({1, 1, 1}), {}, {0.3f, 0.3f, 0.3f, 1});
    s.objects[0].specular = 0;
    const Image matte = renderOne(s, cam);
    s.objects[0].specular = 1;
    s.objects[0].shininess = 1;
    const Image broad = renderOne(s, cam);
    s.objects[0].shininess = 512;
    const Image sharp = renderOne(s, cam);
    const std::size_t centre = (std::size_t(30) * 80 + 40) * 3;
    EXPECT_GT(broad.rgb[centre], matte.rgb[centre] + 20);
    // The face's normal is far from the half vector of the key light: a sharp highlight is gone.
    EXPECT_NEAR(sharp.rgb[centre], matte.rgb[centre], 1.0);
}

// A sphere of radius R at distance D seen with vertical field of view fov covers a disc of
// radius H/2 * tan(asin(R/D)) / tan(fov/2) pixels.
TEST(Render, ProjectedSizeOfASphereMatchesTheCamera) {
    const int w = 320, h = 240;
    const double R = 0.5, D = 4.0, fov = 30;
    Camera cam;
    cam.eye = {0, -D, 0};
    cam.target = {0, 0, 0};
    cam.fovDeg = fov;
    RenderScene s = single(sdk::makeIcosphere(R, 5), {}, {0.1f, 0.1f, 0.1f, 1});
    std::string error;
    auto r = Renderer::create(w, h, 4, error);
    ASSERT_TRUE(r) << error;
    Image img;
    ASSERT_TRUE(r->render(s, cam, img, error)) << error;
    auto dark = [&](int x, int y) { return img.rgb[(std::size_t(y) * w + x) * 3] < 128; };
    int left = w, right = -1, top = h, bottom = -1;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (dark(x, y)) {
                left = std::min(left, x);
                right = std::max(right, x);
                top = std::min(top, y);
                bottom = std::max(bottom, y);
            }
    const double expected = (h / 2.0) * std::tan(std::asin(R / D)) / std::tan(fov * M_PI / 360.0);
    // Half a pixel at each edge from sampling, and the icosphere's facets lie inside the sphere
    // by at most 0.1 % of R at 5 subdivisions.
    EXPECT_NEAR((right - left + 1) / 2.0, expected, 1.0);
    EXPECT_NEAR((bottom - top + 1) / 2.0, expected, 1.0);
    EXPECT_NEAR((left + right) / 2.0, (w - 1) / 2.0, 1.0);  // centred
    EXPECT_NEAR((top + bottom) / 2.0, (h - 1) / 2.0, 1.0);
}

TEST(Render, VideoDecodesWithTheExpectedFramesAndSize) {
    sdk::SceneModel m;
    m.bodies.push_back(protoplan::testing::makeTestBody("robot", sdk::makeBox({0.2, 0.2, 0.2}), {}, true));
    sdk::Robot r;
    r.name = "robot";
    r.bodies = {0};
    r.referenceBody = 0;
    m.robots.push_back(r);
    Trajectory t;
    t.bodies = {"robot"};
    for (int i = 0; i <= 100; ++i) t.states.push_back({i, 0.01 * i, {protoplan::testing::at(0.005 * i)}, 0.0, {}});
    PictureOutputs o;
    o.video = true;
    o.fps = 25;
    o.speed = 0.5;  // 1 s simulated -> 2 s of video -> 50 frames, one every 2 states
    o.frames = true;
    o.every = 50;
    o.settings.width = 192;
    o.settings.height = 144;
    const std::string dir = (fs::temp_directory_path() / ("protoplan_video_" + std::to_string(::getpid()))).string();
    fs::remove_all(dir);
    const PictureResult res = renderPictures(m, t, o, dir);
    ASSERT_EQ(res.error, "");
    EXPECT_EQ(res.frames, (std::vector<std::string>{"frames/main/step_000000.png", "frames/main/step_000050.png", "frames/main/step_000100.png"}));
    EXPECT_EQ(res.videoFrames, 51);  // states 0, 2, ..., 100
    cv::VideoCapture cap(dir + "/video.mp4", cv::CAP_FFMPEG);
    ASSERT_TRUE(cap.isOpened());
    int decoded = 0;
    cv::Mat frame;
    while (cap.read(frame)) {
        EXPECT_EQ(frame.cols, 192);
        EXPECT_EQ(frame.rows, 144);
        ++decoded;
    }
    EXPECT_EQ(decoded, 51);
    EXPECT_NEAR(cap.get(cv::CAP_PROP_FPS), 25.0, 1e-6);
    for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos);
    fs::remove_all(dir);
}

}  // namespace
