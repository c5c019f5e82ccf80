#!/usr/bin/env python3
"""The include graph against the module order of docs/architecture.md.

Every source and header of a module (include/dgtex/<m>/, src/<m>/) may reach — directly or
through any chain of includes — only headers of its own module and of the modules the table
between the "layers" markers in docs/architecture.md lets it use. Private headers under
src/internal/ belong to no module: they are followed, so a module reaches whatever they
include. An include by relative path upwards ("../") is an error anywhere in src/ and include/.

Usage: check_includes.py ROOT   (exit 0: clean; 1: violations, each printed with its chain)
"""
import os
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def layers(root):
    text = open(os.path.join(root, "docs", "architecture.md"), encoding="utf-8").read()
    m = re.search(r"<!-- layers -->(.*?)<!-- /layers -->", text, re.S)
    if not m:
        raise SystemExit("docs/architecture.md: no <!-- layers --> table")
    allowed = {}
    for line in m.group(1).splitlines():
        cells = [c.strip().strip("`") for c in line.strip().strip("|").split("|")]
        if len(cells) != 2 or not re.fullmatch(r"[a-z]+", cells[0]):
            continue
        deps = [d.strip().strip("`") for d in cells[1].split(",")]
        allowed[cells[0]] = {d for d in deps if re.fullmatch(r"[a-z]+", d)}
    return allowed


def module_of(root, path):
    rel = os.path.relpath(path, root).split(os.sep)
    if rel[0] == "include" and len(rel) > 3 and rel[1] == "dgtex":
        return rel[2]
    if rel[0] == "src" and len(rel) > 2 and rel[1] != "internal":
        return rel[1]
    return None  # src/internal and anything else: transparent


def resolve(root, including, name):
    for base in (os.path.join(root, "include"), os.path.join(root, "src"),
                 os.path.dirname(including)):
        p = os.path.normpath(os.path.join(base, name))
        if os.path.isfile(p):
            return p
    return None  # a third-party header


def main(root):
    root = os.path.abspath(root)
    allowed = layers(root)
    files = []
    for top in ("include", "src"):
        for d, _, names in os.walk(os.path.join(root, top)):
            files += [os.path.join(d, n) for n in sorted(names)
                      if n.endswith((".hpp", ".cpp", ".h"))]
    includes = {}
    errors = []
    for f in files:
        text = open(f, encoding="utf-8").read()
        includes[f] = []
        for name in INCLUDE.findall(text):
            if name.startswith("../") or "/../" in name:
                errors.append(f"{os.path.relpath(f, root)}: includes \"{name}\" by an upward "
                              "relative path (shared private headers belong in src/internal/)")
            p = resolve(root, f, name)
            if p:
                includes[f].append(p)
    for m in sorted({module_of(root, f) for f in files} - {None} - set(allowed)):
        errors.append(f"module {m}: not in docs/architecture.md's layers table")
    for f in files:
        own = module_of(root, f)
        if own is None or own not in allowed:
            continue
        ok = allowed[own] | {own}
        # Breadth-first over everything f reaches, keeping one chain to each header.
        chain = {f: [f]}
        todo = [f]
        while todo:
            cur = todo.pop(0)
            for nxt in includes.get(cur, []):
                if nxt in chain:
                    continue
                chain[nxt] = chain[cur] + [nxt]
                todo.append(nxt)
                m = module_of(root, nxt)
                if m is not None and m not in ok:
                    path = " -> ".join(os.path.relpath(p, root) for p in chain[nxt])
                    errors.append(f"{os.path.relpath(f, root)} ({own}) reaches {m}: {path}")
    for e in errors:
        print(e)
    print(f"check_includes: {len(files)} files, {len(errors)} violations")
    return 1 if errors else 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        raise SystemExit(__doc__)
    sys.exit(main(sys.argv[1]))
