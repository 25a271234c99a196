#include "sweep/slurm_backend.h"

#include "protoplan/util/io.h"
#include "report/provenance.h"

#include <QProcess>
#include <QStandardPaths>
#include <QThread>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <sstream>

namespace protoplan::app::sweep {
namespace {

namespace fs = std::filesystem;

struct Command {
    bool ran = false;
    int code = -1;
    std::string out, err;
};

Command command(const std::string& program, const QStringList& args, int timeoutMs = 60000) {
    QProcess p;
    p.start(QString::fromStdString(program), args);
    Command c;
    if (!p.waitForStarted(10000)) {
        c.err = p.errorString().toStdString();
        return c;
    }
    if (!p.waitForFinished(timeoutMs)) {
        p.kill();
        p.waitForFinished();
        c.err = program + " did not answer within " + std::to_string(timeoutMs / 1000) + " s";
        return c;
    }
    c.ran = p.exitStatus() == QProcess::NormalExit;
    c.code = p.exitCode();
    c.out = p.readAllStandardOutput().toStdString();
    c.err = p.readAllStandardError().toStdString();
    while (!c.err.empty() && c.err.back() == '\n') c.err.pop_back();
    return c;
}

std::string jobsFile(const SlurmOptions& o) { return (fs::path(o.outDir) / "slurm" / "jobs.json").string(); }

nlohmann::json readJobs(const SlurmOptions& o) {
    if (const auto t = sdk::readFile(jobsFile(o))) try {
            const auto j = nlohmann::json::parse(*t);
            if (j.is_array()) return j;
        } catch (const nlohmann::json::exception&) {
        }
    return nlohmann::json::array();
}

// Sleeps `seconds` in short slices; false when a stop was requested meanwhile.
bool nap(double seconds, const TaskObserver& observer) {
    for (double t = 0; t < seconds; t += 0.2) {
        if (observer.stopRequested()) return false;
        QThread::msleep(200);
    }
    return !observer.stopRequested();
}

}  // namespace

std::string shellQuote(const std::string& s) {
    std::string o = "'";
    for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return o + "'";
}

bool parseSqueueLine(const std::string& line, std::string& job, std::size_t& index, std::string& state) {
    static const std::regex re(R"(^\s*(\d+)_(\d+)\|([A-Z_]+)\s*$)");
    std::smatch m;
    if (!std::regex_match(line, m, re)) return false;
    job = m[1];
    index = std::stoul(m[2]);
    state = m[3];
    return true;
}

bool parseFinalState(const std::string& text, std::string& state, std::string& exitCode) {
    std::smatch m;
    static const std::regex scontrol(R"(JobState=([A-Z_]+)[\s\S]*ExitCode=(\d+:\d+))");
    static const std::regex sacct(R"(^\s*([A-Z_]+)(?: by \d+)?\|(\d+:\d+))");
    if (std::regex_search(text, m, scontrol) || std::regex_search(text, m, sacct)) {
        state = m[1];
        exitCode = m[2];
        return true;
    }
    return false;
}

std::string slurmMissing() {
    for (const char* tool : {"sbatch", "squeue"})
        if (QStandardPaths::findExecutable(tool).isEmpty())
            return std::string(tool) + " is not on PATH (PATH=" + qEnvironmentVariable("PATH").toStdString() +
                   "); --backend slurm needs Slurm's client commands: load them (module load slurm) or install them "
                   "(Debian: slurm-client), or use --backend local";
    return {};
}

int SlurmBackend::parallelism() const { return o_.maxRunning > 0 ? o_.maxRunning : std::max(1, submittedTasks_); }

std::string SlurmBackend::name() const {
    return "Slurm" + (o_.partition.empty() ? std::string() : " (partition " + o_.partition + ")");
}

std::string SlurmBackend::script(const std::vector<Task>& tasks) const {
    const std::string slurmDir = (fs::path(o_.outDir) / "slurm").string();
    const int k = o_.maxRunning > 0 ? o_.maxRunning : int(tasks.size());
    std::string s = "#!/bin/bash\n";
    s += "#SBATCH --job-name=" + o_.jobName + "\n";
    s += "#SBATCH --array=0-" + std::to_string(tasks.size() - 1) + "%" + std::to_string(k) + "\n";
    s += "#SBATCH --output=" + slurmDir + "/%A_%a.out\n";
    s += "#SBATCH --cpus-per-task=" + std::to_string(o_.cpusPerTask) + "\n";
    if (!o_.partition.empty()) s += "#SBATCH --partition=" + o_.partition + "\n";
    if (!o_.time.empty()) s += "#SBATCH --time=" + o_.time + "\n";
    if (!o_.mem.empty()) s += "#SBATCH --mem=" + o_.mem + "\n";
    if (!o_.account.empty()) s += "#SBATCH --account=" + o_.account + "\n";
    for (const auto& a : o_.sbatchArgs) s += "#SBATCH " + a + "\n";
    s += "# Written by protoplan sweep: one `protoplan run` per array task, each into its own run\n"
         "# folder; RUN_DIR/slurm_task.json records how it ended (docs/scaling.md).\n";
    s += "set -u\n";
    for (const auto& l : o_.setup) s += l + "\n";
    s += "dirs=(\n";
    for (const auto& t : tasks) s += "  " + shellQuote(t.runDir) + "\n";
    s += ")\n";
    s += "dir=${dirs[$SLURM_ARRAY_TASK_ID]}\n";
    s += "start=$(date +%s.%N)\n";
    s += shellQuote(o_.executable) + " run \"$dir/study.json\" --out \"$dir\" --quiet";
    for (const auto& d : o_.pluginDirs) s += " --plugin-dir " + shellQuote(d);
    s += " > \"$dir/console.txt\" 2>&1\n";
    s += "rc=$?\n";
    s += "end=$(date +%s.%N)\n";
    s += "printf '{\"exit_code\": %d, \"start\": %s, \"end\": %s, \"host\": \"%s\", \"job\": \"%s_%s\"}\\n' \\\n"
         "  \"$rc\" \"$start\" \"$end\" \"$(hostname)\" \"$SLURM_ARRAY_JOB_ID\" \"$SLURM_ARRAY_TASK_ID\" \\\n"
         "  > \"$dir/.slurm_task.json.tmp\" && mv -f \"$dir/.slurm_task.json.tmp\" \"$dir/slurm_task.json\"\n";
    s += "# 3 is a run that did not reach its goal: an outcome, not a failed task.\n";
    s += "case $rc in 0|3) exit 0 ;; *) exit \"$rc\" ;; esac\n";
    return s;
}

std::string SlurmBackend::writeScript(const std::vector<Task>& tasks) {
    const fs::path dir = fs::path(o_.outDir) / "slurm";
    std::error_code ec;
    fs::create_directories(dir, ec);
    int n = 1;
    while (fs::exists(dir / ("array_" + std::to_string(n) + ".sh"), ec)) ++n;
    lastScript_ = (dir / ("array_" + std::to_string(n) + ".sh")).string();
    if (std::string e = sdk::writeFileAtomically(lastScript_, script(tasks)); !e.empty()) return e;
    scripts_.push_back(lastScript_);
    fs::permissions(lastScript_, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec, fs::perm_options::add, ec);
    return {};
}

std::string SlurmBackend::run(const std::vector<Task>& tasks, TaskObserver& observer) {
    // One array per at most o_.maxArrayTasks (Slurm's MaxArraySize is 1001 by default).
    std::vector<Submission> subs;
    for (std::size_t from = 0; from < tasks.size(); from += o_.maxArrayTasks) {
        const std::vector<Task> chunk(tasks.begin() + long(from), tasks.begin() + long(std::min(tasks.size(), from + o_.maxArrayTasks)));
        if (std::string e = writeScript(chunk); !e.empty()) return e;
        if (o_.dryRun) continue;
        std::error_code ec;
        for (const auto& t : chunk) fs::remove(fs::path(t.runDir) / "slurm_task.json", ec);  // an earlier attempt's
        const Command c = command("sbatch", {"--parsable", QString::fromStdString(lastScript_)});
        if (!c.ran || c.code != 0) {
            const std::string e = "sbatch refused " + lastScript_ + (c.ran ? " (exit " + std::to_string(c.code) + ")" : "") + ": " +
                                  (c.err.empty() ? c.out : c.err);
            if (subs.empty()) return e;
            std::fprintf(stderr, "sweep: %s\n", e.c_str());  // follow what was submitted
            break;
        }
        const std::string job = c.out.substr(0, c.out.find_first_of(";\n"));
        if (job.empty() || job.find_first_not_of("0123456789") != std::string::npos)
            return "sbatch answered \"" + c.out + "\", not a job id";
        nlohmann::json jobs = readJobs(o_);
        nlohmann::json dirs = nlohmann::json::array();
        for (const auto& t : chunk) dirs.push_back(t.runDir);
        jobs.push_back({{"job", job}, {"script", lastScript_}, {"submitted", utcNow()}, {"run_dirs", dirs}});
        if (std::string e = sdk::writeFileAtomically(jobsFile(o_), jobs.dump(2) + "\n"); !e.empty()) return e;
        std::fprintf(stderr, "sweep: submitted job %s (%zu tasks, script %s)\n", job.c_str(), chunk.size(), lastScript_.c_str());
        subs.push_back({job, chunk, {}, {}});
    }
    submittedTasks_ = int(tasks.size());
    return follow(subs, observer);
}

std::string SlurmBackend::resume(const std::vector<Task>& tasks, TaskObserver& observer) {
    std::map<std::string, const Task*> byDir;
    for (const auto& t : tasks) byDir[t.runDir] = &t;
    std::vector<Submission> subs;
    for (const auto& j : readJobs(o_)) {
        const std::string job = j.value("job", "");
        const Command q = command("squeue", {"-h", "-r", "-j", QString::fromStdString(job), "-o", "%i|%T"});
        if (!q.ran || q.code != 0 || q.out.find_first_not_of(" \n") == std::string::npos) continue;  // gone
        Submission sub{job, {}, {}, {}};
        for (const auto& d : j.value("run_dirs", nlohmann::json::array())) {
            const auto it = byDir.find(d.get<std::string>());
            sub.tasks.push_back(it != byDir.end() ? *it->second : Task{fs::path(d.get<std::string>()).filename().string(), "", d});
        }
        std::fprintf(stderr, "sweep: job %s from an earlier sweep is still in the queue; following it\n", job.c_str());
        submittedTasks_ += int(sub.tasks.size());
        subs.push_back(std::move(sub));
    }
    return follow(subs, observer);
}

std::string SlurmBackend::follow(std::vector<Submission>& subs, TaskObserver& observer) {
    auto left = [&] {
        std::size_t n = 0;
        for (const auto& s : subs) n += s.tasks.size() - s.ended.size();
        return n;
    };
    int failures = 0;
    while (left() > 0) {
        for (auto& sub : subs) {
            if (sub.ended.size() == sub.tasks.size()) continue;
            const Command q = command("squeue", {"-h", "-r", "-j", QString::fromStdString(sub.job), "-o", "%i|%T"});
            // Once every task has left the queue, squeue may call the job id invalid.
            const bool gone = q.ran && q.code != 0 && q.err.find("Invalid job id") != std::string::npos;
            if ((!q.ran || q.code != 0) && !gone) {
                if (++failures >= 12)
                    return "squeue keeps failing (" + (q.err.empty() ? q.out : q.err) + "); job " + sub.job +
                           " may still run: rerun the same command to follow it";
                continue;
            }
            failures = 0;
            std::set<std::size_t> queued;
            std::istringstream lines(gone ? std::string() : q.out);
            for (std::string line; std::getline(lines, line);) {
                std::string id, state;
                std::size_t index = 0;
                if (!parseSqueueLine(line, id, index, state) || id != sub.job || index >= sub.tasks.size()) continue;
                queued.insert(index);
                if ((state == "RUNNING" || state == "COMPLETING") && sub.started.insert(index).second) observer.started(sub.tasks[index]);
            }
            for (std::size_t i = 0; i < sub.tasks.size(); ++i)
                if (!queued.count(i) && !sub.ended.count(i)) {
                    sub.ended.insert(i);
                    if (sub.started.insert(i).second) observer.started(sub.tasks[i]);
                    observer.ended(sub.tasks[i], endOf(sub.job, i, sub.tasks[i]));
                }
        }
        if (left() > 0 && !nap(o_.pollSeconds, observer)) break;
    }
    if (left() == 0) return {};
    std::string jobs;
    for (const auto& s : subs)
        if (s.ended.size() < s.tasks.size()) jobs += (jobs.empty() ? "" : ",") + s.job;
    return "stopped following job " + jobs + " with " + std::to_string(left()) + " tasks left; they go on in Slurm (scancel " + jobs +
           " stops them): rerun the same command to follow them";
}

TaskEnd SlurmBackend::endOf(const std::string& job, std::size_t index, const Task& task) const {
    TaskEnd e;
    e.job = job + "_" + std::to_string(index);
    e.log = "slurm/" + e.job + ".out";
    if (const auto t = sdk::readFile((fs::path(task.runDir) / "slurm_task.json").string())) try {
            const auto j = nlohmann::json::parse(*t);
            if (j.value("job", "") == e.job) {
                e.exited = true;
                e.exitCode = j.value("exit_code", -1);
                e.seconds = j.value("end", 0.0) - j.value("start", 0.0);
                e.host = j.value("host", "");
                e.how = "exit " + std::to_string(e.exitCode);
                return e;
            }
        } catch (const nlohmann::json::exception&) {
        }
    // No result from the task itself: it died. Ask Slurm how.
    std::string state, code;
    Command a = command("sacct", {"-n", "-P", "-X", "-j", QString::fromStdString(e.job), "-o", "State,ExitCode"});
    if (!(a.ran && a.code == 0 && parseFinalState(a.out, state, code))) {
        a = command("scontrol", {"-o", "show", "job", QString::fromStdString(e.job)});
        if (!(a.ran && a.code == 0 && parseFinalState(a.out, state, code))) state.clear();
    }
    e.how = "Slurm task " + e.job + (state.empty() ? " left the queue" : " ended " + state + " (exit code " + code + ")") +
            " without finishing its run; see " + e.log;
    return e;
}

}  // namespace protoplan::app::sweep
