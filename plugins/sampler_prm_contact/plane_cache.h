#pragma once

// The planes of an obstacle mesh, cached on disk beside the distance fields
// (sdk::cacheDirectory()/planes/), keyed by the mesh's content hash and the plane options: a
// scene's planes are clustered once, not on every run. A cache that cannot be read or written
// costs only time.

#include "contact_roadmap.h"

namespace protoplan::plugins::sampler_prm_contact {

/// extractPlanes(mesh, o), from the cache when it holds them; `fromCache` says which.
std::vector<Plane> cachedPlanes(const sdk::Mesh& mesh, const PlaneOptions& o, bool* fromCache = nullptr);

}  // namespace protoplan::plugins::sampler_prm_contact
