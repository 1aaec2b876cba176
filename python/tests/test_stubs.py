"""The hand-written stubs describe the compiled module as it is: every name and method the
module has is in `_core.pyi`, and nothing else is."""

import ast
from pathlib import Path

from vortex_apf import _core

STUB = Path(_core.__file__).with_name("_core.pyi")
if not STUB.exists():  # an editable install: the stub stays in the source tree
    STUB = Path(__file__).resolve().parents[1] / "python" / "vortex_apf" / "_core.pyi"


def stub_names():
    tree = ast.parse(STUB.read_text())
    functions = {n.name for n in tree.body if isinstance(n, ast.FunctionDef)}
    classes = {
        n.name: {m.name for m in n.body if isinstance(m, ast.FunctionDef)}
        for n in tree.body
        if isinstance(n, ast.ClassDef)
    }
    return functions, classes


def test_the_stub_lists_what_the_module_has():
    functions, classes = stub_names()
    public = {n for n in dir(_core) if not n.startswith("_")}
    assert public == functions | set(classes)
    for name, methods in classes.items():
        have = {m for m in dir(getattr(_core, name)) if not m.startswith("_")}
        assert have == methods, name
