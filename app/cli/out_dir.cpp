#include "cli/out_dir.h"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <regex>
#include <sys/stat.h>
#include <unistd.h>

namespace protoplan::app::cli {

std::string prepareOutputDirectory(const std::string& dir) {
    namespace fs = std::filesystem;
    const std::string shown = "--out \"" + dir + "\"";
    struct stat st {};
    if (::stat(dir.c_str(), &st) == 0) {
        if (!S_ISDIR(st.st_mode))
            return shown + " exists and is not a folder" + (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode) ? " (a device)" : "") +
                   "; the outputs need a folder";
    } else {
        std::error_code ec;
        fs::create_directories(dir, ec);
        if (ec) return shown + " cannot be created: " + ec.message();
    }
    std::string probe = (fs::path(dir) / ".protoplan-write-test-XXXXXX").string();
    const int fd = ::mkstemp(probe.data());
    if (fd < 0) return shown + " is not writable: " + std::strerror(errno);
    ::close(fd);
    ::unlink(probe.c_str());
    // Temporaries of an earlier run that was killed (the atomic writes' fallback names, the
    // video's folder): only those of the outputs' own names.
    static const std::regex stale(R"(^\.(metrics\.json|trajectory\.json|trajectory\.csv|series\.json|report\.html|run\.log|video\.mp4)\.tmp-[A-Za-z0-9]{6}$|^\.metrics\.json\.tmp-signal$)");
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
        const std::string name = e.path().filename().string();
        if (!std::regex_match(name, stale)) continue;
        struct stat es {};
        if (::lstat(e.path().c_str(), &es) != 0 || es.st_uid != ::geteuid()) continue;
        std::error_code rm;
        if (S_ISDIR(es.st_mode)) fs::remove_all(e.path(), rm);
        else if (S_ISREG(es.st_mode)) fs::remove(e.path(), rm);
    }
    return {};
}

}  // namespace protoplan::app::cli
