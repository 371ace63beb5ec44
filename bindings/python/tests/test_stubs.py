"""The hand-written stubs list exactly what the built extension exports."""

import pathlib
import re

import trowel
from trowel import _trowel

STUB = pathlib.Path(trowel.__file__).with_name("_trowel.pyi").read_text()


def test_stub_names_match_the_module():
    stubbed = set(re.findall(r"^(?:class|def) (\w+)", STUB, flags=re.M)) | set(re.findall(r"^([A-Za-z]\w*): ", STUB, flags=re.M))
    exported = {n for n in dir(_trowel) if not n.startswith("_")}
    assert stubbed == exported
    assert pathlib.Path(trowel.__file__).with_name("py.typed").exists()


def test_every_public_function_has_a_docstring():
    for name in trowel.__all__:
        obj = getattr(trowel, name)
        if callable(obj) and not isinstance(obj, type):
            assert obj.__doc__ and obj.__doc__.strip(), name
