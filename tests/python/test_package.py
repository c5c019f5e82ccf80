"""The package itself: its version, its stub (every public name, the Status codes), docstrings."""
import ast
import os

import dgtex
from conftest import run


def test_version_is_the_libraries(cli):
    code, out, _ = run([cli, "--version"])
    assert code == 0
    assert out.strip() == "dgtex " + dgtex.__version__


def stub():
    path = os.path.join(os.path.dirname(dgtex.__file__), "__init__.pyi")
    return ast.parse(open(path, encoding="utf-8").read())


def test_the_stub_declares_every_public_name_and_nothing_else():
    tree = stub()
    declared = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            declared.add(node.name)
        elif isinstance(node, ast.AnnAssign):
            declared.add(node.target.id)
    public = set(dgtex.__all__)
    assert public - declared == set(), "missing from the stub"
    helpers = {"_Batch", "Surface", "__version__"}
    assert declared - public - helpers == set(), "in the stub but not the package"


def test_the_stubs_status_codes_are_the_librarys():
    cls = next(n for n in stub().body if isinstance(n, ast.ClassDef) and n.name == "Status")
    codes = {a.targets[0].id: a.value.value for a in cls.body if isinstance(a, ast.Assign)}
    assert codes == {s.name: int(s) for s in dgtex.Status}


def test_every_public_callable_has_a_docstring():
    for name in dgtex.__all__:
        obj = getattr(dgtex, name)
        if callable(obj):
            assert (obj.__doc__ or "").strip(), name


def test_the_readme_python_example_runs(source_dir, capsys):
    text = open(os.path.join(source_dir, "README.md"), encoding="utf-8").read()
    section = text.split("## Using it from Python", 1)[1]
    code = section.split("```python", 1)[1].split("```", 1)[0]
    exec(compile(code, "README.md", "exec"), {})
    out = capsys.readouterr().out
    assert out.strip().endswith("True")
