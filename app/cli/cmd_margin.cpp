// protoplan margin STUDY --param POINTER --range LO HI [--tolerance T]: the largest (or
// smallest) value of one study parameter for which the study still succeeds and verifies
// (sweep/margin_search.h), each probe a run folder OUT/pNN through the sweep's executors.
#include "cli/cli.h"
#include "cli/executor_options.h"
#include "cli/options.h"

#include "engine/study_check.h"
#include "plugins/plugin_registry.h"
#include "protoplan/util/hash.h"
#include "protoplan/util/io.h"
#include "protoplan/util/json_text.h"
#include "sweep/batch.h"
#include "sweep/margin_search.h"
#include "sweep/study_pointer.h"
#include "sweep/sweep_file.h"
#include "sweep/variants.h"

#include <QLockFile>

#include <cmath>
#include <cstdio>
#include <filesystem>

namespace protoplan::app::cli {
namespace {

namespace fs = std::filesystem;

std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.10g", v);
    return b;
}

// "--range LO HI" takes two values, which QCommandLineParser cannot: take them out first.
bool takeRange(QStringList& args, double& lo, double& hi, bool& given) {
    for (int i = 0; i < args.size(); ++i)
        if (args[i] == "--range" || args[i] == "-range") {
            if (i + 2 >= args.size()) return false;
            bool a = false, b = false;
            lo = args[i + 1].toDouble(&a);
            hi = args[i + 2].toDouble(&b);
            if (!a || !b || !std::isfinite(lo) || !std::isfinite(hi)) return false;
            args.remove(i, 3);
            given = true;
            return true;
        }
    return true;
}

struct Probe {
    std::string id, dir, text, sha;
    bool wantsReport = false;
    sweep::BatchResult result;
};

std::string describeRun(const nlohmann::json& m) {
    char b[256];
    const auto& c = m["min_clearance_m"];
    std::snprintf(b, sizeof b, "%s in %lld steps, %s, min clearance %s", m.value("status", "?").c_str(), (long long)m.value("steps", 0),
                  sweep::verified(m).is_null() ? "not verified" : sweep::verified(m).get<bool>() ? "verified" : "does not verify",
                  c.is_number() ? (num(c.get<double>() * 1e3) + " mm").c_str() : "not measured");
    return b;
}

}  // namespace

int cmdMargin(const QStringList& argsIn) {
    QStringList args = argsIn;
    double lo = 0, hi = 0;
    bool rangeGiven = false;
    const bool rangeOk = takeRange(args, lo, hi, rangeGiven);
    Options o("margin STUDY --param POINTER --range LO HI [--tolerance T] [--out DIR] [--set POINTER=JSON] [--backend local|slurm] ...",
              {"STUDY"});
    o.add({"param", "JSON pointer of the number to vary, e.g. /scene/robots/0/mesh/scale.", "POINTER"});
    o.add({"tolerance", "Stop when the last success and the first failure are this close (default: 1 % of the range).", "T"});
    o.add({"out", "Folder of the probes' runs (default out/margin/<study folder>).", "DIR"});
    o.add({"set", "Set a study value in every probe, e.g. /outputs/video=false (repeatable).", "POINTER=JSON"});
    o.add({{"q", "quiet"}, "No progress lines."});
    addExecutorOptions(o);
    if (!o.parse(args)) return o.helped() ? kExitOk : kExitBadInput;
    if (!rangeOk || !rangeGiven || !(lo < hi)) {
        std::fprintf(stderr, "protoplan margin: --range LO HI is required: two numbers, LO < HI\n");
        return kExitBadInput;
    }
    if (!o.isSet("param")) {
        std::fprintf(stderr, "protoplan margin: --param POINTER is required (the study value to vary, e.g. /scene/robots/0/mesh/scale)\n");
        return kExitBadInput;
    }
    double tol = (hi - lo) / 100;
    if (o.isSet("tolerance")) {
        bool ok = false;
        tol = o.value("tolerance").toDouble(&ok);
        if (!ok || !(tol > 0)) {
            std::fprintf(stderr, "protoplan margin: --tolerance must be a positive number, got \"%s\"\n", qPrintable(o.value("tolerance")));
            return kExitBadInput;
        }
    }
    const std::string studyPath = o.positional(0);
    const std::string pointer = o.value("param").toStdString();
    const std::string out = fs::absolute(o.isSet("out") ? o.value("out").toStdString()
                                                        : "out/margin/" + fs::absolute(studyPath).parent_path().filename().string())
                                .lexically_normal()
                                .string();

    // The study must be valid as it is; then every --set and the parameter must fit it.
    PluginRegistry registry;
    registry.loadDirectories(PluginRegistry::searchPath(o.pluginDirs()));
    const LoadedStudy checked = checkStudy(studyPath, registry);
    if (checked.diagnostics.hasErrors()) {
        std::fputs(formatDiagnostics(checked.diagnostics).c_str(), stderr);
        std::fprintf(stderr, "protoplan margin: %s is not a valid study; nothing was run\n", studyPath.c_str());
        return kExitBadInput;
    }
    // The text just checked (JsonText: limits, duplicate keys), read once more in key order.
    const auto baseText = sdk::readFile(studyPath);
    if (!baseText) {
        std::fprintf(stderr, "protoplan margin: %s: cannot be read any more; nothing was run\n", studyPath.c_str());
        return kExitBadInput;
    }
    nlohmann::ordered_json base = nlohmann::ordered_json::parse(*baseText);
    for (const QString& s : o.values("set")) {
        const std::string e = s.toStdString();
        const auto eq = e.find('=');
        nlohmann::json v;
        std::string why = eq == std::string::npos ? "expected POINTER=JSON" : "";
        if (why.empty()) {
            sdk::JsonLimits limits;
            limits.maxBytes = std::size_t(1) << 20;
            limits.maxDepth = 32;
            limits.what = "a --set value";
            sdk::JsonText value(e.substr(eq + 1), limits);
            if (value.ok()) v = std::move(value.json());
            else why = "\"" + e.substr(eq + 1) + "\" is not a JSON value (strings need quotes: '\"text\"'): " + value.problems().front().message;
        }
        const std::string p = e.substr(0, eq);
        if (why.empty()) {
            const sweep::PointerTarget t = sweep::resolvePointer(base, p);
            if (!t.problem.empty()) why = "\"" + p + "\" names nothing in " + studyPath + ": " + t.problem;
        }
        if (!why.empty()) {
            std::fprintf(stderr, "protoplan margin: --set %s: %s\n", e.c_str(), why.c_str());
            return kExitBadInput;
        }
        sweep::applyValue(base, p, v, sweep::AxisMode::Set);
    }
    if (o.isSet("set")) {
        // The study with the --set values must be valid too (the validator knows which types a key takes).
        const LoadedStudy withSets = checkStudyText(studyPath, base.dump(2), registry);
        if (withSets.diagnostics.hasErrors()) {
            for (auto d : withSets.diagnostics.items())
                if (d.severity == sdk::Severity::Error)
                    std::fprintf(stderr, "protoplan margin: --set: %s%s%s\n", d.pointer.c_str(), d.pointer.empty() ? "" : ": ", d.message.c_str());
            return kExitBadInput;
        }
    }
    const sweep::PointerTarget target = sweep::resolvePointer(base, pointer);
    std::string why = !target.problem.empty() ? "\"" + pointer + "\" names nothing in " + studyPath + ": " + target.problem
                      : target.base && !target.base->is_number() ? pointer + " in the study is " + sweep::kindOf(*target.base) + " (" +
                                                                       target.base->dump() + "); --param needs a number"
                                                                 : "";
    if (!why.empty()) {
        std::fprintf(stderr, "protoplan margin: --param: %s\n", why.c_str());
        return kExitBadInput;
    }
    const bool integer = target.base && target.base->is_number_integer() && lo == std::floor(lo) && hi == std::floor(hi);

    auto choice = makeExecutor(o, "margin", out, "protoplan-margin");
    if (!choice.executor) return kExitBadInput;
    if (choice.dryRun) {
        std::fprintf(stderr, "protoplan margin: --dry-run is for sweeps (a margin's probes depend on each other's outcomes)\n");
        return kExitBadInput;
    }
    std::error_code ec;
    fs::create_directories(out, ec);
    QLockFile lock(QString::fromStdString((fs::path(out) / ".sweep.lock").string()));
    if (!lock.tryLock(0)) {
        std::fprintf(stderr, "protoplan margin: %s is in use by another sweep or margin; wait for it or use another --out\n", out.c_str());
        return kExitBadInput;
    }
    const bool quiet = o.isSet("quiet");
    std::fprintf(stderr, "margin: %s in [%s, %s], tolerance %s, %d probe(s) per round; assumes one boundary (success on one side "
                         "of it, failure on the other); runs in %s\n",
                 pointer.c_str(), num(lo).c_str(), num(hi).c_str(), num(tol).c_str(), choice.executor->parallelism(), out.c_str());
    setGraceful();  // the first Ctrl-C stops starting runs (cli/signals.h)
    std::vector<Probe> probes;
    std::map<double, std::size_t> byValue;
    const sweep::MarginEvaluate evaluate = [&](const std::vector<double>& xs, std::vector<bool>& ok, std::string& whyStop) {
        std::vector<sweep::BatchItem> items;
        std::vector<std::size_t> which;
        for (double x : xs) {
            Probe p;
            char id[16];
            std::snprintf(id, sizeof id, "p%02zu", probes.size());
            p.id = id;
            p.dir = (fs::path(out) / p.id).string();
            nlohmann::ordered_json s = base;
            sweep::applyValue(s, pointer, integer ? nlohmann::json(std::int64_t(x)) : nlohmann::json(x), sweep::AxisMode::Set);
            p.wantsReport = s.contains("outputs") && s["outputs"].is_object() && s["outputs"].value("report", false);
            p.text = sweep::derivedStudyText(std::move(s), studyPath, p.dir, "margin " + p.id + ": " + pointer + " = " + num(x));
            p.sha = sdk::sha256Hex(p.text);
            if (std::string e = sdk::writeFileAtomically((fs::path(p.dir) / "study.json").string(), p.text); !e.empty()) {
                whyStop = e;
                return false;
            }
            which.push_back(probes.size());
            items.push_back({{p.id, (fs::path(p.dir) / "study.json").string(), p.dir}, p.sha, p.wantsReport});
            byValue[x] = probes.size();
            probes.push_back(std::move(p));
        }
        std::vector<sweep::BatchResult> results;
        const sweep::BatchSummary s = sweep::runBatch(*choice.executor, items, choice.retries, "margin", stopFlag(), results, true);
        ok.assign(xs.size(), false);
        for (std::size_t j = 0; j < xs.size(); ++j) {
            Probe& p = probes[which[j]];
            p.result = results[j];
            const auto& f = p.result.folder;
            ok[j] = f.complete && sweep::succeeded(f.metrics);
            if (!f.complete && !p.result.badInput) {
                whyStop = p.id + " (" + pointer + " = " + num(xs[j]) + ") has no result: " + p.result.lastEnd + "; " + f.why;
                return false;
            }
            if (!quiet)
                std::fprintf(stderr, "margin: %s = %s: %s (%s)\n", pointer.c_str(), num(xs[j]).c_str(), ok[j] ? "succeeds" : "fails",
                             p.result.badInput ? ("not a valid study: " + p.result.badInputText).c_str()
                                               : (f.metrics.value("status", "?") + ": " + f.metrics.value("reason", "")).c_str());
        }
        if (!s.error.empty()) return whyStop = s.error, false;
        if (s.stopped) return whyStop = "stopped by a signal", false;
        return true;
    };
    const sweep::MarginResult r = sweep::searchMargin({lo, hi, tol, integer, choice.executor->parallelism()}, evaluate);
    for (const auto& n : r.notes) std::fprintf(stderr, "margin: warning: %s\n", n.c_str());

    nlohmann::json probeJson = nlohmann::json::array();
    for (const auto& p : r.probes) {
        const Probe& q = probes[byValue[p.value]];
        probeJson.push_back({{"value", p.value}, {"round", p.round}, {"success", p.success}, {"run_dir", q.id},
                             {"status", q.result.folder.complete ? q.result.folder.metrics.value("status", "?")
                                        : q.result.badInput       ? "invalid_study" : "no_result"},
                             {"reason", q.result.badInput ? q.result.badInputText : q.result.folder.metrics.value("reason", q.result.folder.why)}});
    }
    nlohmann::json summary = {{"format", "protoplan-margin"}, {"version", 1}, {"study", studyPath}, {"param", pointer},
                              {"range", {lo, hi}}, {"tolerance", tol}, {"integer", integer}, {"found", r.found},
                              {"direction", r.largest ? "largest" : "smallest"}, {"notes", r.notes}, {"stopped", r.stopped},
                              {"probes", probeJson}};
    if (r.found) {
        summary["last_success"] = {{"value", r.lastSuccess}, {"run_dir", probes[byValue[r.lastSuccess]].id}};
        summary["first_failure"] = {{"value", r.firstFailure}, {"run_dir", probes[byValue[r.firstFailure]].id}};
    }
    if (std::string e = sdk::writeFileAtomically((fs::path(out) / "margin.json").string(), summary.dump(2) + "\n"); !e.empty())
        std::fprintf(stderr, "protoplan margin: %s\n", e.c_str());
    if (!r.stopped.empty() && !r.found) {
        std::fprintf(stderr, "protoplan margin: could not decide the ends: %s\n", r.stopped.c_str());
        return kExitFailed;
    }
    if (!r.found) {
        const bool both = !r.probes.empty() && r.probes[0].success;
        std::printf("no boundary in [%s, %s]: the study %s at both ends (%s)\n", num(lo).c_str(), num(hi).c_str(),
                    both ? "succeeds" : "fails", (out + "/margin.json").c_str());
        return kExitFailed;
    }
    const Probe& best = probes[byValue[r.lastSuccess]];
    std::printf("%s value of %s that succeeds and verifies: %s (fails at %s; %s apart, tolerance %s)%s\n",
                r.largest ? "largest" : "smallest", pointer.c_str(), num(r.lastSuccess).c_str(), num(r.firstFailure).c_str(),
                num(std::abs(r.firstFailure - r.lastSuccess)).c_str(), num(tol).c_str(),
                r.stopped.empty() ? "" : (" — search stopped early: " + r.stopped).c_str());
    std::printf("verified plan at %s: %s (%s): %s/trajectory.json%s\n", num(r.lastSuccess).c_str(), best.dir.c_str(),
                describeRun(best.result.folder.metrics).c_str(), best.dir.c_str(), best.wantsReport ? (", " + best.dir + "/report.html").c_str() : "");
    return r.stopped.empty() ? kExitOk : kExitFailed;
}

}  // namespace protoplan::app::cli
