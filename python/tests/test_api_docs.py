"""The Python API documents itself: every public name and member has a docstring that says more
than its signature, and the type stubs (egompc/__init__.pyi) name exactly the module's public
names and members, so that editors complete and check what exists."""
import ast
import inspect
import os

import egompc

STUB = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "egompc", "__init__.pyi")


def public_members(cls):
    own = set()
    for klass in cls.__mro__:
        if klass.__module__.startswith("egompc"):
            own |= {a for a in vars(klass) if not a.startswith("_")}
    return own


def test_every_public_name_and_member_has_a_useful_docstring():
    missing = []
    for name in egompc.__all__:
        obj = getattr(egompc, name)
        if name == "__version__":
            continue
        doc = inspect.getdoc(obj) or ""
        # More than a signature line: a sentence of what it is or does.
        if len(doc.replace(name, "").strip()) < 20:
            missing.append(name)
        if inspect.isclass(obj) and not issubclass(obj, Exception) and obj is not egompc.Frame:
            for member in sorted(public_members(obj)):
                d = inspect.getdoc(getattr(obj, member)) or ""
                if len(d.strip()) < 10:
                    missing.append(f"{name}.{member}")
    assert not missing, f"no docstring: {missing}"


def test_help_of_load_trace_says_what_it_reads_and_raises():
    doc = inspect.getdoc(egompc.load_trace)
    assert doc.startswith("load_trace(filename) -> Trace")
    assert "InputError" in doc and "format" in doc


def test_the_stubs_name_the_modules_public_api():
    tree = ast.parse(open(STUB).read())
    names, members = set(), {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            names.add(node.name)
            members[node.name] = {n.name for n in node.body if isinstance(n, (ast.FunctionDef, ast.AnnAssign))
                                  and not getattr(n, "name", "_").startswith("_")}
        elif isinstance(node, ast.FunctionDef):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign):
            names.add(node.target.id)
    assert names == set(egompc.__all__), names ^ set(egompc.__all__)
    for cls, stubbed in members.items():
        obj = getattr(egompc, cls)
        if issubclass(obj, Exception) or obj is egompc.Frame:
            continue
        assert stubbed == public_members(obj), (cls, stubbed ^ public_members(obj))


def test_data_are_numpy_arrays_and_work_is_methods(scenes):
    t = egompc.run(egompc.load_scene(os.path.join(scenes, "fig8.json")), solver={"type": "random"})
    import numpy as np
    for arr in (t.states, t.controls, t.times, t.path, t.steps[0].solve.origin, t.steps[0].solve.X,
                *t.cost_terms.values()):
        assert isinstance(arr, np.ndarray)
    assert callable(t.slice) and callable(t.render) and not callable(t.cost_terms)
    frame = t.render(step=0, width=320, height=240)
    assert isinstance(frame, egompc.Frame) and frame.shape == (240, 320, 3)
    png = frame._repr_png_()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    html = t._repr_html_()
    assert "<table>" in html and "closed_loop_cost" in html and t.scene["name"] in html
