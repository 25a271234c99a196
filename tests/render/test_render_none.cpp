// A build without OSMesa: the renderer links, and every render request fails with one clear
// message (this test links the stand-in backend, whatever the build uses).
#include "render/frames.h"
#include "render/renderer.h"
#include "protoplan/testing/scene_builders.h"

#include <gtest/gtest.h>

namespace {

using namespace protoplan;
using namespace protoplan::app;

TEST(RenderWithoutOsmesa, EveryRequestFailsWithOneMessage) {
    EXPECT_FALSE(Renderer::available());
    std::string error;
    EXPECT_EQ(Renderer::create(64, 64, 1, error), nullptr);
    EXPECT_EQ(error, kNoRendererMessage);
    sdk::SceneModel m;
    m.bodies.push_back(protoplan::testing::makeTestBody("b", sdk::makeBox({1, 1, 1}), {}, true));
    Trajectory t;
    t.bodies = {"b"};
    t.states.emplace_back();
    t.states.back().poses = {sdk::Pose{}};
    PictureOutputs o;
    o.frames = true;
    o.video = true;
    const PictureResult r = renderPictures(m, t, o, "/nonexistent/never/written");
    EXPECT_EQ(r.error, kNoRendererMessage);
    EXPECT_TRUE(r.frames.empty());
    EXPECT_TRUE(r.video.empty());
    EXPECT_EQ(std::string(kNoRendererMessage).rfind("rendering is not available: this protoplan was built without OSMesa", 0), 0u);
}

}  // namespace
