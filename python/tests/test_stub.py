# The type stub documents what the compiled module documents: the same names and docstrings.
import ast
import inspect
import pathlib

import covariant

STUB = pathlib.Path(covariant.__file__).with_name("__init__.pyi")


def stub_docstrings():
    """{name: docstring} of the stub's functions, classes, methods and properties."""
    tree = ast.parse(STUB.read_text())
    docs = {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            docs[node.name] = ast.get_docstring(node)
        if isinstance(node, ast.ClassDef):
            body = node.body
            for k, item in enumerate(body):
                if isinstance(item, ast.FunctionDef):
                    docs[node.name + "." + item.name] = ast.get_docstring(item)
                if isinstance(item, ast.AnnAssign) and k + 1 < len(body) and \
                        isinstance(body[k + 1], ast.Expr):
                    docs[node.name + "." + item.target.id] = inspect.cleandoc(body[k + 1].value.value)
    return docs


def runtime_docstring(name):
    target = covariant
    for part in name.split("."):
        target = getattr(target, part)
    doc = target.__doc__ or ""
    # pybind11 puts the signature on the first line of functions and methods.
    if callable(target) and not isinstance(target, type):
        doc = doc.split("\n", 1)[1] if doc.startswith(name.split(".")[-1] + "(") else doc
    return inspect.cleandoc(doc.strip())


def test_every_public_name_is_in_the_stub():
    docs = stub_docstrings()
    for name in covariant.__all__:
        assert name in docs, name
    for name in dir(covariant.Scene):
        if not name.startswith("_"):
            assert "Scene." + name in docs, name


def test_the_stubs_docstrings_are_the_modules():
    for name, doc in stub_docstrings().items():
        if name == "Scene.__init__":
            continue
        assert doc is not None, name
        # The same words; the stub may wrap them at other places.
        assert runtime_docstring(name).split() == doc.split(), name
