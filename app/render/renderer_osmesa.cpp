// OSMesa off-screen renderer: core-profile GL 3.3, flat-shaded meshes with two directional
// lights, lines and round point markers, multisampled into a framebuffer object and resolved.
#include "render/renderer.h"

#include "protoplan/util/gl_functions.h"

#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>

namespace protoplan::app {
namespace {

// Every GL function this file calls, resolved through OSMesa (the SDK's one GL table).
using Gl = sdk::GlFunctions;

using Mat4 = Eigen::Matrix4f;

Mat4 lookAt(const sdk::Vec3& eye, const sdk::Vec3& target, const sdk::Vec3& upIn) {
    const Eigen::Vector3f f = (target - eye).normalized().cast<float>();
    Eigen::Vector3f up = upIn.normalized().cast<float>();
    if (std::abs(f.dot(up)) > 0.999f) up = std::abs(f.z()) < 0.9f ? Eigen::Vector3f::UnitZ() : Eigen::Vector3f::UnitY();
    const Eigen::Vector3f s = f.cross(up).normalized(), u = s.cross(f);
    Mat4 m = Mat4::Identity();
    m.block<1, 3>(0, 0) = s.transpose();
    m.block<1, 3>(1, 0) = u.transpose();
    m.block<1, 3>(2, 0) = -f.transpose();
    const Eigen::Vector3f e = eye.cast<float>();
    m(0, 3) = -s.dot(e);
    m(1, 3) = -u.dot(e);
    m(2, 3) = f.dot(e);
    return m;
}

Mat4 perspective(double fovDeg, double aspect, double n, double f) {
    const float t = float(1.0 / std::tan(fovDeg * M_PI / 360.0));
    Mat4 m = Mat4::Zero();
    m(0, 0) = t / float(aspect);
    m(1, 1) = t;
    m(2, 2) = float(-(f + n) / (f - n));
    m(2, 3) = float(-2 * f * n / (f - n));
    m(3, 2) = -1;
    return m;
}

const char* kMeshVs = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
uniform mat4 model, viewProj;
uniform mat3 normalMatrix;
out vec3 n;
void main() { n = normalMatrix * normal; gl_Position = viewProj * model * vec4(position, 1.0); })";

const char* kMeshFs = R"(#version 330 core
in vec3 n;
uniform vec4 color;
uniform vec3 lightA, lightB, viewDir;
uniform float specular, shininess;
out vec4 frag;
void main() {
  vec3 nn = normalize(n);
  if (dot(nn, viewDir) > 0.0) nn = -nn;  // meshes may be open or wound either way: light both sides
  float d = 0.62 * max(dot(nn, -lightA), 0.0) + 0.28 * max(dot(nn, -lightB), 0.0);
  vec3 h = normalize(-lightA - viewDir);
  float s = specular * pow(max(dot(nn, h), 0.0), shininess);
  frag = vec4(color.rgb * (0.30 + d) + vec3(s), color.a);
})";

const char* kFlatVs = R"(#version 330 core
layout(location = 0) in vec3 position;
uniform mat4 viewProj;
uniform float pointSize;
void main() { gl_Position = viewProj * vec4(position, 1.0); gl_PointSize = pointSize; })";

const char* kFlatFs = R"(#version 330 core
uniform vec4 color;
uniform int round;
out vec4 frag;
void main() {
  if (round == 1 && length(gl_PointCoord - vec2(0.5)) > 0.5) discard;
  frag = color;
})";

class OsmesaRenderer final : public Renderer {
public:
    OsmesaRenderer() = default;
    ~OsmesaRenderer() override {
        if (ctx_) {
            OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, w_, h_);
            for (auto& [mesh, buf] : meshes_) {
                gl_.DeleteBuffers(1, &buf.vbo);
                gl_.DeleteVertexArrays(1, &buf.vao);
            }
            if (lineVbo_) gl_.DeleteBuffers(1, &lineVbo_);
            if (lineVao_) gl_.DeleteVertexArrays(1, &lineVao_);
            if (fbo_) gl_.DeleteFramebuffers(1, &fbo_);
            if (resolveFbo_) gl_.DeleteFramebuffers(1, &resolveFbo_);
            if (resolveColor_) gl_.DeleteRenderbuffers(1, &resolveColor_);
            if (stillFbo_) gl_.DeleteFramebuffers(1, &stillFbo_);
            if (stillColor_) gl_.DeleteRenderbuffers(1, &stillColor_);
            if (stillDepth_) gl_.DeleteRenderbuffers(1, &stillDepth_);
            if (color_) gl_.DeleteRenderbuffers(1, &color_);
            if (depth_) gl_.DeleteRenderbuffers(1, &depth_);
            OSMesaDestroyContext(ctx_);
        }
    }

    bool init(int w, int h, int samples, std::string& error) {
        w_ = w;
        h_ = h;
        const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                               OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
        ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
        if (!ctx_) {
            error = "OSMesa could not create a core-profile OpenGL 3.3 context";
            return false;
        }
        buffer_.assign(std::size_t(w) * h * 4, 0);
        if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, w, h)) {
            error = "OSMesa could not make its context current";
            return false;
        }
        OSMesaPixelStore(OSMESA_Y_UP, 0);  // rows top to bottom
        std::string missing;
        if (!gl_.load([](const char* name) { return OSMesaGetProcAddress(name); }, missing)) {
            error = "OpenGL function " + missing + " is not available through OSMesa";
            return false;
        }
        if (!(meshProgram_ = program(kMeshVs, kMeshFs, error)) || !(flatProgram_ = program(kFlatVs, kFlatFs, error)))
            return false;
        GLint maxSamples = 0;
        gl_.GetIntegerv(GL_MAX_SAMPLES, &maxSamples);
        samples_ = std::max(1, std::min(samples, int(maxSamples)));
        // The frame's target and the layer of still objects: colour and depth, multisampled.
        if (!target(fbo_, color_, depth_, "the multisampled framebuffer", error)) return false;
        if (!target(stillFbo_, stillColor_, stillDepth_, "the framebuffer of still objects", error)) return false;
        // The single-sampled target the samples are resolved into before they are read back.
        gl_.GenFramebuffers(1, &resolveFbo_);
        gl_.BindFramebuffer(GL_FRAMEBUFFER, resolveFbo_);
        gl_.GenRenderbuffers(1, &resolveColor_);
        gl_.BindRenderbuffer(GL_RENDERBUFFER, resolveColor_);
        gl_.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w_, h_);
        gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolveColor_);
        if (gl_.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
            error = "the resolve framebuffer is incomplete";
            return false;
        }
        gl_.GenVertexArrays(1, &lineVao_);
        gl_.GenBuffers(1, &lineVbo_);
        return true;
    }

    bool render(const RenderScene& scene, const Camera& cam, Image& out, std::string& error) override {
        if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, w_, h_)) {
            error = "OSMesa could not make its context current";
            return false;
        }
        // Near and far planes from the scene's extent as seen from the eye.
        double far = 1e-3, near = 1e30;
        for (const auto& o : scene.objects) {
            const sdk::Aabb b = sdk::bounds(*scene.meshes[o.mesh]).transformed(o.pose);
            const double r = 0.5 * b.extents().norm(), d = (b.center() - cam.eye).norm();
            far = std::max(far, d + r);
            near = std::min(near, d - r);
        }
        for (const auto& l : scene.lines)
            for (const auto& p : l.points) far = std::max(far, (p - cam.eye).norm());
        far *= 1.05;
        near = std::max(cam.nearPlane > 0 ? cam.nearPlane : near * 0.95, far * 1e-4);
        if (cam.farPlane > 0) far = cam.farPlane;
        const Mat4 viewProj = perspective(cam.fovDeg, double(w_) / h_, near, far) * lookAt(cam.eye, cam.target, cam.up);
        const Eigen::Vector3f viewDir = (cam.target - cam.eye).normalized().cast<float>();

        gl_.Viewport(0, 0, w_, h_);
        gl_.Enable(GL_DEPTH_TEST);
        gl_.Disable(GL_CULL_FACE);
        gl_.Enable(GL_PROGRAM_POINT_SIZE);
        // Objects that are the same in every frame are drawn once into a layer of their own
        // (colour and depth) and copied in for the next frames with the same camera.
        // (Frames of one camera share their clip planes — setClipPlanes() — or the key changes.)
        gl_.ClearColor(scene.background[0], scene.background[1], scene.background[2], 1);
        if (std::any_of(scene.objects.begin(), scene.objects.end(), [](const RenderObject& o) { return o.still; })) {
            const std::size_t key = stillKey(scene, cam, viewProj);
            if (key != stillKey_) {
                gl_.BindFramebuffer(GL_FRAMEBUFFER, stillFbo_);
                gl_.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
                drawMeshes(scene, viewProj, viewDir, true);
                stillKey_ = key;
            }
            gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, stillFbo_);
            gl_.BindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo_);
            gl_.BlitFramebuffer(0, 0, w_, h_, 0, 0, w_, h_, GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT, GL_NEAREST);
            gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
        } else {
            gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
            gl_.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        }
        drawMeshes(scene, viewProj, viewDir, false);
        drawOverlays(scene, viewProj);
        drawTransparent(scene, viewProj, viewDir, cam.eye);
        // Resolve the samples into a single-sampled framebuffer and read it back as RGB: a
        // blit into OSMesa's own buffer took three times as long on llvmpipe (docs/benchmarks.md).
        // (A renderbuffer made with one sample is still multisampled: it is resolved too.)
        gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
        gl_.BindFramebuffer(GL_DRAW_FRAMEBUFFER, resolveFbo_);
        gl_.BlitFramebuffer(0, 0, w_, h_, 0, 0, w_, h_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
        gl_.BindFramebuffer(GL_FRAMEBUFFER, resolveFbo_);
        rows_.resize(std::size_t(w_) * h_ * 3);
        gl_.PixelStorei(GL_PACK_ALIGNMENT, 1);
        gl_.ReadPixels(0, 0, w_, h_, GL_RGB, GL_UNSIGNED_BYTE, rows_.data());
        gl_.BindFramebuffer(GL_FRAMEBUFFER, 0);
        if (const GLenum e = gl_.GetError(); e != GL_NO_ERROR) {
            error = "OpenGL error " + std::to_string(e) + " while rendering";
            return false;
        }
        out.width = w_;
        out.height = h_;
        out.rgb.resize(rows_.size());
        // GL's rows run bottom to top; the image's top to bottom.
        const std::size_t row = std::size_t(w_) * 3;
        for (int y = 0; y < h_; ++y) std::memcpy(&out.rgb[std::size_t(y) * row], &rows_[std::size_t(h_ - 1 - y) * row], row);
        return true;
    }

private:
    // The opaque meshes whose `still` flag equals `still`.
    void drawMeshes(const RenderScene& scene, const Mat4& viewProj, const Eigen::Vector3f& viewDir, bool still) {
        beginMeshes(viewProj, viewDir);
        for (const auto& o : scene.objects)
            if (o.still == still && o.color[3] >= 1) drawObject(scene, o);
        gl_.Disable(GL_POLYGON_OFFSET_FILL);
    }

    // See-through meshes, farthest first, blended over everything drawn before them.
    void drawTransparent(const RenderScene& scene, const Mat4& viewProj, const Eigen::Vector3f& viewDir,
                         const sdk::Vec3& eye) {
        std::vector<std::pair<double, const RenderObject*>> order;
        for (const auto& o : scene.objects)
            if (o.color[3] < 1) order.emplace_back(-(o.pose.position - eye).squaredNorm(), &o);
        if (order.empty()) return;
        std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
        beginMeshes(viewProj, viewDir);
        // Each object shows its nearest surface only (a depth pass first), as CAD viewers do:
        // its hidden walls and triangle order do not show through.
        gl_.BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
        gl_.DepthFunc(GL_LEQUAL);
        for (const auto& [d, o] : order) {
            gl_.ColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
            drawObject(scene, *o);
            gl_.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
            gl_.Enable(GL_BLEND);
            drawObject(scene, *o);
            gl_.Disable(GL_BLEND);
        }
        gl_.DepthFunc(GL_LESS);
        gl_.Disable(GL_POLYGON_OFFSET_FILL);
    }

    void beginMeshes(const Mat4& viewProj, const Eigen::Vector3f& viewDir) {
        gl_.UseProgram(meshProgram_);
        const Eigen::Vector3f la = Eigen::Vector3f(-0.35f, 0.45f, -0.82f).normalized();
        const Eigen::Vector3f lb = Eigen::Vector3f(0.6f, -0.3f, -0.4f).normalized();
        gl_.UniformMatrix4fv(loc(meshProgram_, "viewProj"), 1, GL_FALSE, viewProj.data());
        gl_.Uniform3fv(loc(meshProgram_, "lightA"), 1, la.data());
        gl_.Uniform3fv(loc(meshProgram_, "lightB"), 1, lb.data());
        gl_.Uniform3fv(loc(meshProgram_, "viewDir"), 1, viewDir.data());
        gl_.Enable(GL_POLYGON_OFFSET_FILL);
        gl_.PolygonOffset(1.0f, 1.0f);  // lines drawn on surfaces stay visible
    }

    void drawObject(const RenderScene& scene, const RenderObject& o) {
        const MeshBuffers& mb = upload(scene.meshes[o.mesh]);
        Mat4 model = Mat4::Identity();
        const Eigen::Matrix3f r = o.pose.orientation.toRotationMatrix().cast<float>();
        model.block<3, 3>(0, 0) = r;
        model.block<3, 1>(0, 3) = o.pose.position.cast<float>();
        gl_.UniformMatrix4fv(loc(meshProgram_, "model"), 1, GL_FALSE, model.data());
        gl_.UniformMatrix3fv(loc(meshProgram_, "normalMatrix"), 1, GL_FALSE, r.data());
        gl_.Uniform4fv(loc(meshProgram_, "color"), 1, o.color.data());
        gl_.Uniform1f(loc(meshProgram_, "specular"), o.specular);
        gl_.Uniform1f(loc(meshProgram_, "shininess"), o.shininess);
        gl_.BindVertexArray(mb.vao);
        gl_.DrawArrays(GL_TRIANGLES, 0, mb.count);
    }

    void drawOverlays(const RenderScene& scene, const Mat4& viewProj) {
        gl_.UseProgram(flatProgram_);
        gl_.UniformMatrix4fv(loc(flatProgram_, "viewProj"), 1, GL_FALSE, viewProj.data());
        gl_.Uniform1i(loc(flatProgram_, "round"), 0);
        gl_.Uniform1f(loc(flatProgram_, "pointSize"), 1.0f);
        for (const auto& l : scene.lines) drawPoints(l.points, l.color, l.strip ? GL_LINE_STRIP : GL_LINES);
        gl_.Uniform1i(loc(flatProgram_, "round"), 1);
        for (const auto& m : scene.markers) {
            gl_.Uniform1f(loc(flatProgram_, "pointSize"), m.size);
            drawPoints(m.points, m.color, GL_POINTS);
        }
    }

    // Identifies what the still layer shows: the camera, the background and every still object.
    std::size_t stillKey(const RenderScene& scene, const Camera&, const Mat4& viewProj) {
        std::size_t h = 1469598103934665603ull;
        auto mix = [&](const void* p, std::size_t n) {
            const auto* b = static_cast<const unsigned char*>(p);
            for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
        };
        mix(viewProj.data(), sizeof(float) * 16);
        mix(scene.background.data(), sizeof(float) * 4);
        for (const auto& o : scene.objects) {
            if (!o.still) continue;
            const void* m = scene.meshes[o.mesh].get();
            mix(&m, sizeof m);
            mix(o.pose.position.data(), sizeof(double) * 3);
            mix(o.pose.orientation.coeffs().data(), sizeof(double) * 4);
            mix(o.color.data(), sizeof(float) * 4);
            mix(&o.specular, sizeof(float));
            mix(&o.shininess, sizeof(float));
        }
        return h == 0 ? 1 : h;
    }

    bool target(GLuint& fbo, GLuint& color, GLuint& depth, const char* what, std::string& error) {
        gl_.GenFramebuffers(1, &fbo);
        gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo);
        gl_.GenRenderbuffers(1, &color);
        gl_.BindRenderbuffer(GL_RENDERBUFFER, color);
        gl_.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_RGBA8, w_, h_);
        gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
        gl_.GenRenderbuffers(1, &depth);
        gl_.BindRenderbuffer(GL_RENDERBUFFER, depth);
        gl_.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_DEPTH_COMPONENT24, w_, h_);
        gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
        if (gl_.CheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE) return true;
        error = std::string(what) + " is incomplete";
        return false;
    }

    struct MeshBuffers {
        GLuint vao = 0, vbo = 0;
        GLsizei count = 0;
    };

    GLint loc(GLuint p, const char* name) { return gl_.GetUniformLocation(p, name); }

    GLuint shader(GLenum type, const char* src, std::string& error) {
        const GLuint s = gl_.CreateShader(type);
        gl_.ShaderSource(s, 1, &src, nullptr);
        gl_.CompileShader(s);
        GLint ok = 0;
        gl_.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
        if (!ok) {
            char log[2048] = {0};
            gl_.GetShaderInfoLog(s, sizeof log, nullptr, log);
            error = std::string("shader compilation failed: ") + log;
            return 0;
        }
        return s;
    }

    GLuint program(const char* vs, const char* fs, std::string& error) {
        const GLuint v = shader(GL_VERTEX_SHADER, vs, error);
        const GLuint f = v ? shader(GL_FRAGMENT_SHADER, fs, error) : 0;
        if (!v || !f) return 0;
        const GLuint p = gl_.CreateProgram();
        gl_.AttachShader(p, v);
        gl_.AttachShader(p, f);
        gl_.LinkProgram(p);
        GLint ok = 0;
        gl_.GetProgramiv(p, GL_LINK_STATUS, &ok);
        gl_.DeleteShader(v);
        gl_.DeleteShader(f);
        if (!ok) {
            char log[2048] = {0};
            gl_.GetProgramInfoLog(p, sizeof log, nullptr, log);
            error = std::string("shader linking failed: ") + log;
            return 0;
        }
        return p;
    }

    // Flat shading: every triangle its own three vertices with the face normal.
    const MeshBuffers& upload(const std::shared_ptr<const sdk::Mesh>& mesh) {
        auto it = meshes_.find(mesh.get());
        if (it != meshes_.end()) return it->second;
        std::vector<float> data;
        data.reserve(mesh->triangles.size() * 18);
        for (const auto& t : mesh->triangles) {
            const sdk::Vec3 &a = mesh->vertices[t[0]], &b = mesh->vertices[t[1]], &c = mesh->vertices[t[2]];
            sdk::Vec3 n = (b - a).cross(c - a);
            n = n.norm() > 0 ? sdk::Vec3(n.normalized()) : sdk::Vec3::UnitZ();
            for (const sdk::Vec3* p : {&a, &b, &c})
                for (double x : {p->x(), p->y(), p->z(), n.x(), n.y(), n.z()}) data.push_back(float(x));
        }
        MeshBuffers mb;
        gl_.GenVertexArrays(1, &mb.vao);
        gl_.BindVertexArray(mb.vao);
        gl_.GenBuffers(1, &mb.vbo);
        gl_.BindBuffer(GL_ARRAY_BUFFER, mb.vbo);
        gl_.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.size() * sizeof(float)), data.data(), GL_STATIC_DRAW);
        gl_.EnableVertexAttribArray(0);
        gl_.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
        gl_.EnableVertexAttribArray(1);
        gl_.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
        mb.count = GLsizei(mesh->triangles.size() * 3);
        keepAlive_.push_back(mesh);
        return meshes_.emplace(mesh.get(), mb).first->second;
    }

    void drawPoints(const std::vector<sdk::Vec3>& pts, const Rgba& color, GLenum mode) {
        if (pts.empty()) return;
        std::vector<float> data;
        data.reserve(pts.size() * 3);
        for (const auto& p : pts)
            for (double x : {p.x(), p.y(), p.z()}) data.push_back(float(x));
        gl_.BindVertexArray(lineVao_);
        gl_.BindBuffer(GL_ARRAY_BUFFER, lineVbo_);
        gl_.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.size() * sizeof(float)), data.data(), GL_STREAM_DRAW);
        gl_.EnableVertexAttribArray(0);
        gl_.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
        gl_.Uniform4fv(loc(flatProgram_, "color"), 1, color.data());
        gl_.DrawArrays(mode, 0, GLsizei(pts.size()));
    }

    Gl gl_;
    OSMesaContext ctx_ = nullptr;
    std::vector<std::uint8_t> buffer_;
    int w_ = 0, h_ = 0, samples_ = 1;
    GLuint meshProgram_ = 0, flatProgram_ = 0, fbo_ = 0, color_ = 0, depth_ = 0, lineVao_ = 0, lineVbo_ = 0;
    GLuint stillFbo_ = 0, stillColor_ = 0, stillDepth_ = 0, resolveFbo_ = 0, resolveColor_ = 0;
    std::vector<std::uint8_t> rows_;  ///< read back, bottom row first
    std::size_t stillKey_ = 0;
    std::map<const sdk::Mesh*, MeshBuffers> meshes_;
    std::vector<std::shared_ptr<const sdk::Mesh>> keepAlive_;
};

}  // namespace

std::unique_ptr<Renderer> Renderer::create(int width, int height, int samples, std::string& error) {
    if (width < 1 || height < 1 || width > 8192 || height > 8192) {
        error = "image size " + std::to_string(width) + "x" + std::to_string(height) + " is outside 1..8192";
        return nullptr;
    }
    auto r = std::make_unique<OsmesaRenderer>();
    if (!r->init(width, height, samples, error)) return nullptr;
    return r;
}

bool Renderer::available() { return true; }

}  // namespace protoplan::app
