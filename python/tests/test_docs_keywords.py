"""Every keyword of the public API is in docs/python.md (issue 22 item 6): each
parameter name of the functions in rbfvol.__all__ and of the public methods of
Scene, Camera and TransferFunction, found in the page as a whole word."""
import inspect
import re

import rbfvol
from conftest import REPO


def public_callables():
    for name in rbfvol.__all__:
        obj = getattr(rbfvol, name)
        if inspect.isclass(obj):
            if issubclass(obj, Exception):
                continue
            for m, f in vars(obj).items():
                if m == "__init__" or not m.startswith("_"):
                    f = getattr(obj, m)
                    if callable(f):
                        yield f"{name}.{m}", f
        elif callable(obj):
            yield name, obj


def test_every_keyword_is_documented():
    words = set(re.findall(r"[A-Za-z_][A-Za-z0-9_]*", (REPO / "docs" / "python.md").read_text()))
    missing = []
    for where, f in public_callables():
        try:
            sig = inspect.signature(f)
        except (TypeError, ValueError):  # a C function without a signature
            continue
        for p in sig.parameters.values():
            if p.name in ("self", "cls") or p.kind in (p.VAR_POSITIONAL, p.VAR_KEYWORD):
                continue
            if p.name not in words:
                missing.append(f"{where}({p.name})")
    assert not missing, "keywords not in docs/python.md: " + ", ".join(missing)
