#pragma once

// The run folder (`--out DIR`), checked and created before anything is loaded or planned, so
// that a folder that cannot take the outputs is bad input (exit 2) at once rather than an
// error after the planning: an existing file, a device (/dev/full), a folder without write
// permission.

#include <string>

namespace protoplan::app::cli {

/// Creates `dir` (and its parents) when missing and checks that it is a folder this process
/// can create files in (a temporary file is made and removed). Returns "" or why not, naming
/// `dir`. Also removes temporaries a killed earlier run may have left there (".NAME.tmp-XXXXXX"
/// files and folders of the outputs' names only).
std::string prepareOutputDirectory(const std::string& dir);

}  // namespace protoplan::app::cli
