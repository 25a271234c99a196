#include "overlap25d_world.h"

#include "tri_tri.h"

#include "protoplan/phase_timing.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace protoplan::plugins::collision_overlap25d {
namespace {

using sdk::Aabb;
using sdk::Vec3;

constexpr int kLeafTriangles = 8;     // triangles per leaf of a body's AABB tree
constexpr int kFirstPassClusters = 8;  // clusters per side in the first culling pass

// ---------------------------------------------------------------------------------------
// Per-body geometry: own vertex copy, AABB tree in the mesh frame, pose.

struct Node {
    Aabb box;
    int left = -1, right = -1;  // children (internal nodes); left < 0 for a leaf
    int first = 0, count = 0;   // leaf: triangles order[first, first + count)
};

struct BodyData {
    sdk::Mesh mesh;  // current vertices (mesh frame) and the triangles
    std::vector<Node> nodes;
    std::vector<int> order;
    bool stale = false;
    sdk::Pose pose;
    sdk::Mat3 rot = sdk::Mat3::Identity();

    bool empty() const { return mesh.triangles.empty(); }
    Vec3 world(int vertex) const { return rot * mesh.vertices[vertex] + pose.position; }
    Tri worldTriangle(int t) const {
        const auto& tr = mesh.triangles[t];
        return {world(tr[0]), world(tr[1]), world(tr[2])};
    }
};

Aabb triangleBox(const sdk::Mesh& m, int t) {
    Aabb b;
    for (int k = 0; k < 3; ++k) b.extend(m.vertices[m.triangles[t][k]]);
    return b;
}

void refit(BodyData& b) {
    for (int i = int(b.nodes.size()) - 1; i >= 0; --i) {  // children come after parents
        Node& n = b.nodes[i];
        Aabb box;
        if (n.left < 0) {
            for (int k = 0; k < n.count; ++k) box.extend(triangleBox(b.mesh, b.order[n.first + k]));
        } else {
            box = b.nodes[n.left].box;
            box.extend(b.nodes[n.right].box);
        }
        n.box = box;
    }
    b.stale = false;
}

void buildTree(BodyData& b) {
    const int n = int(b.mesh.triangles.size());
    b.order.resize(n);
    std::iota(b.order.begin(), b.order.end(), 0);
    b.nodes.clear();
    if (n == 0) return;
    std::vector<Vec3> centroid(n);
    for (int t = 0; t < n; ++t) {
        const auto& tr = b.mesh.triangles[t];
        centroid[t] = (b.mesh.vertices[tr[0]] + b.mesh.vertices[tr[1]] + b.mesh.vertices[tr[2]]) / 3.0;
    }
    b.nodes.reserve(std::size_t(2 * (n / kLeafTriangles + 1)));
    std::function<int(int, int)> build = [&](int first, int count) -> int {
        const int idx = int(b.nodes.size());
        b.nodes.emplace_back();
        if (count <= kLeafTriangles) {
            b.nodes[idx].first = first;
            b.nodes[idx].count = count;
            return idx;
        }
        Aabb cb;
        for (int k = 0; k < count; ++k) cb.extend(centroid[b.order[first + k]]);
        int axis = 0;
        cb.extents().maxCoeff(&axis);
        const int half = count / 2;
        std::nth_element(b.order.begin() + first, b.order.begin() + first + half, b.order.begin() + first + count,
                         [&](int x, int y) { return centroid[x][axis] < centroid[y][axis]; });
        const int l = build(first, half);
        const int r = build(first + half, count - half);
        b.nodes[idx].left = l;
        b.nodes[idx].right = r;
        return idx;
    };
    build(0, n);
    refit(b);
}

// Box of `box` (in frame `pose`) in the parent frame, and the inverse.
Aabb toWorld(const BodyData& b, const Aabb& box) {
    Aabb out;
    for (int c = 0; c < 8; ++c) {
        const Vec3 p((c & 1) ? box.max.x() : box.min.x(), (c & 2) ? box.max.y() : box.min.y(),
                     (c & 4) ? box.max.z() : box.min.z());
        out.extend(b.rot * p + b.pose.position);
    }
    return out;
}
Aabb toLocal(const BodyData& b, const Aabb& box) {
    Aabb out;
    for (int c = 0; c < 8; ++c) {
        const Vec3 p((c & 1) ? box.max.x() : box.min.x(), (c & 2) ? box.max.y() : box.min.y(),
                     (c & 4) ? box.max.z() : box.min.z());
        out.extend(b.rot.transpose() * (p - b.pose.position));
    }
    return out;
}

Aabb intersection(const Aabb& a, const Aabb& b) { return {a.min.cwiseMax(b.min), a.max.cwiseMin(b.max)}; }

Aabb toAabb(const TriBox& t) { return {t.min, t.max}; }

// Candidate triangles of `b` whose world boxes meet `query` (a world box), in tree order.
void collect(const BodyData& b, const Aabb& query, std::vector<Tri>& tris, std::vector<TriBox>& boxes) {
    tris.clear();
    boxes.clear();
    if (b.nodes.empty()) return;
    // Grow the local query box so that the rounding of the two transforms cannot lose a
    // triangle that touches it (the world boxes below are exact and decide).
    const Aabb local = toLocal(b, query).grown(1e-12 * (1.0 + query.min.cwiseAbs().cwiseMax(query.max.cwiseAbs()).maxCoeff()));
    int stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Node& n = b.nodes[stack[--top]];
        if (!n.box.overlaps(local)) continue;
        if (n.left < 0) {
            for (int k = 0; k < n.count; ++k) {
                const Tri t = b.worldTriangle(b.order[n.first + k]);
                const TriBox tb = boxOf(t);
                if (query.overlaps(toAabb(tb))) {
                    tris.push_back(t);
                    boxes.push_back(tb);
                }
            }
        } else {
            stack[top++] = n.right;
            stack[top++] = n.left;
        }
    }
}

Aabb unionOf(const std::vector<TriBox>& boxes) {
    Aabb b;
    for (const auto& x : boxes) b.extend(toAabb(x));
    return b;
}

// ---------------------------------------------------------------------------------------
// Grown volumes: closed convex polytopes containing T ⊕ B(rho), as float triangles.

void emit(std::vector<float>& out, const Vec3& p) {
    out.push_back(float(p.x()));
    out.push_back(float(p.y()));
    out.push_back(float(p.z()));
}

// A face of a volume: its triangle and outward unit normal, and how far rounding of its
// vertices (by at most rf) can turn that normal (tau, see Volumes).
struct Face {
    Vec3 v[3];
    Vec3 n;
    double tau;
};

// Appends the faces of V(T), a closed convex polytope containing T ⊕ B(rho): a prism (T offset
// by rho in its plane, extruded by ±rho along its normal) when T's angles are all >= 20
// degrees (the offset vertices then move at most rho / sin(10°) = 5.8 rho), else an oriented
// box (T's bounding rectangle along its longest edge grown by rho, height 2 rho).
void volumeFaces(const Tri& t, double rho, double rf, std::vector<Face>& out) {
    const Vec3 &a = t[0], &b = t[1], &c = t[2];
    const Vec3 n = (b - a).cross(c - a);
    const double la = (b - a).norm(), lb = (c - b).norm(), lc = (a - c).norm();
    const double lmax = std::max({la, lb, lc});
    const double nlen = n.norm();
    Vec3 v[8];
    int nv = 0;
    static const int prismTris[8][3] = {{0, 2, 1}, {3, 4, 5}, {0, 1, 4}, {0, 4, 3}, {1, 2, 5}, {1, 5, 4}, {2, 0, 3}, {2, 3, 5}};
    static const int boxTris[12][3] = {{0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}, {0, 4, 5}, {0, 5, 1},
                                       {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}};
    const int(*faces)[3] = nullptr;
    int nf = 0;
    // Angles at a, b, c all >= 20 degrees: cos <= cos(20 deg).
    constexpr double kCosMin = 0.9396926207859084;
    auto angleOk = [&](const Vec3& p, const Vec3& q, const Vec3& r) {
        const Vec3 u = q - p, w = r - p;
        const double lu = u.norm(), lw = w.norm();
        return lu > 0 && lw > 0 && u.dot(w) <= kCosMin * lu * lw;
    };
    if (nlen > 1e-12 * lmax * lmax && angleOk(a, b, c) && angleOk(b, c, a) && angleOk(c, a, b)) {
        const Vec3 nh = n / nlen;
        const Vec3 mab = (b - a).cross(nh).normalized(), mbc = (c - b).cross(nh).normalized(),
                   mca = (a - c).cross(nh).normalized();  // outward in-plane edge normals
        // Offset vertex: where the two edges through it, moved out by rho, meet.
        auto offset = [&](const Vec3& p, const Vec3& m1, const Vec3& m2) {
            return Vec3(p + rho * (m1 + m2) / (1.0 + m1.dot(m2)));
        };
        const Vec3 q[3] = {offset(a, mca, mab), offset(b, mab, mbc), offset(c, mbc, mca)};
        for (int i = 0; i < 3; ++i) {
            v[i] = q[i] - rho * nh;
            v[i + 3] = q[i] + rho * nh;
        }
        nv = 6;
        faces = prismTris;
        nf = 8;
    } else {
        // Oriented box: axes along the longest edge, the normal and their cross product.
        Vec3 e1 = Vec3::UnitX();
        if (lmax > 0) e1 = (la == lmax ? Vec3(b - a) : lb == lmax ? Vec3(c - b) : Vec3(a - c)) / lmax;
        Vec3 nn = nlen > 1e-12 * lmax * lmax ? Vec3(n / nlen) : Vec3::Zero();
        if (nn.squaredNorm() == 0 || std::abs(nn.dot(e1)) > 1e-6)
            nn = e1.cross(std::abs(e1.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).normalized();
        nn = (nn - nn.dot(e1) * e1).normalized();
        const Vec3 e2 = nn.cross(e1);
        const Vec3 ax[3] = {e1, e2, nn};
        double lo[3], hi[3];
        for (int k = 0; k < 3; ++k) {
            const double p0 = ax[k].dot(a), p1 = ax[k].dot(b), p2 = ax[k].dot(c);
            lo[k] = std::min({p0, p1, p2}) - rho;
            hi[k] = std::max({p0, p1, p2}) + rho;
        }
        for (int i = 0; i < 8; ++i)
            v[i] = ((i & 1) ? hi[0] : lo[0]) * e1 + ((i & 2) ? hi[1] : lo[1]) * e2 + ((i & 4) ? hi[2] : lo[2]) * nn;
        nv = 8;
        faces = boxTris;
        nf = 12;
    }
    Vec3 centroid = Vec3::Zero();
    for (int i = 0; i < nv; ++i) centroid += v[i];
    centroid /= double(nv);
    for (int f = 0; f < nf; ++f) {
        Face face;
        for (int k = 0; k < 3; ++k) face.v[k] = v[faces[f][k]];
        const Vec3 cr = (face.v[1] - face.v[0]).cross(face.v[2] - face.v[0]);
        const double area2 = cr.norm();
        const double longest = std::max({(face.v[1] - face.v[0]).norm(), (face.v[2] - face.v[1]).norm(),
                                         (face.v[0] - face.v[2]).norm()});
        face.n = area2 > 0 ? Vec3(cr / area2) : Vec3::UnitZ();
        if (face.n.dot((face.v[0] + face.v[1] + face.v[2]) / 3.0 - centroid) < 0) face.n = -face.n;
        // Moving each vertex by at most rf turns the normal by at most about 2 rf / (smallest
        // altitude) = 2 rf longest / area2; twice that, and never below 1e-3.
        const double altitude = longest > 0 ? area2 / longest : 0;
        face.tau = altitude > 0 ? std::max(1e-3, 4 * rf / altitude) : 2.0;  // degenerate: in both
        out.push_back(face);
    }
}

// ---------------------------------------------------------------------------------------
// Sets of candidate triangles: index ranges.

struct Range {
    int begin, end;
};
using Set = std::vector<Range>;

long long sizeOf(const Set& s) {
    long long n = 0;
    for (const auto& r : s) n += r.end - r.begin;
    return n;
}

// Two halves of about equal triangle count (the order is spatially coherent).
std::pair<Set, Set> halves(const Set& s) {
    const long long half = sizeOf(s) / 2;
    Set a, b;
    long long seen = 0;
    for (const auto& r : s) {
        const long long len = r.end - r.begin;
        if (seen + len <= half) {
            a.push_back(r);
        } else if (seen >= half) {
            b.push_back(r);
        } else {
            const int cut = r.begin + int(half - seen);
            a.push_back({r.begin, cut});
            b.push_back({cut, r.end});
        }
        seen += len;
    }
    return {a, b};
}

// ---------------------------------------------------------------------------------------

class Overlap25dWorld final : public sdk::CollisionWorld, public sdk::PhaseTiming {
public:
    Overlap25dWorld(const sdk::SceneModel& model, const Overlap25dOptions& options, std::unique_ptr<OverlapTester> gpu)
        : sdk::CollisionWorld(model), options_(options), gpu_(std::move(gpu)) {
        if (gpu_) stats_.gl = gpu_->contextInfo();
        bodies_.resize(model.bodies.size());
        for (std::size_t i = 0; i < model.bodies.size(); ++i) {
            if (model.bodies[i].mesh) bodies_[i].mesh = *model.bodies[i].mesh;
            buildTree(bodies_[i]);
        }
        doUpdate(model.initialPoses());
    }

    sdk::CollisionCapabilities capabilities() const override {
        return {sdk::CollisionAccuracy::Conservative, false, options_.containment, true};
    }

    // The seed's split of a collision test: refitting deformed meshes, the 2.5D overlap
    // culling (occlusion queries) and the exact stage (sweep-and-prune, triangle pairs,
    // containment).
    std::vector<std::pair<std::string, double>> phaseSeconds() const override {
        return {{"refit", refitSeconds_}, {"overlap_2_5d", cullSeconds_}, {"exact", exactSeconds_}};
    }

    const Overlap25dStats& statistics() const {
        if (gpu_) {
            stats_.gpuTests = gpu_->stats().tests;
            stats_.gpuQueries = gpu_->stats().queries;
        }
        return stats_;
    }

protected:
    void doUpdate(std::span<const sdk::Pose> poses) override {
        for (std::size_t i = 0; i < poses.size(); ++i) place(int(i), poses[i]);
    }
    void doUpdateBody(int body, const sdk::Pose& pose) override { place(body, pose); }
    void doUpdateVertices(int body, std::span<const Vec3> vertices) override {
        auto& b = bodies_[body];
        std::copy(vertices.begin(), vertices.end(), b.mesh.vertices.begin());
        b.stale = true;  // refitted on the next query that needs it
    }

    void doCollide(const sdk::CollisionRequest& request, sdk::CollisionResult& result) override {
        const auto& pairs = request.pairs.empty() ? model().collisionPairs : request.pairs;
        for (const auto& [a, b] : pairs)
            if (testPair(a, b, request, result) && request.stopAtFirst) return;
    }

    void doDistance(const sdk::DistanceRequest&, sdk::DistanceResult&) override {
        throw std::logic_error("collision backend \"overlap25d\" does not support distance queries "
                               "(capabilities().distance is false)");
    }

private:
    void place(int i, const sdk::Pose& pose) {
        bodies_[i].pose = pose;
        bodies_[i].rot = pose.orientation.normalized().toRotationMatrix();
    }

    BodyData& ready(int i) {
        if (bodies_[i].stale) {
            const auto t0 = Clock::now();
            refit(bodies_[i]);
            refitSeconds_ += seconds(t0);
        }
        return bodies_[i];
    }
    using Clock = std::chrono::steady_clock;
    static double seconds(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

    Aabb worldBox(const BodyData& b) const { return b.nodes.empty() ? Aabb{} : toWorld(b, b.nodes[0].box); }

    static double tolerance(const Aabb& a, const Aabb& b) {
        const double mag = std::max({a.min.cwiseAbs().maxCoeff(), a.max.cwiseAbs().maxCoeff(), b.min.cwiseAbs().maxCoeff(),
                                     b.max.cwiseAbs().maxCoeff()});
        const double ext = std::max(a.extents().maxCoeff(), b.extents().maxCoeff());
        return 1e-12 * (mag + ext);
    }

    bool testPair(int ia, int ib, const sdk::CollisionRequest& request, sdk::CollisionResult& result) {
        BodyData& A = ready(ia);
        BodyData& B = ready(ib);
        if (A.empty() || B.empty()) return false;
        const Aabb wa = worldBox(A), wb = worldBox(B);
        const double eps = tolerance(wa, wb);
        if (!wa.grown(eps).overlaps(wb)) return false;
        ++stats_.pairTests;

        collect(B, wa.grown(eps), tb_, bb_);
        if (!tb_.empty()) {
            const Aabb boxB = unionOf(bb_);
            collect(A, boxB.grown(eps), ta_, ba_);
            if (!ta_.empty()) {
                // Trim B's candidates to A's (exact) candidate box.
                const Aabb boxA = unionOf(ba_).grown(eps);
                std::size_t k = 0;
                for (std::size_t j = 0; j < tb_.size(); ++j)
                    if (boxA.overlaps(toAabb(bb_[j]))) {
                        tb_[k] = tb_[j];
                        bb_[k] = bb_[j];
                        ++k;
                    }
                tb_.resize(k);
                bb_.resize(k);
            }
            if (!ta_.empty() && !tb_.empty() && surfaceContacts(ia, ib, eps, request, result)) return true;
        }
        if (!options_.containment || !request.containment) return false;
        sdk::Contact c;
        const auto t0 = Clock::now();
        const bool contained = containedContact(ia, ib, wa, wb, c);
        exactSeconds_ += seconds(t0);
        if (contained) {
            result.collidingPairs.emplace_back(ia, ib);
            if (request.computeContacts && request.maxContactsPerPair > 0) result.contacts.push_back(c);
            return true;
        }
        return false;
    }

    // Culling (GPU, when worth it) and the exact stage over ta_/tb_. True when they collide.
    bool surfaceContacts(int ia, int ib, double eps, const sdk::CollisionRequest& request, sdk::CollisionResult& result) {
        const int na = int(ta_.size()), nb = int(tb_.size());
        pcs_.clear();
        const long long candidates = (long long)na * nb;
        if (gpu_ && candidates > options_.cullMinPairs && gpuReady()) {
            ++stats_.culledPairs;
            stats_.candidatePairs += candidates;
            const auto t0 = Clock::now();
            cull(eps);
            cullSeconds_ += seconds(t0);
            for (const auto& [sa, sb] : pcs_) stats_.pcsPairs += sizeOf(sa) * sizeOf(sb);
        } else {
            pcs_.push_back({Set{{0, na}}, Set{{0, nb}}});
        }
        hits_.clear();
        const auto exact0 = Clock::now();
        struct AddTime {
            double& to;
            Clock::time_point t0;
            ~AddTime() { to += seconds(t0); }
        } addExact{exactSeconds_, exact0};
        const bool wantAll = request.computeContacts && request.maxContactsPerPair > 0;
        for (const auto& [sa, sb] : pcs_) {
            subA_.clear();
            subB_.clear();
            idxA_.clear();
            idxB_.clear();
            for (const auto& r : sa)
                for (int i = r.begin; i < r.end; ++i) subA_.push_back(ba_[i]), idxA_.push_back(i);
            for (const auto& r : sb)
                for (int j = r.begin; j < r.end; ++j) subB_.push_back(bb_[j]), idxB_.push_back(j);
            const bool stop = sweepAndPrune(subA_, subB_, eps, [&](int i, int j) {
                ++stats_.triTests;
                if (!trianglesOverlap(ta_[idxA_[i]], tb_[idxB_[j]], eps)) return false;
                hits_.emplace_back(idxA_[i], idxB_[j]);
                return !wantAll;
            });
            if (stop) break;
        }
        if (hits_.empty()) return false;
        result.collidingPairs.emplace_back(ia, ib);
        if (wantAll) {
            contacts_.clear();
            for (const auto& [i, j] : hits_) {
                const TriContact tc = triangleContact(ta_[i], tb_[j]);
                sdk::Contact c;
                c.bodyA = ia;
                c.bodyB = ib;
                c.point = tc.point;
                c.normal = tc.normal;
                c.depth = tc.depth;
                contacts_.push_back(c);
            }
            // The deepest first; ties in the (deterministic) order found.
            const std::size_t keep = std::min<std::size_t>(contacts_.size(), std::size_t(request.maxContactsPerPair));
            std::stable_sort(contacts_.begin(), contacts_.end(),
                             [](const sdk::Contact& x, const sdk::Contact& y) { return x.depth > y.depth; });
            result.contacts.insert(result.contacts.end(), contacts_.begin(), contacts_.begin() + long(keep));
        }
        return true;
    }

    bool gpuReady() {
        std::string why;
        if (gpu_->makeCurrent(why)) return true;
        // Without the context the exact stage alone still answers (only more slowly).
        return false;
    }

    // ---- GPU culling ------------------------------------------------------------------

    Aabb setBox(const Set& s, const std::vector<TriBox>& boxes) const {
        Aabb b;
        for (const auto& r : s)
            for (int i = r.begin; i < r.end; ++i) b.extend(toAabb(boxes[i]));
        return b;
    }

    using Offsets = std::array<std::array<std::vector<int>, 2>, 3>;  // [axis][near, far][triangle]

    static Volumes volumes(const Set& s, const Offsets& off) {
        Volumes v;
        for (int k = 0; k < 3; ++k)
            for (int c = 0; c < 2; ++c) {
                const auto& o = off[k][c];
                auto& part = v.part[k][c];
                part.reserve(s.size());
                for (const auto& r : s) part.push_back({o[r.begin], o[r.end] - o[r.begin]});
            }
        return v;
    }

    // View for sets with boxes ba, bb (world): their common region relative to origin_.
    OverlapView view(const Aabb& ba, const Aabb& bb) const {
        OverlapView v;
        const Aabb common = intersection(ba, bb.grown(eps_));
        v.box = {common.min - origin_, common.max - origin_};
        v.pixel = pixel_;
        v.depthMargin = 2 * rho_;
        // Most promising axis first: where the common part is thinnest relative to the sets.
        double score[3];
        for (int k = 0; k < 3; ++k) {
            const double thin = std::min(ba.extents()[k], bb.extents()[k]);
            score[k] = thin > 0 ? common.extents()[k] / thin : 1.0;
        }
        std::sort(v.axes, v.axes + 3, [&](int x, int y) { return score[x] < score[y]; });
        return v;
    }

    void cull(double eps) {
        const int na = int(ta_.size()), nb = int(tb_.size());
        eps_ = eps;
        const Aabb boxA = unionOf(ba_), boxB = unionOf(bb_);
        const Aabb i0 = intersection(boxA, boxB.grown(eps));
        origin_ = i0.center();
        const double scale = std::max(boxA.extents().maxCoeff(), boxB.extents().maxCoeff());
        const double extent = std::max(i0.extents().maxCoeff(), 1e-9 * scale + eps);
        const int res = gpu_->resolution();
        pixel_ = extent * (1 + 1e-6) / res;
        const double rho0 = std::sqrt(3.0) / 2 * pixel_ + eps;
        // Bound on the distance of any volume vertex from the origin, for the float rounding.
        double far = 0, diam = 0;
        for (const auto* tris : {&ta_, &tb_})
            for (const auto& t : *tris) {
                for (const auto& p : t) far = std::max(far, (p - origin_).norm());
                diam = std::max({diam, (t[1] - t[0]).norm(), (t[2] - t[1]).norm(), (t[0] - t[2]).norm()});
            }
        rho_ = rho0 + 1e-6 * (far + diam + 8 * rho0);

        // Faces of every volume (relative to the origin), then six runs of the vertex buffer:
        // per axis the faces that can face the viewer and those that can face away.
        const double rf = rho_ - rho0;
        auto faces = [&](const std::vector<Tri>& tris, std::vector<Face>& out, std::vector<int>& start) {
            out.clear();
            start.assign(tris.size() + 1, 0);
            for (std::size_t i = 0; i < tris.size(); ++i) {
                start[i] = int(out.size());
                const Tri rel = {tris[i][0] - origin_, tris[i][1] - origin_, tris[i][2] - origin_};
                volumeFaces(rel, rho_, rf, out);
            }
            start[tris.size()] = int(out.size());
        };
        faces(ta_, facesA_, faceStartA_);
        faces(tb_, facesB_, faceStartB_);
        xyz_.clear();
        int vertices = 0;
        auto emitRun = [&](const std::vector<Face>& fs, const std::vector<int>& start, std::vector<int>& off, int k, int c) {
            const std::size_t n = start.size() - 1;
            off.assign(n + 1, 0);
            for (std::size_t i = 0; i < n; ++i) {
                off[i] = vertices;
                for (int f = start[i]; f < start[i + 1]; ++f) {
                    const Face& face = fs[f];
                    const bool take = c == 0 ? face.n[k] <= face.tau : face.n[k] >= -face.tau;
                    if (!take) continue;
                    for (const auto& p : face.v) emit(xyz_, p);
                    vertices += 3;
                }
            }
            off[n] = vertices;
        };
        for (int k = 0; k < 3; ++k)
            for (int c = 0; c < 2; ++c) {
                emitRun(facesA_, faceStartA_, offA_[k][c], k, c);
                emitRun(facesB_, faceStartB_, offB_[k][c], k, c);
            }
        gpu_->upload(xyz_);

        // First pass: R-PCS = clusters of A not separated from all of B; O-PCS = clusters of
        // B not separated from the R-PCS.
        auto clusters = [](int n) {
            std::vector<Set> out;
            const int size = std::max(4, (n + kFirstPassClusters - 1) / kFirstPassClusters);
            for (int s = 0; s < n; s += size) out.push_back(Set{{s, std::min(n, s + size)}});
            return out;
        };
        auto firstPass = [&](const std::vector<Set>& parts, const std::vector<TriBox>& partBoxes,
                             const Offsets& partOff, const Set& other, const std::vector<TriBox>& otherBoxes,
                             const Offsets& otherOff, bool partsAreA) {
            const Aabb ob = setBox(other, otherBoxes);
            std::vector<Set> maybe;
            std::vector<Volumes> vols;
            for (const auto& s : parts) {
                const Aabb pb = setBox(s, partBoxes);
                if (pb.grown(eps_).overlaps(ob)) {
                    maybe.push_back(s);
                    vols.push_back(volumes(s, partOff));
                }
            }
            Set kept;
            if (maybe.empty()) return kept;
            const Aabb pbAll = [&] {
                Aabb b;
                for (const auto& s : maybe) b.extend(setBox(s, partBoxes));
                return b;
            }();
            // The tester's query set is the first argument of separated(A, B); the order of
            // the two does not matter for the result (front of one = behind the other).
            const OverlapView v = partsAreA ? view(pbAll, ob) : view(ob, pbAll);
            const auto sep = gpu_->separatedEach(v, volumes(other, otherOff), vols);
            for (std::size_t i = 0; i < maybe.size(); ++i)
                if (!sep[i]) kept.insert(kept.end(), maybe[i].begin(), maybe[i].end());
            return kept;
        };
        const Set allA{{0, na}}, allB{{0, nb}};
        const Set rpcs = firstPass(clusters(na), ba_, offA_, allB, bb_, offB_, true);
        if (rpcs.empty()) return;
        const Set opcs = firstPass(clusters(nb), bb_, offB_, rpcs, ba_, offA_, false);
        if (opcs.empty()) return;
        recurse(rpcs, opcs);
    }

    void recurse(const Set& sa, const Set& sb) {
        const long long na = sizeOf(sa), nb = sizeOf(sb);
        if (na * nb <= options_.leafPairs) {
            pcs_.push_back({sa, sb});
            return;
        }
        std::vector<Set> as, bs;
        if (na > 1) {
            auto [x, y] = halves(sa);
            as = {x, y};
        } else {
            as = {sa};
        }
        if (nb > 1) {
            auto [x, y] = halves(sb);
            bs = {x, y};
        } else {
            bs = {sb};
        }
        // Box tests first; the pairings left are tested on the GPU together.
        std::vector<std::pair<int, int>> open, gpuPairs;
        std::vector<OverlapView> views;
        std::vector<std::pair<Volumes, Volumes>> sets;
        for (int i = 0; i < int(as.size()); ++i)
            for (int j = 0; j < int(bs.size()); ++j) {
                const Aabb ba = setBox(as[i], ba_), bb = setBox(bs[j], bb_);
                if (!ba.grown(eps_).overlaps(bb)) continue;
                gpuPairs.emplace_back(i, j);
                views.push_back(view(ba, bb));
                sets.emplace_back(volumes(as[i], offA_), volumes(bs[j], offB_));
            }
        if (!gpuPairs.empty()) {
            const auto sep = gpu_->separatedBatch(views, sets);
            for (std::size_t k = 0; k < gpuPairs.size(); ++k)
                if (!sep[k]) open.push_back(gpuPairs[k]);
        }
        const int total = int(as.size() * bs.size());
        const int separatedCount = total - int(open.size());
        // The seed's rule: fewer than two of the four pairings separated (none of two) ends
        // the recursion; the sets go to the exact stage as they are.
        if ((total == 4 && separatedCount < 2) || (total < 4 && separatedCount < 1)) {
            pcs_.push_back({sa, sb});
            return;
        }
        for (const auto& [i, j] : open) recurse(as[i], bs[j]);
    }

    // ---- containment -----------------------------------------------------------------

    // One body wholly inside the other: no surfaces meet (the caller checked), and a vertex of
    // the inner body lies inside the outer closed mesh (then all of the inner body does, or it
    // is no longer one closed piece: either way the solids overlap).
    bool containedContact(int a, int b, const Aabb& wa, const Aabb& wb, sdk::Contact& c) {
        for (int pass = 0; pass < 2; ++pass) {
            const int inner = pass == 0 ? a : b;
            const int outer = pass == 0 ? b : a;
            if (!model().bodies[outer].closed || model().bodies[outer].hollow) continue;  // a hollow body's inside is free space
            const BodyData& in = bodies_[inner];
            const BodyData& out = bodies_[outer];
            const Vec3 v = in.pose.transformPoint(in.mesh.vertices.front());
            if (!(pass == 0 ? wb : wa).overlaps(Aabb{v, v})) continue;
            const Vec3 local = out.pose.inverseTransformPoint(v);
            if (!sdk::containsPoint(out.mesh, local)) continue;
            const Vec3 surface = out.pose.transformPoint(sdk::closestSurfacePoint(out.mesh, local));
            c.bodyA = a;
            c.bodyB = b;
            c.point = v;
            c.depth = (surface - v).norm();
            const Vec3 away = c.depth > 0 ? Vec3((surface - v) / c.depth) : Vec3::UnitZ();
            c.normal = inner == a ? Vec3(-away) : away;
            return true;
        }
        return false;
    }

    Overlap25dOptions options_;
    std::unique_ptr<OverlapTester> gpu_;
    std::vector<BodyData> bodies_;
    mutable Overlap25dStats stats_;
    double refitSeconds_ = 0, cullSeconds_ = 0, exactSeconds_ = 0;

    // Scratch of the pair being tested.
    std::vector<Tri> ta_, tb_;
    std::vector<TriBox> ba_, bb_, subA_, subB_;
    std::vector<int> idxA_, idxB_, faceStartA_, faceStartB_;
    Offsets offA_, offB_;
    std::vector<Face> facesA_, facesB_;
    std::vector<std::pair<Set, Set>> pcs_;
    std::vector<std::pair<int, int>> hits_;
    std::vector<sdk::Contact> contacts_;
    std::vector<float> xyz_;
    Vec3 origin_ = Vec3::Zero();
    double pixel_ = 0, rho_ = 0, eps_ = 0;
};

}  // namespace

std::unique_ptr<sdk::CollisionWorld> makeOverlap25dWorld(const sdk::SceneModel& model,
                                                         const Overlap25dOptions& options,
                                                         const TesterFactory& factory, sdk::Diagnostics& diag) {
    std::string error;
    auto gpu = factory ? factory(options.resolution, error)
                       : createTester(options.context, options.resolution, 3, 3, error);
    if (!gpu) {
        diag.error("", std::string("overlap25d: cannot create the off-screen OpenGL context for the 2.5D overlap tests "
                                   "(context \"") +
                           contextKindName(options.context) + "\"): " +
                           (error.empty() ? std::string("unknown reason") : error));
        return nullptr;
    }
    return std::make_unique<Overlap25dWorld>(model, options, std::move(gpu));
}

const Overlap25dStats* overlap25dStats(const sdk::CollisionWorld& world) {
    const auto* w = dynamic_cast<const Overlap25dWorld*>(&world);
    return w ? &w->statistics() : nullptr;
}

}  // namespace protoplan::plugins::collision_overlap25d
