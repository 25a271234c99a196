#include "render/pictures.h"

#include "protoplan/params.h"

namespace protoplan::app {
namespace {

sdk::Vec3 vec(const nlohmann::json& j, const sdk::Vec3& d) {
    auto v = sdk::vec3FromJson(j);
    return v ? *v : d;
}

}  // namespace

PictureOutputs pictureOutputs(const nlohmann::json& o) {
    PictureOutputs p;
    auto& s = p.settings;
    if (o.contains("size")) {
        s.width = o["size"][0].get<int>();
        s.height = o["size"][1].get<int>();
    }
    s.samples = o.value("antialiasing", 4);
    if (o.contains("background")) {
        const sdk::Vec3 b = vec(o["background"], sdk::Vec3(1, 1, 1));
        s.background = {float(b.x()), float(b.y()), float(b.z()), 1};
    }
    s.grid = o.value("grid", true);
    s.traces = o.value("traces", true);
    s.guides = o.value("guides", true);
    s.contacts = o.value("contacts", true);
    for (const auto& v : o.value("views", nlohmann::json::array())) {
        Camera c;
        c.name = v.at("name").get<std::string>();
        c.eye = vec(v.at("eye"), c.eye);
        c.target = vec(v.at("target"), c.target);
        c.up = vec(v.value("up", nlohmann::json{0, 0, 1}), sdk::Vec3::UnitZ());
        c.fovDeg = v.value("fov_deg", 40.0);
        s.views.push_back(c);
    }
    const auto& f = o.value("frames", nlohmann::json(false));
    p.frames = f.is_object() || (f.is_boolean() && f.get<bool>());
    if (f.is_object()) p.every = f.value("every", std::int64_t(100));
    const auto& v = o.value("video", nlohmann::json(false));
    p.video = v.is_object() || (v.is_boolean() && v.get<bool>());
    if (v.is_object()) {
        p.fps = v.value("fps", 30.0);
        p.speed = v.value("speed", 1.0);
        p.videoView = v.value("view", std::string());
    }
    return p;
}

nlohmann::json pictureJson(const PictureResult& r) {
    nlohmann::json j = {{"frames", r.frames}, {"frame_steps", r.frameSteps}, {"keyframes", r.keyframes},
                        {"setup_ms", r.setupSeconds * 1e3}, {"render_ms", r.renderSeconds * 1e3}, {"encode_ms", r.encodeSeconds * 1e3}, {"images_rendered", r.rendered},
                        {"wait_after_planning_ms", r.waitSeconds * 1e3}, {"reframed_after_run", r.reframed}};
    if (!r.viewpoint.empty()) j["viewpoint"] = r.viewpoint;
    if (!r.video.empty()) {
        j["video"] = r.video;
        j["codec"] = r.codec;
        j["video_frames"] = r.videoFrames;
        j["video_frames_left_out_still"] = r.videoStillSkipped;
    }
    if (!r.error.empty()) j["render_error"] = r.error;
    return j;
}

}  // namespace protoplan::app
