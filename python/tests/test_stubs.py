"""The type stubs (ares/_ares.pyi) name every class and function of the extension module, and
every public attribute of its classes."""

import inspect
import pathlib
import re

import ares
from ares import _ares

STUBS = (pathlib.Path(ares.__file__).parent / "_ares.pyi").read_text()


def stub_body(name):
    m = re.search(rf"^class {name}\b.*?(?=^class |^def |\Z)", STUBS, re.S | re.M)
    assert m, f"no stub for class {name}"
    return m.group(0)


def test_every_class_and_function_has_a_stub():
    public = [n for n in dir(_ares) if not n.startswith("_")]
    for name in public:
        obj = getattr(_ares, name)
        if inspect.isclass(obj):
            body = stub_body(name)
            for attr in (a for a in dir(obj) if not a.startswith("_")):
                if attr in ("args", "with_traceback", "add_note"):
                    continue  # BaseException's
                assert re.search(rf"\b{attr}\b", body), f"{name}.{attr} is not in the stubs"
        else:
            assert re.search(rf"^def {name}\(", STUBS, re.M), f"no stub for {name}"
