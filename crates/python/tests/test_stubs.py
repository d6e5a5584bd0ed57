"""The type stubs (meridian.pyi, shipped in the wheel) name exactly what the module exports,
and every export has a docstring with an example."""

import ast
import inspect
import pathlib

import meridian

STUB = pathlib.Path(__file__).resolve().parents[1] / "meridian.pyi"


def stub_names():
    tree = ast.parse(STUB.read_text())
    names = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, ast.Assign):
            names.update(t.id for t in node.targets if isinstance(t, ast.Name))
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
    return names - {"Path", "F64", "F32", "I64", "ArrayLike"}


def test_stubs_match_the_module():
    # `meridian.meridian` is the compiled submodule the package re-exports (maturin's layout).
    exported = {n for n in dir(meridian) if not n.startswith("_") and n != "meridian"}
    exported |= {"__version__"}
    assert stub_names() == exported


def test_every_export_has_a_docstring_with_an_example():
    assert "| libigl / potpourri3d / trimesh | Meridian |" in meridian.__doc__
    for name in dir(meridian):
        if name.startswith("_") or name == "meridian":
            continue
        doc = inspect.getdoc(getattr(meridian, name)) or ""
        assert ">>>" in doc, name


def test_the_wheel_ships_the_stubs():
    installed = pathlib.Path(meridian.__file__).parent
    assert (installed / "meridian.pyi").is_file() or (installed / "__init__.pyi").is_file() \
        or (installed.parent / "meridian.pyi").is_file() or any(installed.glob("*.pyi"))
