#include "protoplan/util/io.h"

#include "protoplan/util/hash.h"
#include "protoplan/util/json_text.h"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <dirent.h>
#include <fcntl.h>
#include <filesystem>
#include <pwd.h>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

namespace protoplan::sdk {
namespace {

std::atomic<bool> gCacheEnabled{true};

// Six characters for a temporary name, different for every call of the process.
std::string randomSuffix() {
    static std::atomic<std::uint64_t> counter{0};
    std::uint64_t x = std::uint64_t(std::chrono::steady_clock::now().time_since_epoch().count()) ^
                      (std::uint64_t(::getpid()) << 32) ^ (counter.fetch_add(1) * 0x9e3779b97f4a7c15ull);
    x ^= x >> 33;
    x *= 0xff51afd7ed558ccdull;
    x ^= x >> 33;
    static const char* digits = "abcdefghijklmnopqrstuvwxyz0123456789";
    std::string s(6, 'a');
    for (auto& c : s) {
        c = digits[x % 36];
        x /= 36;
    }
    return s;
}

bool writeAll(int fd, std::string_view content, std::string& why) {
    std::size_t done = 0;
    while (done < content.size()) {
        const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            why = std::strerror(errno);
            return false;
        }
        done += std::size_t(n);
    }
    return true;
}

// Writes `name` in the directory `dirfd` atomically; `shown` is the path for messages.
std::string writeAt(int dirfd, const std::string& name, std::string_view content, const std::string& shown, mode_t mode) {
    std::string why;
    // An unnamed file first: nothing is left behind if the process dies before the rename.
    int fd = ::openat(dirfd, ".", O_TMPFILE | O_WRONLY | O_CLOEXEC, mode);
    std::string tmp;
    if (fd >= 0) {
        if (!writeAll(fd, content, why)) {
            ::close(fd);
            return "cannot write " + shown + ": " + why;
        }
        ::fchmod(fd, mode);
        if (::fsync(fd) != 0) {
            why = std::strerror(errno);
            ::close(fd);
            return "cannot flush " + shown + ": " + why;
        }
        const std::string proc = "/proc/self/fd/" + std::to_string(fd);
        bool linked = false;
        for (int attempt = 0; attempt < 100 && !linked; ++attempt) {
            tmp = "." + name + ".tmp-" + randomSuffix();
            if (::linkat(AT_FDCWD, proc.c_str(), dirfd, tmp.c_str(), AT_SYMLINK_FOLLOW) == 0) linked = true;
            else if (errno != EEXIST) break;
        }
        ::close(fd);
        fd = -1;
        if (!linked) tmp.clear();  // no /proc: write it again under a name
    }
    if (tmp.empty()) {
        for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
            tmp = "." + name + ".tmp-" + randomSuffix();
            // O_EXCL: a name that exists (a planted link included) is never opened.
            fd = ::openat(dirfd, tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, mode);
            if (fd < 0 && errno != EEXIST) break;
        }
        if (fd < 0) return "cannot create a temporary file beside " + shown + ": " + std::strerror(errno);
        const bool ok = writeAll(fd, content, why);
        ::fchmod(fd, mode);
        if (!ok || ::fsync(fd) != 0 || ::close(fd) != 0) {
            if (why.empty()) why = std::strerror(errno);
            ::unlinkat(dirfd, tmp.c_str(), 0);
            return (ok ? "cannot flush " : "cannot write ") + shown + ": " + why;
        }
    }
    if (::renameat(dirfd, tmp.c_str(), dirfd, name.c_str()) != 0) {
        why = std::strerror(errno);
        ::unlinkat(dirfd, tmp.c_str(), 0);
        return "cannot rename the temporary file to " + shown + ": " + why;
    }
    return {};
}

bool plainPart(std::string_view s) { return !s.empty() && s != "." && s != ".." && s.find('/') == std::string_view::npos; }

// The cache folder (or one of its kinds) is usable: a real folder of this user that nobody
// else may write into.
bool ownFolder(const std::string& dir) {
    struct stat st {};
    return ::lstat(dir.c_str(), &st) == 0 && S_ISDIR(st.st_mode) && st.st_uid == ::geteuid() && (st.st_mode & 022) == 0;
}

// Creates `dir` (0700) with its missing parents, and checks that it is the user's own.
bool makeOwnFolder(const std::string& dir) {
    std::error_code ec;
    std::filesystem::path p(dir);
    if (!std::filesystem::exists(p.parent_path(), ec)) std::filesystem::create_directories(p.parent_path(), ec);
    if (::mkdir(dir.c_str(), 0700) != 0 && errno != EEXIST) return false;
    return ownFolder(dir);
}

bool isKey(std::string_view key) {
    return key.size() == 64 && key.find_first_not_of("0123456789abcdef") == std::string_view::npos;
}

std::string header(std::string_view key, std::string_view payload) {
    return "protoplan-cache 1\nkey " + std::string(key) + "\nsize " + std::to_string(payload.size()) + "\nsha256 " +
           sha256Hex(payload) + "\n\n";
}

// Removes the least recently used entries until the cache holds at most `limit` bytes.
void evict(const std::string& root, std::uint64_t limit) {
    struct Entry {
        std::int64_t time;
        std::uint64_t size;
        std::string path;
    };
    std::vector<Entry> entries;
    std::uint64_t total = 0;
    DIR* top = ::opendir(root.c_str());
    if (!top) return;
    while (dirent* k = ::readdir(top)) {
        const std::string kind = k->d_name;
        if (kind == "." || kind == ".." || kind == "mesa_shader") continue;
        const std::string kdir = root + "/" + kind;
        if (!ownFolder(kdir)) continue;
        DIR* d = ::opendir(kdir.c_str());
        if (!d) continue;
        while (dirent* f = ::readdir(d)) {
            if (!isKey(f->d_name)) continue;
            const std::string path = kdir + "/" + f->d_name;
            struct stat st {};
            if (::lstat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) continue;
            entries.push_back({std::int64_t(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec, std::uint64_t(st.st_size), path});
            total += std::uint64_t(st.st_size);
        }
        ::closedir(d);
    }
    ::closedir(top);
    if (total <= limit) return;
    std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.time < b.time; });
    for (const auto& e : entries) {
        if (total <= limit) break;
        if (::unlink(e.path.c_str()) == 0) total -= e.size;
    }
}

}  // namespace

std::string writeFileAtomically(const std::string& path, std::string_view content) {
    namespace fs = std::filesystem;
    const fs::path target(path);
    std::error_code ec;
    if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
    if (ec) return "cannot create directory " + target.parent_path().string() + ": " + ec.message();
    const std::string dir = target.has_parent_path() ? target.parent_path().string() : ".";
    const int dirfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dirfd < 0) return "cannot create a temporary file beside " + path + ": " + std::strerror(errno);
    std::string e = writeAt(dirfd, target.filename().string(), content, path, 0644);
    ::close(dirfd);
    return e;
}

std::string writeFileInside(const std::string& root, const std::string& relative, std::string_view content) {
    const std::string shown = root + "/" + relative;
    std::vector<std::string> parts;
    for (std::size_t p = 0; p <= relative.size();) {
        const std::size_t e = std::min(relative.find('/', p), relative.size());
        parts.emplace_back(relative.substr(p, e - p));
        p = e + 1;
    }
    for (const auto& part : parts)
        if (!plainPart(part)) return "cannot write " + shown + ": \"" + relative + "\" is not a path of plain names inside the folder";
    std::error_code ec;
    std::filesystem::create_directories(root, ec);
    int fd = ::open(root.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return "cannot write " + shown + ": " + root + ": " + std::strerror(errno);
    std::string sofar = root;
    for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
        sofar += "/" + parts[k];
        if (::mkdirat(fd, parts[k].c_str(), 0755) != 0 && errno != EEXIST) {
            const std::string why = std::strerror(errno);
            ::close(fd);
            return "cannot create directory " + sofar + ": " + why;
        }
        const int next = ::openat(fd, parts[k].c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
        const int err = errno;
        ::close(fd);
        if (next < 0)
            return "cannot write " + shown + ": " + sofar +
                   (err == ELOOP || err == ENOTDIR ? " is a symbolic link or not a folder (outputs are never written through links)"
                                                   : std::string(": ") + std::strerror(err));
        fd = next;
    }
    std::string e = writeAt(fd, parts.back(), content, shown, 0644);
    ::close(fd);
    return e;
}

std::optional<std::string> readFile(const std::string& path) {
    std::string why;
    return readRegularFile(path, std::size_t(1) << 30, why);
}

void setCacheEnabled(bool enabled) { gCacheEnabled.store(enabled); }

std::uint64_t cacheSizeLimit() {
    if (const char* m = std::getenv("PROTOPLAN_CACHE_MAX_MB"); m && *m) {
        char* end = nullptr;
        const unsigned long long v = std::strtoull(m, &end, 10);
        if (end && *end == '\0' && v < (1ull << 40)) return std::uint64_t(v) * 1000000ull;
    }
    return 512ull * 1000000ull;
}

std::string cacheDirectory() {
    namespace fs = std::filesystem;
    if (!gCacheEnabled.load()) return {};
    if (const char* n = std::getenv("PROTOPLAN_NO_CACHE"); n && *n && std::string(n) != "0") return {};
    if (const char* d = std::getenv("PROTOPLAN_CACHE_DIR"); d && *d) return d;
    if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x == '/') return (fs::path(x) / "protoplan").string();
    std::string home;
    if (const char* h = std::getenv("HOME"); h && *h) {
        home = h;
    } else {
        struct passwd pw {};
        struct passwd* found = nullptr;
        std::vector<char> buf(16384);
        if (::getpwuid_r(::geteuid(), &pw, buf.data(), buf.size(), &found) == 0 && found && found->pw_dir && *found->pw_dir)
            home = found->pw_dir;
    }
    if (home.empty() || home == "/") return {};
    return (fs::path(home) / ".cache" / "protoplan").string();
}

std::optional<std::string> cacheRead(std::string_view kind, std::string_view key) {
    const std::string root = cacheDirectory();
    if (root.empty() || !plainPart(kind) || !isKey(key)) return std::nullopt;
    const std::string dir = root + "/" + std::string(kind);
    if (!ownFolder(root) || !ownFolder(dir)) return std::nullopt;
    const std::string path = dir + "/" + std::string(key);
    struct stat st {};
    if (::lstat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode) || st.st_uid != ::geteuid()) return std::nullopt;
    std::string why;
    auto text = readRegularFile(path, std::size_t(cacheSizeLimit()) + 4096, why);
    if (!text) return std::nullopt;
    const std::size_t end = text->find("\n\n");
    if (end == std::string::npos || end > 512) return std::nullopt;
    std::string payload = text->substr(end + 2);
    if (text->compare(0, end + 2, header(key, payload)) != 0) return std::nullopt;  // key, size and SHA-256
    ::utimensat(AT_FDCWD, path.c_str(), nullptr, AT_SYMLINK_NOFOLLOW);                // recently used
    return payload;
}

std::string cacheWrite(std::string_view kind, std::string_view key, std::string_view payload) {
    const std::string root = cacheDirectory();
    if (root.empty()) return "the cache is off";
    if (!plainPart(kind) || !isKey(key)) return "not a cache key";
    const std::uint64_t limit = cacheSizeLimit();
    if (payload.size() + 512 > limit) return "larger than the cache's size limit";
    const std::string dir = root + "/" + std::string(kind);
    if (!makeOwnFolder(root) || !makeOwnFolder(dir))
        return "the cache folder " + root + " is not this user's own (owned by the user, writable only by the user)";
    const int dirfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (dirfd < 0) return "cannot open " + dir + ": " + std::strerror(errno);
    std::string content = header(key, payload);
    content.append(payload);
    std::string e = writeAt(dirfd, std::string(key), content, dir + "/" + std::string(key), 0600);
    ::close(dirfd);
    if (e.empty()) evict(root, limit);
    return e;
}

}  // namespace protoplan::sdk
