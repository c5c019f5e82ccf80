#!/usr/bin/env python3
"""check_includes.py must fail on a tree that breaks the layers, and say exactly why."""
import os
import subprocess
import sys

here = os.path.dirname(os.path.abspath(__file__))
script = os.path.join(here, "check_includes.py")
run = subprocess.run([sys.executable, script, os.path.join(here, "data", "bad")],
                     capture_output=True, text=True)
expected = [
    'src/low/c.cpp: includes "../high/x.hpp" by an upward relative path (shared private '
    "headers belong in src/internal/)",
    "module orphan: not in docs/architecture.md's layers table",
    "src/low/c.cpp (low) reaches high: src/low/c.cpp -> src/internal/bridge.hpp -> "
    "include/dgtex/high/b.hpp",
    "check_includes: 5 files, 3 violations",
]
lines = run.stdout.splitlines()
ok = run.returncode == 1 and lines == expected
if not ok:
    print("exit", run.returncode, "\n" + run.stdout + run.stderr)
    print("expected exit 1 and:\n" + "\n".join(expected))
print("1 passed, 0 failed" if ok else "0 passed, 1 failed")
sys.exit(0 if ok else 1)
