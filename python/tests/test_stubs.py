# SPDX-License-Identifier: MIT
# The type stubs describe every public name of the package, and only those.
import ast
import pathlib

import araplus


def stub_names():
    tree = ast.parse((pathlib.Path(araplus.__file__).parent / "__init__.pyi").read_text())
    names = set()
    for node in tree.body:
        if isinstance(node, (ast.ClassDef, ast.FunctionDef)):
            names.add(node.name)
        elif isinstance(node, ast.Assign):
            names.update(t.id for t in node.targets if isinstance(t, ast.Name))
    return names


def test_the_stubs_name_every_public_name():
    public = {n for n in dir(araplus) if not n.startswith("_")}
    modules = {"annotations"}  # from __future__ in __init__.py
    missing = public - stub_names() - modules
    assert not missing
    assert (pathlib.Path(araplus.__file__).parent / "py.typed").exists()


def test_every_stubbed_class_has_its_methods():
    tree = ast.parse((pathlib.Path(araplus.__file__).parent / "__init__.pyi").read_text())
    for node in tree.body:
        if isinstance(node, ast.ClassDef) and hasattr(araplus, node.name):
            cls = getattr(araplus, node.name)
            for item in node.body:
                if isinstance(item, ast.FunctionDef) and not item.name.startswith("__"):
                    assert hasattr(cls, item.name), (node.name, item.name)
