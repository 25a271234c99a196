#include "assimp_importer.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace protoplan::plugins::importer_assimp {
namespace {

std::string lowerExtension(const std::filesystem::path& p) {
    std::string ext = p.extension().string();
    if (!ext.empty() && ext[0] == '.') ext.erase(0, 1);
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext;
}

sdk::Mat3 toMatrix(const aiMatrix4x4& m) {
    sdk::Mat3 r;
    r << m.a1, m.a2, m.a3, m.b1, m.b2, m.b3, m.c1, m.c2, m.c3;
    return r;
}

void collect(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, sdk::Mesh& out) {
    const aiMatrix4x4 world = parent * node->mTransformation;
    const sdk::Mat3 linear = toMatrix(world);
    const sdk::Vec3 offset(world.a4, world.b4, world.c4);
    const bool flips = linear.determinant() < 0;
    for (unsigned i = 0; i < node->mNumMeshes; ++i) {
        const aiMesh* mesh = scene->mMeshes[node->mMeshes[i]];
        const auto base = std::int32_t(out.vertices.size());
        for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
            const aiVector3D& p = mesh->mVertices[v];
            out.vertices.push_back(linear * sdk::Vec3(p.x, p.y, p.z) + offset);
        }
        for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
            const aiFace& face = mesh->mFaces[f];
            if (face.mNumIndices != 3) continue;  // points and lines carry no surface
            std::array<std::int32_t, 3> t{base + std::int32_t(face.mIndices[0]),
                                          base + std::int32_t(face.mIndices[1]),
                                          base + std::int32_t(face.mIndices[2])};
            if (flips) std::swap(t[1], t[2]);
            out.triangles.push_back(t);
        }
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c) collect(scene, node->mChildren[c], world, out);
}

}  // namespace

bool AssimpImporter::canImport(const sdk::ImportRequest& request) const {
    const std::string ext = lowerExtension(request.file);
    if (ext.empty()) return false;
    Assimp::Importer importer;
    return importer.IsExtensionSupported("." + ext);
}

sdk::ImportResult AssimpImporter::import(const sdk::ImportRequest& request) const {
    sdk::ImportResult result;
    const std::string file = request.file.string();
    if (!canImport(request)) {
        result.status = sdk::ImportStatus::NotHandled;
        return result;
    }
    std::error_code ec;
    if (!std::filesystem::is_regular_file(request.file, ec)) {
        result.status = sdk::ImportStatus::NotFound;
        result.diagnostics.error("", "mesh file \"" + file + "\" does not exist");
        return result;
    }
    Assimp::Importer importer;
    // Points and lines are dropped at read time; only triangles describe a surface.
    importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
    // Collada coordinates as written: assimp would turn a Z_UP file to its own Y-up, while
    // every format here gets the study's up_axis (and a URDF's DAE meshes are in link frames).
    importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
    const aiScene* scene =
        importer.ReadFile(file, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                    aiProcess_SortByPType | aiProcess_ValidateDataStructure);
    if (!scene) {
        std::string why = importer.GetErrorString();
        if (why.empty()) why = "unknown assimp error";
        result.status = sdk::ImportStatus::Error;
        result.diagnostics.error("", "mesh file \"" + file + "\" could not be read by assimp: " + why);
        return result;
    }
    if (!scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
        result.status = sdk::ImportStatus::Error;
        result.diagnostics.error("", "mesh file \"" + file +
                                         "\" is incomplete (assimp read no usable scene)");
        return result;
    }
    sdk::Mesh mesh;
    collect(scene, scene->mRootNode, aiMatrix4x4(), mesh);
    // Before welding: a NaN vertex compares equal to every other and would vanish into one.
    for (const auto& v : mesh.vertices)
        if (!v.allFinite()) {
            result.status = sdk::ImportStatus::Error;
            result.diagnostics.error("", "mesh file \"" + file +
                                             "\" has vertices that are not finite numbers");
            return result;
        }
    mesh = sdk::weldVertices(mesh);
    if (mesh.triangles.empty()) {
        result.status = sdk::ImportStatus::Error;
        result.diagnostics.error("", "mesh file \"" + file + "\" contains no triangles");
        return result;
    }
    sdk::Pose up;
    if (request.upAxis == sdk::UpAxis::Y)
        up.orientation = sdk::Quat(Eigen::AngleAxisd(M_PI / 2, sdk::Vec3::UnitX()));
    sdk::ImportedBody body;
    body.name = request.file.stem().string();
    body.mesh = sdk::transformed(mesh, up, request.scale);
    result.scene.bodies.push_back(std::move(body));
    result.status = sdk::ImportStatus::Loaded;
    return result;
}

sdk::ProviderInfo AssimpImporterProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "assimp";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "triangle meshes through assimp (OBJ, STL, PLY, DAE, glTF/GLB, ...), merged "
                "into one body, with unit scale and up axis";
    i.capabilities = {"obj", "stl", "ply", "dae", "gltf", "glb"};
    return i;
}

std::unique_ptr<sdk::Importer> AssimpImporterProvider::create(const sdk::ParamValues&) const {
    return std::make_unique<AssimpImporter>();
}

}  // namespace protoplan::plugins::importer_assimp
