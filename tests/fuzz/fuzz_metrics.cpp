// `protoplan report` on a run folder whose metrics.json is the input (up to a NUL byte; what
// follows it is series.json).
#include "fuzz_support.h"
#include "report/html_report.h"

#include <cstring>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    namespace fs = std::filesystem;
    static const fs::path dir = protoplan::fuzz::scratch() / "run";
    fs::create_directories(dir / "frames" / "main");
    const auto* nul = static_cast<const std::uint8_t*>(std::memchr(data, 0, size));
    const std::size_t metrics = nul ? std::size_t(nul - data) : size;
    std::ofstream(dir / "metrics.json", std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), std::streamsize(metrics));
    std::error_code ec;
    fs::remove(dir / "series.json", ec);
    if (nul)
        std::ofstream(dir / "series.json", std::ios::binary | std::ios::trunc)
            .write(reinterpret_cast<const char*>(nul + 1), std::streamsize(size - metrics - 1));
    (void)protoplan::app::writeReport(dir.string());
    return 0;
}
