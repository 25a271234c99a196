#pragma once

// Shared by the libFuzzer targets (README.md here): a private scratch folder per process and
// the input written into it as a file of a given name, for the readers that take files.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace protoplan::fuzz {

inline const std::filesystem::path& scratch() {
    static const std::filesystem::path dir = [] {
        auto d = std::filesystem::temp_directory_path() / ("protoplan_fuzz_" + std::to_string(::getpid()));
        std::filesystem::create_directories(d);
        return d;
    }();
    return dir;
}

/// Writes the input to scratch()/name and returns that path.
inline std::string inputFile(const std::string& name, const std::uint8_t* data, std::size_t size) {
    const auto p = scratch() / name;
    std::ofstream(p, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), std::streamsize(size));
    return p.string();
}

}  // namespace protoplan::fuzz
