#include "protoplan/util/json_text.h"

#include "protoplan/params.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <regex>
#include <sys/stat.h>
#include <unistd.h>
#include <unordered_map>

namespace protoplan::sdk {
namespace {

constexpr std::uint32_t kNone = 0xffffffffu;

// One value of the document: where it starts, its parent, and the key or index naming it.
struct Node {
    std::size_t value = 0;
    std::size_t keyOffset = std::size_t(-1);  // the key's opening quote
    std::uint32_t parent = kNone;
    char kind = 's';  // 'o' object, 'a' array, 's' anything else
};

struct ObjectKey {
    std::uint32_t parent;
    std::string_view key;
    bool operator==(const ObjectKey& o) const { return parent == o.parent && key == o.key; }
};
struct ObjectKeyHash {
    std::size_t operator()(const ObjectKey& k) const {
        return std::hash<std::string_view>()(k.key) * 31u + k.parent;
    }
};

std::string withThousands(std::size_t n) {
    std::string s = std::to_string(n);
    for (int i = int(s.size()) - 3; i > 0; i -= 3) s.insert(std::size_t(i), ",");
    return s;
}

std::string unescapeToken(std::string_view t) {
    std::string out;
    out.reserve(t.size());
    for (std::size_t i = 0; i < t.size(); ++i) {
        if (t[i] == '~' && i + 1 < t.size() && (t[i + 1] == '0' || t[i + 1] == '1')) {
            out += t[i + 1] == '0' ? '~' : '/';
            ++i;
        } else {
            out += t[i];
        }
    }
    return out;
}

}  // namespace

struct JsonText::Impl {
    std::string text;
    nlohmann::json json;
    std::vector<JsonProblem> problems;
    bool positions = true;
    std::vector<Node> nodes;
    std::unordered_map<ObjectKey, std::uint32_t, ObjectKeyHash> members;
    std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> elements;  // per array node
    std::vector<std::size_t> lineStarts;

    std::size_t i = 0;
    bool tooDeep = false;
    std::size_t overflowAt = std::size_t(-1);
    std::string overflowToken;
    struct Duplicate {
        std::size_t offset, firstOffset;
        std::string pointer, key;
    };
    std::vector<Duplicate> duplicates;

    SourcePos position(std::size_t offset) const {
        offset = std::min(offset, text.size());
        const auto it = std::upper_bound(lineStarts.begin(), lineStarts.end(), offset);
        const std::size_t line = std::size_t(it - lineStarts.begin());  // >= 1: lineStarts[0] == 0
        return {int(line), int(offset - lineStarts[line - 1] + 1)};
    }

    void skipSpace() {
        while (i < text.size() && (text[i] == ' ' || text[i] == '\t' || text[i] == '\n' || text[i] == '\r')) ++i;
    }
    void skipString() {
        ++i;
        while (i < text.size() && text[i] != '"') i += text[i] == '\\' ? 2 : 1;
        i = std::min(i + 1, text.size());
    }
    std::uint32_t add(std::uint32_t parent, std::size_t keyOffset) {
        if (!positions) return 0;
        Node n;
        n.parent = parent;
        n.keyOffset = keyOffset;
        nodes.push_back(n);
        return std::uint32_t(nodes.size() - 1);
    }

    // An open array or object: its node, the members so far (for duplicates), the token of
    // the member being read (for the pointers of problems).
    struct Frame {
        std::uint32_t node;
        bool object;
        std::uint32_t count = 0;
        std::unordered_map<std::string_view, std::size_t> keys;  // key -> offset of its first use
        std::string_view token;
    };

    std::string stackPointer(const std::vector<Frame>& stack) const {
        std::string out;
        for (const auto& f : stack) out = f.object ? childPointer(out, std::string(f.token)) : childPointer(out, std::size_t(f.count - 1));
        return out;
    }

    // Starts the value of node `id` at the current place; opens a frame for a container.
    void begin(std::uint32_t id, std::vector<Frame>& stack, int maxDepth) {
        skipSpace();
        if (positions) nodes[id].value = i;
        if (i >= text.size()) return;
        const char c = text[i];
        if (c == '{' || c == '[') {
            if (int(stack.size()) >= maxDepth) {
                tooDeep = true;
                return;
            }
            if (positions) nodes[id].kind = c == '{' ? 'o' : 'a';
            stack.push_back({id, c == '{'});
            ++i;
        } else if (c == '"') {
            skipString();
        } else {
            const std::size_t start = i;
            while (i < text.size() && text[i] != ',' && text[i] != '}' && text[i] != ']' && text[i] != ' ' && text[i] != '\n' &&
                   text[i] != '\t' && text[i] != '\r')
                ++i;
            if (i == start && c != ',' && c != '}' && c != ']') ++i;  // always make progress
            if ((c == '-' || (c >= '0' && c <= '9')) && overflowAt == std::size_t(-1)) {
                const std::string token(text.substr(start, std::min<std::size_t>(i - start, 400)));
                const double v = std::strtod(token.c_str(), nullptr);
                if (std::isinf(v)) {
                    overflowAt = start;
                    overflowToken = token.size() > 40 ? token.substr(0, 40) + "..." : token;
                }
            }
        }
    }

    void scan(int maxDepth) {
        lineStarts.push_back(0);
        for (std::size_t k = 0; k < text.size(); ++k)
            if (text[k] == '\n') lineStarts.push_back(k + 1);
        std::vector<Frame> stack;
        skipSpace();
        if (i >= text.size()) return;
        begin(add(kNone, std::size_t(-1)), stack, maxDepth);
        while (!stack.empty() && !tooDeep) {
            skipSpace();
            if (i >= text.size()) break;
            const char c = text[i];
            if (c == '}' || c == ']') {
                ++i;
                stack.pop_back();
                continue;
            }
            if (c == ',' || c == ':') {
                ++i;
                continue;
            }
            Frame& f = stack.back();
            const std::uint32_t parent = f.node;
            if (f.object) {
                if (c != '"') {
                    ++i;
                    continue;
                }
                const std::size_t keyStart = i;
                skipString();
                const std::size_t len = i >= keyStart + 2 ? i - keyStart - 2 : 0;
                const std::string_view key(text.data() + keyStart + 1, len);
                ++f.count;
                f.token = key;
                skipSpace();
                if (i < text.size() && text[i] == ':') ++i;
                const std::uint32_t id = add(parent, keyStart);
                if (const auto [it, fresh] = f.keys.emplace(key, keyStart); !fresh) {
                    if (duplicates.size() < 1000) duplicates.push_back({keyStart, it->second, stackPointer(stack), std::string(key)});
                } else if (positions) {
                    members.emplace(ObjectKey{parent, key}, id);
                }
                begin(id, stack, maxDepth);
            } else {
                ++f.count;
                const std::uint32_t id = add(parent, std::size_t(-1));
                if (positions) elements[parent].push_back(id);
                begin(id, stack, maxDepth);
            }
        }
    }

    // The node a pointer names, or its nearest existing ancestor.
    std::uint32_t find(std::string_view pointer, bool& exact) const {
        exact = false;
        if (nodes.empty()) return kNone;
        std::uint32_t cur = 0;
        std::size_t p = 0;
        while (p < pointer.size()) {
            if (pointer[p] != '/') return cur;
            const std::size_t end = std::min(pointer.find('/', p + 1), pointer.size());
            const std::string token = unescapeToken(pointer.substr(p + 1, end - p - 1));
            p = end;
            const Node& n = nodes[cur];
            if (n.kind == 'o') {
                const auto it = members.find(ObjectKey{cur, token});
                if (it == members.end()) return cur;
                cur = it->second;
            } else if (n.kind == 'a') {
                if (token.empty() || token.size() > 9 || token.find_first_not_of("0123456789") != std::string::npos) return cur;
                const auto it = elements.find(cur);
                const std::size_t index = std::stoul(token);
                if (it == elements.end() || index >= it->second.size()) return cur;
                cur = it->second[index];
            } else {
                return cur;
            }
        }
        exact = true;
        return cur;
    }
};

JsonText::JsonText(std::string text, const JsonLimits& limits) : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.text = std::move(text);
    m.positions = limits.positions;
    auto problem = [&](std::size_t offset, std::string pointer, std::string message) {
        m.problems.push_back({offset, SourcePos{}, std::move(pointer), std::move(message)});
    };
    if (m.text.size() > limits.maxBytes) {
        m.lineStarts = {0};
        problem(0, "", limits.what + " is " + withThousands(m.text.size()) + " bytes, more than the limit of " +
                           withThousands(limits.maxBytes) + " bytes");
        m.problems.back().pos = {1, 1};
        return;
    }
    m.scan(std::max(1, limits.maxDepth));
    if (m.tooDeep) {
        problem(m.i, "", "arrays and objects nested deeper than " + std::to_string(limits.maxDepth) + " levels, the limit for " +
                             limits.what);
    } else {
        try {
            m.json = nlohmann::json::parse(m.text);
        } catch (const nlohmann::json::parse_error& e) {
            // nlohmann's message carries its own prefix and position; keep only the reason.
            std::string what = e.what();
            static const std::regex prefix(R"(^\[json\.exception\.[a-z_]+\.\d+\] (parse error( at line \d+, column \d+)?: )?)");
            what = std::regex_replace(what, prefix, "");
            problem(e.byte > 0 ? e.byte - 1 : 0, "", "not valid JSON: " + what);
        } catch (const nlohmann::json::exception& e) {
            if (m.overflowAt != std::size_t(-1))
                problem(m.overflowAt, "", "number " + m.overflowToken + " is beyond the range of a double (magnitude at most 1.8e308)");
            else
                problem(0, "", std::string("not valid JSON: ") + e.what());
        }
        if (m.problems.empty())
            for (const auto& d : m.duplicates) {
                const SourcePos first = m.position(d.firstOffset);
                problem(d.offset, d.pointer,
                        "duplicate key \"" + d.key + "\" (first at line " + std::to_string(first.line) + ", column " +
                            std::to_string(first.column) + "); a key may appear only once in an object");
            }
    }
    for (auto& p : m.problems) p.pos = m.position(p.offset);
    if (!m.problems.empty()) m.json = nullptr;
}

JsonText::~JsonText() = default;
JsonText::JsonText(JsonText&&) noexcept = default;
JsonText& JsonText::operator=(JsonText&&) noexcept = default;

bool JsonText::ok() const { return impl_->problems.empty(); }
const std::vector<JsonProblem>& JsonText::problems() const { return impl_->problems; }
const nlohmann::json& JsonText::json() const { return impl_->json; }
nlohmann::json& JsonText::json() { return impl_->json; }
const std::string& JsonText::text() const { return impl_->text; }
SourcePos JsonText::position(std::size_t offset) const { return impl_->position(offset); }

SourcePos JsonText::value(std::string_view pointer) const {
    bool exact = false;
    const std::uint32_t n = impl_->find(pointer, exact);
    if (n == kNone) return {};
    return impl_->position(impl_->nodes[n].value);
}

SourcePos JsonText::key(std::string_view pointer) const {
    bool exact = false;
    const std::uint32_t n = impl_->find(pointer, exact);
    if (n == kNone) return {};
    const Node& node = impl_->nodes[n];
    return impl_->position(exact && node.keyOffset != std::size_t(-1) ? node.keyOffset : node.value);
}

std::optional<std::string> readRegularFile(const std::string& path, std::size_t maxBytes, std::string& error) {
    // O_NONBLOCK: opening a FIFO must not wait for a writer; cleared before reading.
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        const int e = errno;
        struct stat st {};
        if (e == ENOENT) error = "does not exist";
        else if (e == EISDIR || (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))) error = "is a directory, not a file";
        else if (e == ELOOP) error = "cannot be read: a loop of symbolic links";
        else error = std::string("cannot be read: ") + std::strerror(e);
        return std::nullopt;
    }
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        error = S_ISDIR(st.st_mode)  ? "is a directory, not a file"
                : S_ISFIFO(st.st_mode) ? "is not a regular file (a FIFO)"
                : S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode) ? "is not a regular file (a device)"
                : S_ISSOCK(st.st_mode) ? "is not a regular file (a socket)"
                                       : "is not a regular file";
        ::close(fd);
        return std::nullopt;
    }
    if (std::size_t(st.st_size) > maxBytes) {
        error = "is " + withThousands(std::size_t(st.st_size)) + " bytes, more than the limit of " + withThousands(maxBytes) + " bytes";
        ::close(fd);
        return std::nullopt;
    }
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
    std::string out;
    out.reserve(std::size_t(st.st_size));
    char buf[65536];
    for (;;) {
        const ssize_t n = ::read(fd, buf, sizeof buf);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            error = std::string("cannot be read: ") + std::strerror(errno);
            ::close(fd);
            return std::nullopt;
        }
        if (n == 0) break;
        if (out.size() + std::size_t(n) > maxBytes) {  // grew while being read
            error = "is more than the limit of " + withThousands(maxBytes) + " bytes";
            ::close(fd);
            return std::nullopt;
        }
        out.append(buf, std::size_t(n));
    }
    ::close(fd);
    return out;
}

}  // namespace protoplan::sdk
