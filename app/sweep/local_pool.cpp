#include "sweep/local_pool.h"

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QSysInfo>
#include <QProcess>
#include <QTimer>

#include <csignal>
#include <filesystem>
#include <memory>

namespace protoplan::app::sweep {

std::vector<std::string> runArguments(const Task& task, const std::vector<std::string>& pluginDirs) {
    std::vector<std::string> a = {"run", task.studyPath, "--out", task.runDir, "--quiet"};
    for (const auto& d : pluginDirs) {
        a.push_back("--plugin-dir");
        a.push_back(d);
    }
    return a;
}

LocalPool::LocalPool(std::string executable, std::vector<std::string> pluginDirs, int jobs)
    : executable_(std::move(executable)), pluginDirs_(std::move(pluginDirs)), jobs_(std::max(1, jobs)) {}

std::string LocalPool::name() const { return "local pool of " + std::to_string(jobs_); }

std::string LocalPool::run(const std::vector<Task>& tasks, TaskObserver& observer) {
    struct Running {
        QProcess* process = nullptr;  // deleted (later) when it has ended
        QElapsedTimer clock;
        std::size_t task = 0;
    };
    std::vector<std::unique_ptr<Running>> running;
    std::size_t next = 0;
    bool stopping = false;
    QEventLoop loop;
    const std::string host = QSysInfo::machineHostName().toStdString();

    auto finish = [&](Running* r, const TaskEnd& end) {
        observer.ended(tasks[r->task], end);
        r->process->disconnect();
        r->process->deleteLater();
        for (auto it = running.begin(); it != running.end(); ++it)
            if (it->get() == r) {
                running.erase(it);
                break;
            }
    };
    std::function<void()> fill = [&] {
        while (!stopping && next < tasks.size() && int(running.size()) < jobs_) {
            const Task& t = tasks[next];
            auto r = std::make_unique<Running>();
            r->task = next++;
            r->process = new QProcess;
            QProcess* p = r->process;
            std::filesystem::create_directories(t.runDir);
            p->setProcessChannelMode(QProcess::MergedChannels);
            p->setStandardOutputFile(QString::fromStdString((std::filesystem::path(t.runDir) / "console.txt").string()));
            QStringList args;
            for (const auto& a : runArguments(t, pluginDirs_)) args << QString::fromStdString(a);
            Running* raw = r.get();
            QObject::connect(p, &QProcess::finished, &loop, [&, raw](int code, QProcess::ExitStatus status) {
                TaskEnd e;
                e.exited = status == QProcess::NormalExit;
                e.exitCode = code;
                // Qt gives the signal number as the exit code of a crashed process.
                e.how = e.exited ? "exit " + std::to_string(code) : "killed by signal " + std::to_string(code);
                e.seconds = double(raw->clock.nsecsElapsed()) * 1e-9;
                e.host = host;
                e.log = std::filesystem::path(tasks[raw->task].runDir).filename().string() + "/console.txt";
                finish(raw, e);
                fill();
                if (running.empty() && (stopping || next >= tasks.size())) loop.quit();
            });
            QObject::connect(p, &QProcess::errorOccurred, &loop, [&, raw](QProcess::ProcessError err) {
                if (err != QProcess::FailedToStart) return;
                TaskEnd e;
                e.how = "could not start " + executable_ + ": " + raw->process->errorString().toStdString();
                e.host = host;
                finish(raw, e);
                fill();
                if (running.empty() && (stopping || next >= tasks.size())) loop.quit();
            });
            running.push_back(std::move(r));
            observer.started(t);
            raw->clock.start();
            p->start(QString::fromStdString(executable_), args);
        }
    };
    QTimer poll;
    QObject::connect(&poll, &QTimer::timeout, &loop, [&] {
        if (!stopping && observer.stopRequested()) {
            stopping = true;
            for (auto& r : running) r->process->terminate();  // SIGTERM: the run ends at its step's end
        }
        if (running.empty() && (stopping || next >= tasks.size())) loop.quit();
    });
    poll.start(200);
    fill();
    if (!running.empty()) loop.exec();
    QCoreApplication::sendPostedEvents(nullptr, QEvent::DeferredDelete);  // the ended QProcesses
    return {};
}

}  // namespace protoplan::app::sweep
