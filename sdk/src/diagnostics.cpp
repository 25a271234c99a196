#include "protoplan/diagnostics.h"

namespace protoplan::sdk {

std::string Diagnostic::format() const {
    std::string out;
    if (!file.empty()) {
        out += file;
        if (line > 0) {
            // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "x" + std::string.
            out += ':';
            out += std::to_string(line);
            if (column > 0) {
                out += ':';
                out += std::to_string(column);
            }
        }
        out += ": ";
    }
    switch (severity) {
        case Severity::Error: out += "error: "; break;
        case Severity::Warning: out += "warning: "; break;
        case Severity::Note: out += "note: "; break;
    }
    if (!pointer.empty()) out += pointer + ": ";
    out += message;
    return out;
}

void Diagnostics::error(std::string pointer, std::string message) {
    items_.push_back({Severity::Error, {}, 0, 0, std::move(pointer), std::move(message)});
}

void Diagnostics::warning(std::string pointer, std::string message) {
    items_.push_back({Severity::Warning, {}, 0, 0, std::move(pointer), std::move(message)});
}

void Diagnostics::add(Diagnostic d) { items_.push_back(std::move(d)); }

void Diagnostics::append(const Diagnostics& other, const std::string& pointerPrefix) {
    for (Diagnostic d : other.items_) {
        if (!pointerPrefix.empty()) d.pointer = pointerPrefix + d.pointer;
        items_.push_back(std::move(d));
    }
}

bool Diagnostics::hasErrors() const { return errorCount() > 0; }

int Diagnostics::errorCount() const {
    int n = 0;
    for (const auto& d : items_) n += d.severity == Severity::Error;
    return n;
}

void Diagnostics::setFile(const std::string& file) {
    for (auto& d : items_)
        if (d.file.empty()) d.file = file;
}

std::string Diagnostics::format() const {
    std::string out;
    for (const auto& d : items_) out += d.format() + "\n";
    return out;
}

std::string joinNames(const std::vector<std::string>& names) {
    if (names.empty()) return "(none)";
    std::string out;
    for (std::size_t i = 0; i < names.size(); ++i) {
        if (i) out += ", ";
        out += names[i];
    }
    return out;
}

}  // namespace protoplan::sdk
