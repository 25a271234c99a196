#pragma once

/// @file
/// SHA-256, for content hashes (mesh caches, study provenance). Plain C++, no dependency.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace protoplan::sdk {

/// Incremental SHA-256 (FIPS 180-4). Not thread-safe; one object per hash.
class Sha256 {
public:
    /// A fresh hash (of nothing yet).
    Sha256();
    /// Hashes `size` more bytes from `data` (raw bytes: a struct's padding and byte order
    /// count).
    void update(const void* data, std::size_t size);
    /// Hashes the bytes of `s`.
    void update(std::string_view s) { update(s.data(), s.size()); }
    /// Finishes the hash and returns it as 64 lowercase hex digits. The object is then spent:
    /// a later update() or hexDigest() does not give a SHA-256 of anything (not detected).
    std::string hexDigest();

private:
    void block(const std::uint8_t* p);
    std::array<std::uint32_t, 8> h_;
    std::array<std::uint8_t, 64> buffer_{};
    std::size_t buffered_ = 0;
    std::uint64_t length_ = 0;
};

/// SHA-256 of a byte string, as 64 lowercase hex digits (the study file's provenance hash,
/// cache keys). Thread-safe.
std::string sha256Hex(std::string_view data);

}  // namespace protoplan::sdk
