#include "sweep/batch.h"

#include "protoplan/util/io.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

namespace protoplan::app::sweep {
namespace {

using Clock = std::chrono::steady_clock;

// The first "error:" line of a run's console output (bad input), else its last line.
std::string firstError(const std::string& runDir) {
    const auto text = sdk::readFile((std::filesystem::path(runDir) / "console.txt").string());
    if (!text) return "exit 2 (bad input)";
    std::istringstream in(*text);
    std::string last;
    for (std::string line; std::getline(in, line);) {
        if (line.find(": error: ") != std::string::npos) return line;
        if (!line.empty()) last = line;
    }
    return last.empty() ? "exit 2 (bad input)" : last;
}

class Observer : public TaskObserver {
public:
    Observer(const std::vector<BatchItem>& items, std::vector<BatchResult>& results, const std::string& backend,
             const std::string& label, const std::atomic<bool>& stop, std::size_t done, bool quiet)
        : items_(items), results_(results), backend_(backend), label_(label), stop_(stop), done_(done), quiet_(quiet),
          start_(Clock::now()) {
        for (std::size_t i = 0; i < items.size(); ++i) index_[items[i].task.runDir] = i;
    }
    void started(const Task&) override { ++running_; }
    void ended(const Task& t, const TaskEnd& e) override {
        running_ = std::max(0, running_ - 1);
        const auto it = index_.find(t.runDir);
        if (it == index_.end()) return;  // a task of an earlier job this batch does not hold
        const BatchItem& item = items_[it->second];
        BatchResult& r = results_[it->second];
        ++r.attempts;
        r.lastEnd = e.how;
        r.folder = readRunFolder(t.runDir, item.studySha256, item.wantsReport);
        r.badInput = e.exited && e.exitCode == 2 && !r.folder.complete;
        if (r.badInput) r.badInputText = firstError(t.runDir);
        taskSeconds_ += e.seconds;
        ++ran_;
        const std::string result = r.folder.complete ? r.folder.metrics.value("status", "?")
                                   : r.badInput      ? "bad input: " + r.badInputText
                                                     : "no result: " + r.folder.why;
        if (std::string err = recordAttempt(t.runDir, backend_, e, result); !err.empty())
            std::fprintf(stderr, "%s: %s\n", label_.c_str(), err.c_str());
        if (r.folder.complete || r.badInput) ++done_;
        else {
            ++errors_;
            std::fprintf(stderr, "%s: %s: %s; %s\n", label_.c_str(), t.id.c_str(), e.how.c_str(), r.folder.why.c_str());
        }
        if (r.folder.complete && !succeeded(r.folder.metrics)) ++unsuccessful_;
        progress();
    }
    bool stopRequested() const override { return stop_.load(); }
    void progress() const {
        if (quiet_) return;
        const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
        const std::size_t total = items_.size();
        std::string eta = "?";
        if (doneHere() > 0 && done_ < total) eta = durationText(elapsed / double(doneHere()) * double(total - done_));
        else if (done_ >= total) eta = "0 s";
        std::fprintf(stderr, "%s: %zu/%zu done (%zu not successful), %d running, %d failed attempts, %s elapsed, ETA %s\n",
                     label_.c_str(), done_, total, unsuccessful_, running_, errors_, durationText(elapsed).c_str(), eta.c_str());
    }
    double taskSeconds() const { return taskSeconds_; }
    int ran() const { return ran_; }

private:
    std::size_t doneHere() const { return done_ - doneBefore(); }
    std::size_t doneBefore() const {
        std::size_t n = 0;
        for (const auto& r : results_) n += r.skipped;
        return n;
    }
    const std::vector<BatchItem>& items_;
    std::vector<BatchResult>& results_;
    std::string backend_, label_;
    const std::atomic<bool>& stop_;
    std::map<std::string, std::size_t> index_;
    std::size_t done_ = 0, unsuccessful_ = 0;
    int running_ = 0, errors_ = 0, ran_ = 0;
    bool quiet_;
    double taskSeconds_ = 0;
    Clock::time_point start_;
};

}  // namespace

std::string durationText(double s) {
    if (!std::isfinite(s) || s < 0) return "?";
    const long t = long(std::lround(s));
    if (t < 60) return std::to_string(t) + " s";
    if (t < 3600) return std::to_string(t / 60) + " min " + std::to_string(t % 60) + " s";
    return std::to_string(t / 3600) + " h " + std::to_string(t % 3600 / 60) + " min";
}

BatchSummary runBatch(Executor& executor, const std::vector<BatchItem>& items, int retries, const std::string& label,
                      const std::atomic<bool>& stop, std::vector<BatchResult>& results, bool quiet) {
    const auto t0 = Clock::now();
    results.assign(items.size(), {});
    std::size_t done = 0;
    for (std::size_t i = 0; i < items.size(); ++i) {
        results[i].folder = readRunFolder(items[i].task.runDir, items[i].studySha256, items[i].wantsReport);
        results[i].skipped = results[i].folder.complete;
        done += results[i].skipped;
    }
    Observer observer(items, results, executor.name(), label, stop, done, quiet);
    BatchSummary s;
    s.error = executor.resume([&] {
        std::vector<Task> all;
        for (const auto& it : items) all.push_back(it.task);
        return all;
    }(), observer);
    for (int round = 0; round <= retries + 1 && s.error.empty() && !stop.load(); ++round) {
        std::vector<Task> todo;
        for (std::size_t i = 0; i < items.size(); ++i)
            if (!results[i].folder.complete && !results[i].badInput && results[i].attempts <= retries) todo.push_back(items[i].task);
        if (todo.empty()) break;
        if (round > 0 && !quiet) std::fprintf(stderr, "%s: running %zu again (up to %d attempts each)\n", label.c_str(), todo.size(), retries + 1);
        s.error = executor.run(todo, observer);
    }
    s.stopped = stop.load();
    s.wallSeconds = std::chrono::duration<double>(Clock::now() - t0).count();
    s.taskSeconds = observer.taskSeconds();
    s.ran = observer.ran();
    return s;
}

}  // namespace protoplan::app::sweep
