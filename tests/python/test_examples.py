"""The Python example runs, checks its J against the renderer's, and writes its figure."""
import os
import subprocess
import sys


def run_example(source_dir, script, out):
    """Runs examples/python/<script> writing `out`; its stdout, after a zero exit."""
    p = subprocess.run([sys.executable, os.path.join(source_dir, "examples", "python", script),
                        str(out)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return p.stdout


def test_footprint_ellipses_example(tmp_path, source_dir):
    out = tmp_path / "figure.png"
    stdout = run_example(source_dir, "footprint_ellipses.py", out)
    assert "72 footprints" in stdout
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20000
    assert [f.name for f in tmp_path.iterdir()] == ["figure.png"]  # no temporary left behind


def test_tangent_seam_example(tmp_path, source_dir):
    out = tmp_path / "seam.png"
    assert "5 seam vertices: MikkTSpace splits 5" in run_example(source_dir, "tangent_seam.py",
                                                                 out)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert [f.name for f in tmp_path.iterdir()] == ["seam.png"]
