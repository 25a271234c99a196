#!/usr/bin/env python3
"""Every public declaration of the SDK's headers is documented.

A declaration at namespace scope or in the public or protected part of a class (the check-then-
hook do*() hooks are the contract too) needs a doc comment: `///` lines right above it, or a
trailing `///<`. Destructors, deleted or defaulted special members, access labels and the
closing lines of a scope need none; a member in a group may share the group's comment when the
comment line ends with ':' (the group's members follow on consecutive lines).
Also checked: declarations with a one-line body or brace initialiser (`bool empty() const { ... }`,
`enum class E { A, B };`, `Aabb box{...};`), members of nested classes, and public macros
(`#define PROTOPLAN_X`; helpers ending in '_' are private). Forward declarations need none (the
definition carries the comment); the members of a class nested in a private part are private.
Headers are the *.h and *.h.in files under the directory.
Usage: check_sdk_docs.py SDK_INCLUDE_DIR   (exit 1 and a list of FILE:LINE when one lacks it)
"""
import os
import re
import sys

EXEMPT = re.compile(r"^\s*(virtual\s+)?~\w+\(\)|=\s*delete;|=\s*default;|^\s*(public|private|protected):|^\s*}|^\s*#|"
                    r"^\s*//|^\s*namespace\b|^\s*using namespace|^\s*friend\b|^\s*template\s*<|^\s*$|^\s*\)|^\s*static_assert")
FORWARD = re.compile(r"^\s*(class|struct)\s+\w+;\s*$")
MACRO = re.compile(r"^\s*#\s*define\s+PROTOPLAN_\w*[A-Za-z0-9]\b")
DECL = re.compile(r"^(?P<ind> *)(?!return\b)[A-Za-z_~][\w:<>,\s\*&\[\]\(\)=\.'\"-]*(;|\{|\)\s*const|,)\s*(//.*)?$")


def without_bodies(line):
    """The line with its one-line `{...}` bodies and initialisers (and a trailing comment) removed,
    ending in ';' where a body was: `bool empty() const { return x; }` -> `bool empty() const;`."""
    code = re.sub(r"\s*//.*$", "", line)
    out = code
    while True:
        shorter = re.sub(r"\{[^{}]*\}", "", out)
        if shorter == out:
            break
        out = shorter
    if out != code:
        out = out.rstrip()
        if not out.endswith(";"):
            out += ";"
    return out


def check(path):
    lines = open(path, encoding="utf-8").read().split("\n")
    problems = []
    # [indent, kind, access, hidden] of the classes we are in (hidden: nested in a private part)
    scopes = []
    depth_skip = None  # indentation of a body we are skipping (function bodies, enum lists)
    group = False
    for i, raw in enumerate(lines):
        line = raw.rstrip()
        ind = len(line) - len(line.lstrip())
        if depth_skip is not None:
            if ind <= depth_skip and line.strip().startswith("}"):
                depth_skip = None
            continue
        if i > 0 and lines[i - 1].rstrip().endswith("\\"):
            continue  # the continuation of a macro
        stripped = line.strip()
        m = re.match(r"^\s*(class|struct)\s+(\w+)[^;]*\{\s*$", line)
        while scopes and ind <= scopes[-1][0] and stripped.startswith("}"):
            scopes.pop()
            break
        if stripped in ("public:", "private:", "protected:"):
            if scopes:
                scopes[-1][2] = stripped[:-1]
            continue
        in_hidden = bool(scopes) and (scopes[-1][2] == "private" or scopes[-1][3])
        if MACRO.match(line):
            if not (i > 0 and lines[i - 1].strip().startswith("///")):
                problems.append(f"{path}:{i + 1}: {stripped}")
            continue
        if not stripped or EXEMPT.search(line) or FORWARD.match(line):
            if stripped.startswith("///") and stripped.endswith(":"):
                group = True
            elif not stripped.startswith("//"):
                group = False if not stripped else group
            continue
        is_decl = ind <= 4 + 4 * max(0, len(scopes) - 1) and ind % 4 == 0 and (DECL.match(without_bodies(line)) or m)
        documented = "///<" in line
        j = i - 1
        while j >= 0 and lines[j].strip().startswith("template"):
            j -= 1
        if j >= 0 and lines[j].strip().startswith("///"):
            documented = True
        if group and j >= 0 and not lines[j].strip() == "":
            documented = True
        if is_decl and not in_hidden and not documented:
            problems.append(f"{path}:{i + 1}: {stripped}")
        if not (j >= 0 and (lines[j].strip().startswith("///") or group)):
            group = False
        if m:
            scopes.append([ind, m.group(1), "private" if m.group(1) == "class" else "public", in_hidden])
            continue
        # A one-line-opened body that is not a class: a function body or an enum list, skipped.
        if stripped.endswith("{") and not stripped.startswith("enum"):
            depth_skip = ind
        elif stripped.startswith("enum") and stripped.endswith("{"):
            depth_skip = ind
    return problems


def main():
    root = sys.argv[1]
    problems = []
    for d, _, files in os.walk(root):
        for f in sorted(files):
            if f.endswith(".h") or f.endswith(".h.in"):
                problems += check(os.path.join(d, f))
    for p in problems:
        print(p)
    print(f"{len(problems)} undocumented public declarations", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
