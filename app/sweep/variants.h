#pragma once

// A sweep's variants: each one the base study with its axis values applied, as the study file
// `OUT/<id>/study.json` that `protoplan run` plans into `OUT/<id>/`. The text is built in
// memory, checked like `protoplan validate` checks a study, and only then written.

#include "plugins/plugin_registry.h"
#include "sweep/sweep_file.h"

#include <string>
#include <vector>

namespace protoplan::app::sweep {

struct Variant {
    std::size_t index = 0;
    std::string id;                       ///< "v0003"
    std::vector<std::size_t> valueIndex;  ///< per axis: which of its values
    std::string dir;                      ///< the variant's run folder, OUT/<id>
    std::string studyPath;                ///< OUT/<id>/study.json
    std::string studyText;
    std::string studySha256;
    bool wantsReport = false;             ///< outputs.report: a complete run has report.html too
};

/// A study derived from the base study at `baseStudyPath`, to be written as RUN_DIR/study.json:
/// its name marked with `tag`, `base_dir` set so its relative paths resolve as the base's did.
std::string derivedStudyText(nlohmann::ordered_json study, const std::string& baseStudyPath, const std::string& runDir,
                             const std::string& tag);

/// The variants of `f` for the out folder `outDir`, in order, their study texts built: the
/// axis values applied, the name marked with the variant id, and `base_dir` set so that the
/// study's relative paths still resolve from OUT/<id>/.
std::vector<Variant> buildVariants(const SweepFile& f, const std::string& outDir);

/// "peg scale = 1.01, seed = 2": the variant's axis values.
std::string describe(const SweepFile& f, const Variant& v);

/// Checks every variant as `protoplan validate` does. Each problem is reported once, at the
/// place in the sweep file it comes from (the axis value, a "set" entry) or else in the base
/// study, naming the variants it concerns. True when every variant is valid.
bool validateVariants(const SweepFile& f, const std::vector<Variant>& variants, const PluginRegistry& registry,
                      sdk::Diagnostics& diag);

/// Writes each variant's study file (atomically); an error text or empty.
std::string writeVariantStudies(const std::vector<Variant>& variants);

}  // namespace protoplan::app::sweep
