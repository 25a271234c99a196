#pragma once

// The GPU half of the "overlap25d" backend: 2.5D overlap tests between two sets of closed
// volumes with occlusion queries, on an OSMesa off-screen OpenGL context (llvmpipe) or an EGL
// context without a window (a GPU's driver where there is one; Mesa's llvmpipe otherwise).
// Both run the same shaders and passes (gpu_overlap.cpp); only the context differs.
//
// A 2.5D overlap test along a view axis k (orthographic) renders set B into the depth buffer
// and then set A with the depth test reversed inside an occlusion query:
//   front: depth cleared to 1, B drawn with LESS (buffer = nearest B depth per pixel), A drawn
//          with GEQUAL, no depth writes; no sample passes  <=>  at every pixel every fragment
//          of A lies strictly in front of every fragment of B;
//   back:  the same with the depth cleared to 0, GREATER and LEQUAL (A strictly behind B).
// Either outcome on any of the axes x, y, z means a height field separates A from B along k.
// Each pass draws only the faces that can hold the depth it needs (see Volumes).
// Why this is conservative for volumes that contain the original triangles grown by
// rho >= sqrt(3) p / 2 is argued in overlap25d_world.h; this file only renders.

#include "protoplan/geometry.h"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace protoplan::plugins::collision_overlap25d {

/// A run of volume triangles in the uploaded buffer (in vertices: 3 per triangle).
struct VolumeRange {
    int firstVertex = 0;
    int vertexCount = 0;
};
using VolumeSet = std::vector<VolumeRange>;

/// The faces of a set of volumes as the passes need them: part[k][0] holds the faces that can
/// face a viewer looking along +k (outward normal n with n_k <= tau) and part[k][1] those
/// that can face away (n_k >= -tau), tau a small bound on how far rounding can turn a face
/// (faces close to edge-on are in both). The nearest depth of a closed volume at a pixel is
/// where the ray enters it, through a face of part[k][0]; the farthest where it leaves,
/// through part[k][1]; drawing only those halves the geometry of every pass.
struct Volumes {
    VolumeSet part[3][2];
};

/// The region and pixel grid of one test, in the coordinates of the uploaded vertices.
struct OverlapView {
    /// Every common point of the two sets lies in this box; it becomes the viewport (lateral
    /// axes) and, widened by `depthMargin`, the near and far planes (view axis).
    sdk::Aabb box;
    /// Pixel side p (the same on every axis); the box's lateral extents must not exceed
    /// resolution() * p (the world chooses p so that they never do).
    double pixel = 0;
    double depthMargin = 0;
    /// Axes in the order to try (the most promising first).
    int axes[3] = {0, 1, 2};
};

/// Which OpenGL context a tester renders on.
enum class GlContextKind {
    Osmesa,  ///< OSMesa off-screen context (Mesa's llvmpipe), the default
    Egl,     ///< EGL display without a window (libEGL.so.1 loaded at run time)
    Auto     ///< EGL when its renderer is not a software rasteriser, else OSMesa
};

/// "osmesa", "egl", "auto".
const char* contextKindName(GlContextKind kind);
/// The kind named by "osmesa", "egl" or "auto"; nothing for any other string.
std::optional<GlContextKind> contextKindFromName(const std::string& name);

/// What a tester renders on, for statistics, benchmarks and messages.
struct GlContextInfo {
    std::string api;       ///< "osmesa" or "egl"
    std::string platform;  ///< how the context was obtained (EGL: the display's platform and device)
    std::string renderer;  ///< GL_RENDERER
    std::string version;   ///< GL_VERSION
    std::string note;      ///< "auto" only: why this context was chosen
    /// "egl (EGL_EXT_platform_device, device 0), GL_RENDERER \"...\", GL_VERSION \"...\"".
    std::string describe() const;
};

/// True for Mesa's software rasterisers (llvmpipe, softpipe, swrast) by their GL_RENDERER.
bool isSoftwareRenderer(const std::string& renderer);

struct OverlapStats {
    long long tests = 0;    ///< separated() calls and entries of separatedEach()
    long long queries = 0;  ///< occlusion queries issued
};

class OverlapTester {
public:
    virtual ~OverlapTester();
    /// Side of the square depth buffer in pixels.
    virtual int resolution() const = 0;
    /// Makes the context current on this thread (another OpenGL user, such as the renderer's
    /// OSMesa context or another tester, may have made its own current in between). False with
    /// a reason when it cannot.
    virtual bool makeCurrent(std::string& error) = 0;
    /// Replaces the vertex buffer: xyz triplets, three vertices per triangle.
    virtual void upload(const std::vector<float>& xyz) = 0;
    /// True when A is proven to lie wholly in front of or behind B along one of the axes.
    virtual bool separated(const OverlapView& view, const Volumes& a, const Volumes& b) = 0;
    /// separated() for several pairs of sets at once: the pairs still open are tested on their
    /// next axis together, with one wait for the query results per round (at most three).
    virtual std::vector<char> separatedBatch(const std::vector<OverlapView>& views,
                                             const std::vector<std::pair<Volumes, Volumes>>& pairs) = 0;
    /// For each set in `each`, separated(view, each[i], all); `all` is rendered once per axis
    /// and side, and each set costs one occlusion query there (the first culling pass).
    virtual std::vector<char> separatedEach(const OverlapView& view, const Volumes& all,
                                            const std::vector<Volumes>& each) = 0;
    virtual const OverlapStats& stats() const = 0;
    /// The context rendered on (GL_RENDERER, GL_VERSION as the context reports them).
    virtual const GlContextInfo& contextInfo() const = 0;
};

/// Creates the OSMesa context (core profile, at least glMajor.glMinor; 3.3 has everything
/// used: occlusion queries, ANY_SAMPLES_PASSED, depth clamping, 32-bit float depth), loads
/// the GL functions through OSMesaGetProcAddress, compiles the shaders and creates the
/// resolution x resolution depth framebuffer. Null with a reason in `error` on failure.
std::unique_ptr<OverlapTester> createOsmesaTester(int resolution, int glMajor, int glMinor, std::string& error);

/// The same tester on an EGL context without a window: libEGL.so.1 is loaded at run time
/// (dlopen; nothing links libEGL, libGL or libOpenGL), the display is the first EGL device
/// that is not Mesa's software device (EGL_EXT_platform_device, else that one), then
/// EGL_MESA_platform_surfaceless, then eglGetDisplay(EGL_DEFAULT_DISPLAY); the context is a
/// core-profile one of at least glMajor.glMinor, current with EGL_NO_SURFACE
/// (EGL_KHR_surfaceless_context), rendering into the tester's own framebuffer; GL functions
/// come from eglGetProcAddress. Null with a precise reason (library missing, the EGL error of
/// each display tried, context creation) on failure.
std::unique_ptr<OverlapTester> createEglTester(int resolution, int glMajor, int glMinor, std::string& error);

/// createOsmesaTester or createEglTester by `kind`; Auto creates the EGL tester and keeps it
/// when its GL_RENDERER is not a software rasteriser, else (also when EGL fails) creates the
/// OSMesa one; contextInfo().note then says why (on failure, `error` gives both reasons).
std::unique_ptr<OverlapTester> createTester(GlContextKind kind, int resolution, int glMajor, int glMinor,
                                            std::string& error);

}  // namespace protoplan::plugins::collision_overlap25d
