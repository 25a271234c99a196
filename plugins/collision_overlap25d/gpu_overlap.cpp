#include "gpu_overlap.h"

#include "gl_context.h"

#include <GL/osmesa.h>
#include "protoplan/util/gl_functions.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>

namespace protoplan::plugins::collision_overlap25d {

OverlapTester::~OverlapTester() = default;
GlContext::~GlContext() = default;

const char* contextKindName(GlContextKind kind) {
    switch (kind) {
        case GlContextKind::Egl: return "egl";
        case GlContextKind::Auto: return "auto";
        case GlContextKind::Osmesa: break;
    }
    return "osmesa";
}

std::optional<GlContextKind> contextKindFromName(const std::string& name) {
    if (name == "osmesa") return GlContextKind::Osmesa;
    if (name == "egl") return GlContextKind::Egl;
    if (name == "auto") return GlContextKind::Auto;
    return std::nullopt;
}

std::string GlContextInfo::describe() const {
    std::string s = api.empty() ? std::string("no context") : api;
    if (!platform.empty()) s += " (" + platform + ")";
    if (!renderer.empty()) s += ", GL_RENDERER \"" + renderer + "\"";
    if (!version.empty()) s += ", GL_VERSION \"" + version + "\"";
    if (!note.empty()) s += "; " + note;
    return s;
}

bool isSoftwareRenderer(const std::string& renderer) {
    std::string r = renderer;
    for (auto& c : r) c = char(std::tolower(static_cast<unsigned char>(c)));
    for (const char* sw : {"llvmpipe", "softpipe", "swrast", "software rasterizer"})
        if (r.find(sw) != std::string::npos) return true;
    return false;
}

namespace {

// Every GL function this file calls, resolved through the context (OSMesaGetProcAddress or
// eglGetProcAddress; never through libGL): the SDK's one GL table.
using Gl = sdk::GlFunctions;

const char* kVs = R"(#version 330 core
layout(location = 0) in vec3 position;
uniform mat4 proj;
void main() { gl_Position = proj * vec4(position, 1.0); })";

// Depth only: no colour output.
const char* kFs = R"(#version 330 core
void main() {})";

// The 2.5D overlap tester on any GlContext: the shaders, the framebuffer and the passes.
class GlOverlapTester final : public OverlapTester {
public:
    explicit GlOverlapTester(std::unique_ptr<GlContext> ctx) : ctx_(std::move(ctx)) {}

    ~GlOverlapTester() override {
        if (!ctx_) return;
        std::string ignored;
        if (gl_.DeleteBuffers && ctx_->makeCurrent(ignored)) {
            if (!queries_.empty()) gl_.DeleteQueries(GLsizei(queries_.size()), queries_.data());
            if (vbo_) gl_.DeleteBuffers(1, &vbo_);
            if (vao_) gl_.DeleteVertexArrays(1, &vao_);
            if (fbo_) gl_.DeleteFramebuffers(1, &fbo_);
            if (depth_) gl_.DeleteRenderbuffers(1, &depth_);
            if (program_) gl_.DeleteProgram(program_);
        }
        ctx_.reset();  // destroys the context
    }

    bool init(int resolution, std::string& error) {
        res_ = resolution;
        const std::string api = ctx_->info.api == "egl" ? "EGL" : "OSMesa";
        std::string why;
        if (!ctx_->makeCurrent(why)) {
            error = why;
            return false;
        }
        std::string missing;
        if (!gl_.load([this](const char* name) { return ctx_->procAddress(name); }, missing)) {
            error = "OpenGL function " + missing + " is not available through " + api + "GetProcAddress";
            if (!ctx_->info.platform.empty()) error += " (" + ctx_->info.platform + ")";
            return false;
        }
        auto str = [&](GLenum e) {
            const GLubyte* s = gl_.GetString(e);
            return s ? std::string(reinterpret_cast<const char*>(s)) : std::string();
        };
        ctx_->info.renderer = str(GL_RENDERER);
        ctx_->info.version = str(GL_VERSION);
        // Every later failure names the context, so that a driver's limits are traceable.
        const std::string on = " (on " + ctx_->info.describe() + ")";
        GLint maxSize = 0;
        gl_.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &maxSize);
        if (maxSize < res_) {
            error = "the OpenGL context allows depth buffers of at most " + std::to_string(maxSize) +
                    " pixels, fewer than the resolution " + std::to_string(res_) + on;
            return false;
        }
        if (!(program_ = buildProgram(error))) {
            error += on;
            return false;
        }
        projLoc_ = gl_.GetUniformLocation(program_, "proj");
        gl_.GenRenderbuffers(1, &depth_);
        gl_.BindRenderbuffer(GL_RENDERBUFFER, depth_);
        gl_.RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, res_, res_);
        gl_.GenFramebuffers(1, &fbo_);
        gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
        gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
        gl_.DrawBuffer(GL_NONE);
        gl_.ReadBuffer(GL_NONE);
        if (gl_.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
            error = "the 32-bit float depth framebuffer for the overlap tests is incomplete" + on;
            return false;
        }
        gl_.GenVertexArrays(1, &vao_);
        gl_.BindVertexArray(vao_);
        gl_.GenBuffers(1, &vbo_);
        gl_.BindBuffer(GL_ARRAY_BUFFER, vbo_);
        gl_.EnableVertexAttribArray(0);
        gl_.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
        if (const GLenum e = gl_.GetError(); e != GL_NO_ERROR) {
            error = "OpenGL error " + std::to_string(e) + " while setting up the overlap tests" + on;
            return false;
        }
        return true;
    }

    int resolution() const override { return res_; }
    const OverlapStats& stats() const override { return stats_; }
    const GlContextInfo& contextInfo() const override { return ctx_->info; }
    void setNote(std::string note) { ctx_->info.note = std::move(note); }

    bool makeCurrent(std::string& error) override {
        if (!ctx_->makeCurrent(error)) return false;
        if (fbo_) {
            // State another user of this context could not have changed, but a fresh make-
            // current resets nothing either: set what the tests rely on every time.
            gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
            gl_.BindVertexArray(vao_);
            gl_.BindBuffer(GL_ARRAY_BUFFER, vbo_);
            gl_.UseProgram(program_);
            gl_.ColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
            gl_.Enable(GL_DEPTH_TEST);
            // Geometry beyond the near and far planes is clamped, never clipped away: a volume
            // reaching past the view box still covers its pixels (see OverlapView).
            gl_.Enable(GL_DEPTH_CLAMP);
            gl_.Enable(GL_SCISSOR_TEST);
            gl_.Disable(GL_CULL_FACE);
            gl_.Disable(GL_BLEND);
            gl_.Disable(GL_MULTISAMPLE);
        }
        return true;
    }

    void upload(const std::vector<float>& xyz) override {
        gl_.BindBuffer(GL_ARRAY_BUFFER, vbo_);
        gl_.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(xyz.size() * sizeof(float)), xyz.data(), GL_STREAM_DRAW);
    }

    bool separated(const OverlapView& view, const Volumes& a, const Volumes& b) override {
        ++stats_.tests;
        ensureQueries(2);
        for (int k : view.axes) {
            if (!setAxis(view, k)) continue;  // (never: the world sizes the pixels) try the others
            pass(true, b, a, k, queries_[0]);
            pass(false, b, a, k, queries_[1]);
            GLuint front = 1, back = 1;
            gl_.GetQueryObjectuiv(queries_[0], GL_QUERY_RESULT, &front);
            gl_.GetQueryObjectuiv(queries_[1], GL_QUERY_RESULT, &back);
            if (front == 0 || back == 0) return true;
        }
        return false;
    }

    std::vector<char> separatedBatch(const std::vector<OverlapView>& views,
                                     const std::vector<std::pair<Volumes, Volumes>>& pairs) override {
        const std::size_t n = pairs.size();
        stats_.tests += static_cast<long long>(n);
        std::vector<char> out(n, 0);
        ensureQueries(2 * n);
        std::vector<char> issued(n, 0);
        for (int round = 0; round < 3; ++round) {
            bool any = false;
            for (std::size_t i = 0; i < n; ++i) {
                issued[i] = 0;
                const int k = views[i].axes[round];
                if (out[i] || !setAxis(views[i], k)) continue;
                pass(true, pairs[i].second, pairs[i].first, k, queries_[2 * i]);
                pass(false, pairs[i].second, pairs[i].first, k, queries_[2 * i + 1]);
                issued[i] = 1;
                any = true;
            }
            if (!any) break;
            for (std::size_t i = 0; i < n; ++i) {
                if (!issued[i]) continue;
                GLuint front = 1, back = 1;
                gl_.GetQueryObjectuiv(queries_[2 * i], GL_QUERY_RESULT, &front);
                gl_.GetQueryObjectuiv(queries_[2 * i + 1], GL_QUERY_RESULT, &back);
                if (front == 0 || back == 0) out[i] = 1;
            }
        }
        return out;
    }

    std::vector<char> separatedEach(const OverlapView& view, const Volumes& all,
                                    const std::vector<Volumes>& each) override {
        stats_.tests += static_cast<long long>(each.size());
        std::vector<char> out(each.size(), 0);
        if (each.empty()) return out;
        const std::size_t n = each.size();
        ensureQueries(6 * n);
        bool used[3] = {false, false, false};
        for (int ai = 0; ai < 3; ++ai) {
            const int k = view.axes[ai];
            if (!setAxis(view, k)) continue;
            used[ai] = true;
            for (int side = 0; side < 2; ++side) {
                const bool front = side == 0;
                drawDepth(front, all.part[k][front ? 0 : 1]);
                gl_.DepthMask(GL_FALSE);
                gl_.DepthFunc(front ? GL_GEQUAL : GL_LEQUAL);
                for (std::size_t i = 0; i < n; ++i) {
                    const GLuint q = queries_[(2 * ai + side) * n + i];
                    ++stats_.queries;
                    gl_.BeginQuery(GL_ANY_SAMPLES_PASSED, q);
                    draw(each[i].part[k][front ? 1 : 0]);
                    gl_.EndQuery(GL_ANY_SAMPLES_PASSED);
                }
            }
        }
        for (int ai = 0; ai < 3; ++ai) {
            if (!used[ai]) continue;
            for (int side = 0; side < 2; ++side)
                for (std::size_t i = 0; i < n; ++i) {
                    GLuint r = 1;
                    gl_.GetQueryObjectuiv(queries_[(2 * ai + side) * n + i], GL_QUERY_RESULT, &r);
                    if (r == 0) out[i] = 1;
                }
        }
        return out;
    }

private:
    GLuint buildProgram(std::string& error) {
        auto compile = [&](GLenum type, const char* src) -> GLuint {
            const GLuint s = gl_.CreateShader(type);
            gl_.ShaderSource(s, 1, &src, nullptr);
            gl_.CompileShader(s);
            GLint ok = 0;
            gl_.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
            if (!ok) {
                char log[1024] = {0};
                gl_.GetShaderInfoLog(s, sizeof log, nullptr, log);
                error = std::string("overlap-test shader does not compile: ") + log;
                gl_.DeleteShader(s);
                return 0;
            }
            return s;
        };
        const GLuint vs = compile(GL_VERTEX_SHADER, kVs);
        if (!vs) return 0;
        const GLuint fs = compile(GL_FRAGMENT_SHADER, kFs);
        if (!fs) {
            gl_.DeleteShader(vs);
            return 0;
        }
        const GLuint p = gl_.CreateProgram();
        gl_.AttachShader(p, vs);
        gl_.AttachShader(p, fs);
        gl_.LinkProgram(p);
        gl_.DeleteShader(vs);
        gl_.DeleteShader(fs);
        GLint ok = 0;
        gl_.GetProgramiv(p, GL_LINK_STATUS, &ok);
        if (!ok) {
            char log[1024] = {0};
            gl_.GetProgramInfoLog(p, sizeof log, nullptr, log);
            error = std::string("overlap-test shaders do not link: ") + log;
            gl_.DeleteProgram(p);
            return 0;
        }
        gl_.UseProgram(p);
        return p;
    }

    void ensureQueries(std::size_t n) {
        if (queries_.size() >= n) return;
        const std::size_t old = queries_.size();
        queries_.resize(n);
        gl_.GenQueries(GLsizei(n - old), queries_.data() + old);
    }

    // Orthographic projection looking along axis k: lateral axes u = k+1, v = k+2 (mod 3)
    // map the box's corner to pixel (0, 0) with square pixels of side view.pixel; depth runs
    // over the box's extent along k widened by depthMargin (near = 0, far = 1).
    bool setAxis(const OverlapView& view, int k) {
        const int u = (k + 1) % 3, v = (k + 2) % 3;
        const double p = view.pixel;
        const double eu = view.box.max[u] - view.box.min[u], ev = view.box.max[v] - view.box.min[v];
        const int w = std::max(1, int(std::ceil(eu / p))), h = std::max(1, int(std::ceil(ev / p)));
        if (w > res_ || h > res_ || !(p > 0)) return false;
        const double near = view.box.min[k] - view.depthMargin, far = view.box.max[k] + view.depthMargin;
        Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
        m(0, u) = 2.0 / (w * p);
        m(0, 3) = -2.0 * view.box.min[u] / (w * p) - 1.0;
        m(1, v) = 2.0 / (h * p);
        m(1, 3) = -2.0 * view.box.min[v] / (h * p) - 1.0;
        m(2, k) = 2.0 / (far - near);
        m(2, 3) = -2.0 * near / (far - near) - 1.0;
        m(3, 3) = 1.0;
        const Eigen::Matrix4f mf = m.cast<float>();
        gl_.UniformMatrix4fv(projLoc_, 1, GL_FALSE, mf.data());
        gl_.Viewport(0, 0, w, h);
        gl_.Scissor(0, 0, w, h);
        return true;
    }

    void draw(const VolumeSet& s) {
        for (const auto& r : s)
            if (r.vertexCount > 0) gl_.DrawArrays(GL_TRIANGLES, r.firstVertex, r.vertexCount);
    }

    // Depth buffer := nearest (front) or farthest (back) depth of `set` per pixel.
    void drawDepth(bool front, const VolumeSet& set) {
        gl_.DepthMask(GL_TRUE);
        gl_.ClearDepth(front ? 1.0 : 0.0);
        gl_.Clear(GL_DEPTH_BUFFER_BIT);
        gl_.DepthFunc(front ? GL_LESS : GL_GREATER);
        draw(set);
    }

    // One side of one axis: B into the depth buffer (its nearest depth for the front test, its
    // farthest for the back test), then a query on A with the test reversed (A's farthest,
    // nearest depth respectively).
    void pass(bool front, const Volumes& b, const Volumes& a, int k, GLuint query) {
        drawDepth(front, b.part[k][front ? 0 : 1]);
        gl_.DepthMask(GL_FALSE);
        gl_.DepthFunc(front ? GL_GEQUAL : GL_LEQUAL);
        ++stats_.queries;
        gl_.BeginQuery(GL_ANY_SAMPLES_PASSED, query);
        draw(a.part[k][front ? 1 : 0]);
        gl_.EndQuery(GL_ANY_SAMPLES_PASSED);
    }

    std::unique_ptr<GlContext> ctx_;
    Gl gl_;
    int res_ = 0;
    GLuint program_ = 0, vao_ = 0, vbo_ = 0, fbo_ = 0, depth_ = 0;
    GLint projLoc_ = -1;
    std::vector<GLuint> queries_;
    OverlapStats stats_;
};

// OSMesa: an off-screen context with a 1x1 default framebuffer (never drawn to: the tester
// renders into its own framebuffer object).
class OsmesaContext final : public GlContext {
public:
    ~OsmesaContext() override {
        if (ctx_) OSMesaDestroyContext(ctx_);
    }

    bool create(int major, int minor, std::string& error) {
        const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                               OSMESA_CONTEXT_MAJOR_VERSION, major, OSMESA_CONTEXT_MINOR_VERSION, minor, 0};
        ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
        if (!ctx_) {
            error = "OSMesa could not create an off-screen core-profile OpenGL " + std::to_string(major) + "." +
                    std::to_string(minor) + " context (is Mesa's libOSMesa with llvmpipe installed?)";
            return false;
        }
        info.api = "osmesa";
        info.platform = "OSMesa off-screen";
        return true;
    }

    bool makeCurrent(std::string& error) override {
        if (!OSMesaMakeCurrent(ctx_, dummy_.data(), GL_UNSIGNED_BYTE, 1, 1)) {
            error = "OSMesa could not make the overlap-test context current";
            return false;
        }
        return true;
    }

    void* procAddress(const char* name) override { return reinterpret_cast<void*>(OSMesaGetProcAddress(name)); }

private:
    OSMesaContext ctx_ = nullptr;
    std::array<unsigned char, 16> dummy_{};  // the 1x1 default framebuffer OSMesa insists on
};

std::unique_ptr<OverlapTester> testerOn(std::unique_ptr<GlContext> ctx, int resolution, std::string& error) {
    auto t = std::make_unique<GlOverlapTester>(std::move(ctx));
    if (!t->init(resolution, error)) return nullptr;
    return t;
}

}  // namespace

std::unique_ptr<OverlapTester> createOsmesaTester(int resolution, int glMajor, int glMinor, std::string& error) {
    auto ctx = std::make_unique<OsmesaContext>();
    if (!ctx->create(glMajor, glMinor, error)) return nullptr;
    return testerOn(std::move(ctx), resolution, error);
}

std::unique_ptr<OverlapTester> createEglTester(int resolution, int glMajor, int glMinor, std::string& error) {
    auto ctx = createEglContext(glMajor, glMinor, error);
    if (!ctx) return nullptr;
    return testerOn(std::move(ctx), resolution, error);
}

std::unique_ptr<OverlapTester> createTester(GlContextKind kind, int resolution, int glMajor, int glMinor,
                                            std::string& error) {
    std::string why;
    switch (kind) {
        case GlContextKind::Osmesa: return createOsmesaTester(resolution, glMajor, glMinor, error);
        case GlContextKind::Egl: return createEglTester(resolution, glMajor, glMinor, error);
        case GlContextKind::Auto: break;
    }
    std::string note;
    if (auto egl = createEglTester(resolution, glMajor, glMinor, why)) {
        const GlContextInfo eglInfo = egl->contextInfo();
        if (!isSoftwareRenderer(eglInfo.renderer)) {
            auto* t = static_cast<GlOverlapTester*>(egl.get());
            t->setNote("auto: EGL has a hardware renderer");
            return egl;
        }
        note = "auto: EGL gave only the software renderer \"" + eglInfo.renderer + "\", using OSMesa";
    } else {
        note = "auto: EGL is not available (" + why + "), using OSMesa";
    }
    std::string osWhy;
    if (auto t = createOsmesaTester(resolution, glMajor, glMinor, osWhy)) {
        static_cast<GlOverlapTester*>(t.get())->setNote(note);
        return t;
    }
    error = note + ", but " + osWhy;
    return nullptr;
}

}  // namespace protoplan::plugins::collision_overlap25d
