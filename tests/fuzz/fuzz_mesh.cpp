// STL and OBJ through the assimp importer, then the host's checks of what it returned: the
// first byte picks the extension (even: .stl, odd: .obj), the rest is the file.
#include "fuzz_importer.h"
#include "assimp_importer.h"

#include "protoplan/mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    static const protoplan::plugins::importer_assimp::AssimpImporterProvider provider;
    protoplan::sdk::ImportRequest req;
    req.file = protoplan::fuzz::inputFile(data[0] % 2 ? "mesh.obj" : "mesh.stl", data + 1, size - 1);
    auto importer = provider.create(protoplan::sdk::ParamValues());
    const auto r = importer->import(req);
    if (r.status == protoplan::sdk::ImportStatus::Loaded)
        for (const auto& b : r.scene.bodies) {
            // What the compiler does next with a mesh.
            (void)protoplan::sdk::contentHash(b.mesh);
            (void)protoplan::sdk::isClosed(b.mesh);
            (void)protoplan::sdk::massProperties(b.mesh, 1.0);
        }
    return 0;
}
