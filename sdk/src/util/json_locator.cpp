#include "protoplan/util/json_locator.h"

#include "protoplan/params.h"

#include <cctype>

namespace protoplan::sdk {

JsonLocator::JsonLocator(std::string_view text) : text_(text) {
    skipSpace();
    if (i_ < text_.size()) scanValue("");
}

SourcePos JsonLocator::position(std::string_view text, std::size_t offset) {
    SourcePos p{1, 1};
    for (std::size_t k = 0; k < offset && k < text.size(); ++k) {
        if (text[k] == '\n') {
            ++p.line;
            p.column = 1;
        } else {
            ++p.column;
        }
    }
    return p;
}

void JsonLocator::skipSpace() {
    while (i_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[i_]))) ++i_;
}

void JsonLocator::scanString() {
    ++i_;  // opening quote
    while (i_ < text_.size() && text_[i_] != '"') i_ += text_[i_] == '\\' ? 2 : 1;
    ++i_;
}

void JsonLocator::scanValue(const std::string& pointer) {
    skipSpace();
    values_[pointer] = i_;
    if (i_ >= text_.size()) return;
    const char c = text_[i_];
    if (c == '{') {
        ++i_;
        for (;;) {
            skipSpace();
            if (i_ >= text_.size() || text_[i_] == '}') break;
            if (text_[i_] == ',') {
                ++i_;
                continue;
            }
            const std::size_t keyStart = i_;
            scanString();
            // The key as written (escapes are not decoded): a key with escapes is found at its
            // nearest ancestor's place, which is good enough for a message.
            std::string key(text_.substr(keyStart + 1, i_ - keyStart - 2));
            const std::string child = sdk::childPointer(pointer, key);
            keys_[child] = keyStart;
            skipSpace();
            if (i_ < text_.size() && text_[i_] == ':') ++i_;
            scanValue(child);
        }
        ++i_;
    } else if (c == '[') {
        ++i_;
        std::size_t index = 0;
        for (;;) {
            skipSpace();
            if (i_ >= text_.size() || text_[i_] == ']') break;
            if (text_[i_] == ',') {
                ++i_;
                continue;
            }
            scanValue(sdk::childPointer(pointer, index++));
        }
        ++i_;
    } else if (c == '"') {
        scanString();
    } else {
        while (i_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[i_])) &&
               text_[i_] != ',' && text_[i_] != '}' && text_[i_] != ']')
            ++i_;
    }
}

SourcePos JsonLocator::value(const std::string& pointer) const {
    std::string p = pointer;
    for (;;) {
        auto it = values_.find(p);
        if (it != values_.end()) return position(text_, it->second);
        if (p.empty()) return {};
        p = p.substr(0, p.rfind('/'));
    }
}

SourcePos JsonLocator::key(const std::string& pointer) const {
    auto it = keys_.find(pointer);
    if (it != keys_.end()) return position(text_, it->second);
    return value(pointer);
}

}  // namespace protoplan::sdk
