#include "cli/signals.h"

#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <unistd.h>

namespace protoplan::app::cli {
namespace {

std::atomic<bool> gStop{false};
std::atomic<int> gSignal{0};
std::atomic<int> gCount{0};
std::atomic<bool> gGraceful{false};
std::atomic<int> gExitCode{3};

// An emergency file, prepared by the main thread and never freed once published (the handler
// may read it at any time); at most a few are made per process. Every one made stays reachable
// from gMade (newest first), so it is kept on purpose, not leaked (LeakSanitizer agrees).
struct Emergency {
    char* path;
    char* tmp;
    char* data;
    std::size_t size;
    const Emergency* older;
};
std::atomic<const Emergency*> gEmergency{nullptr};
std::atomic<const Emergency*> gMade{nullptr};

char* copy(const std::string& s) {
    char* p = new char[s.size() + 1];
    std::memcpy(p, s.c_str(), s.size() + 1);
    return p;
}

void writeEmergency() {
    const Emergency* e = gEmergency.exchange(nullptr);
    if (!e) return;
    // Only async-signal-safe calls: open, write, fsync, close, rename, unlink.
    const int fd = ::open(e->tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0) return;
    std::size_t done = 0;
    bool ok = true;
    while (done < e->size) {
        const ssize_t n = ::write(fd, e->data + done, e->size - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            ok = false;
            break;
        }
        done += std::size_t(n);
    }
    ok = ::fsync(fd) == 0 && ok;
    ::close(fd);
    if (!ok || ::rename(e->tmp, e->path) != 0) ::unlink(e->tmp);
}

extern "C" void onSignal(int sig) {
    const int saved = errno;
    int expected = 0;
    gSignal.compare_exchange_strong(expected, sig);
    const int n = gCount.fetch_add(1) + 1;
    if (gGraceful.load() && n == 1) {
        gStop.store(true);
        errno = saved;
        return;
    }
    if (gGraceful.load()) {
        writeEmergency();
        static const char msg[] = "protoplan: second signal: stopped at once\n";
        [[maybe_unused]] const ssize_t w = ::write(STDERR_FILENO, msg, sizeof msg - 1);
        ::_exit(gExitCode.load());
    }
    // Not a command that stops cleanly: the default action (the parent sees the signal).
    ::signal(sig, SIG_DFL);
    ::raise(sig);
}

}  // namespace

void installSignalHandlers() {
    struct sigaction sa {};
    sa.sa_handler = onSignal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
}

const std::atomic<bool>& stopFlag() { return gStop; }
int stopSignal() { return gSignal.load(); }

void setGraceful() {
    gGraceful.store(true);
    if (gCount.load() > 0) gStop.store(true);
}

void armEmergency(const std::string& path, const std::string& content) {
    const std::string dir = path.substr(0, path.find_last_of('/') + 1);
    const std::string name = path.substr(path.find_last_of('/') + 1);
    auto* e = new Emergency{copy(path), copy(dir + "." + name + ".tmp-signal"), copy(content), content.size(), nullptr};
    e->older = gMade.exchange(e);
    gEmergency.store(e);  // the one before stays allocated: the handler may be reading it
}

void disarmEmergency() { gEmergency.store(nullptr); }
void setEmergencyExitCode(int code) { gExitCode.store(code); }

}  // namespace protoplan::app::cli
