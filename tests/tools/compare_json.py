#!/usr/bin/env python3
"""Runs a command and compares the JSON it prints with a golden file.

Usage: compare_json.py GOLDEN [--ignore KEY,KEY] [--rtol R] [--update] -- CMD ARGS...

Numbers agree to a relative tolerance (default 1e-9, with an absolute floor of 1e-12 times the
largest number in the document); strings, booleans, keys and array lengths exactly; keys in
--ignore (e.g. file paths that depend on the build tree) are skipped at any depth. The command
must exit 0. --update rewrites GOLDEN from the command's output instead (to regenerate
deliberately changed outputs: say why in the commit).
"""
import json
import subprocess
import sys


def largest(x):
    if isinstance(x, bool):
        return 0.0
    if isinstance(x, (int, float)):
        return abs(float(x))
    if isinstance(x, dict):
        return max([largest(v) for v in x.values()] + [0.0])
    if isinstance(x, list):
        return max([largest(v) for v in x] + [0.0])
    return 0.0


def compare(a, b, path, ignore, rtol, atol, errors):
    if isinstance(a, dict) and isinstance(b, dict):
        keys_a = {k for k in a if k not in ignore}
        keys_b = {k for k in b if k not in ignore}
        for k in sorted(keys_a ^ keys_b):
            errors.append(f"{path}.{k}: only in {'output' if k in keys_a else 'golden'}")
        for k in sorted(keys_a & keys_b):
            compare(a[k], b[k], f"{path}.{k}", ignore, rtol, atol, errors)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            errors.append(f"{path}: {len(a)} elements, golden {len(b)}")
        for i, (x, y) in enumerate(zip(a, b)):
            compare(x, y, f"{path}[{i}]", ignore, rtol, atol, errors)
    elif (isinstance(a, (int, float)) and not isinstance(a, bool) and
          isinstance(b, (int, float)) and not isinstance(b, bool)):
        if abs(a - b) > max(rtol * max(abs(a), abs(b)), atol):
            errors.append(f"{path}: {a!r}, golden {b!r}")
    elif a != b:
        errors.append(f"{path}: {a!r}, golden {b!r}")


def main(argv):
    if "--" not in argv:
        raise SystemExit(__doc__)
    opts, cmd = argv[:argv.index("--")], argv[argv.index("--") + 1:]
    golden, ignore, rtol, update = opts[0], set(), 1e-9, False
    i = 1
    while i < len(opts):
        if opts[i] == "--ignore":
            ignore = set(opts[i + 1].split(","))
            i += 2
        elif opts[i] == "--rtol":
            rtol = float(opts[i + 1])
            i += 2
        elif opts[i] == "--update":
            update, i = True, i + 1
        else:
            raise SystemExit(f"unknown option {opts[i]}")
    run = subprocess.run(cmd, capture_output=True, text=True)
    if run.returncode != 0:
        print(f"{' '.join(cmd)}: exit {run.returncode}\n{run.stderr}")
        return 1
    out = json.loads(run.stdout)
    if update:
        with open(golden, "w", encoding="utf-8") as f:
            json.dump(out, f, indent=2)
            f.write("\n")
        print(f"rewrote {golden}")
        return 0
    with open(golden, encoding="utf-8") as f:
        want = json.load(f)
    errors = []
    compare(out, want, "$", ignore, rtol, 1e-12 * max(largest(want), 1.0), errors)
    for e in errors[:50]:
        print(e)
    print(f"compare_json: {len(errors)} differences from {golden}")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
