#pragma once

// One importer on the input as a file of the given name (its extension chooses the format).

#include "fuzz_support.h"

#include "protoplan/importer.h"

namespace protoplan::fuzz {

inline void importAs(const sdk::ImporterProvider& provider, const std::string& name, const std::uint8_t* data, std::size_t size) {
    sdk::ImportRequest req;
    req.file = inputFile(name, data, size);
    req.searchRoots = {scratch()};
    // Nested imports (a world's meshes) come back as "not handled": only this reader is fuzzed.
    req.importNested = [](const sdk::ImportRequest&) { return sdk::ImportResult{}; };
    auto importer = provider.create(sdk::ParamValues());
    if (importer->canImport(req)) (void)importer->import(req);
}

}  // namespace protoplan::fuzz
