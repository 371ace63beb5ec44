"""The TypedDicts of `trowel.types` against the JSON Schemas schemars generates from the Rust
types the bindings serialise (`trowel._trowel.JSON_SCHEMAS`): a field added, renamed, made
optional or retyped on one side only fails here."""

import typing

import pytest

import trowel
from trowel import _trowel, types

#: Keys the Python layer adds on top of the Rust shape, with the reason.
ADDED_IN_PYTHON = {
    "CampaignResult": {"scenario"},  # the scenario name the campaign ran on
    "FitReport": {"scenario_toml"},  # the fitted scenario, written by the binding
}


def _resolve(schema, root):
    ref = schema.get("$ref")
    if ref:
        return _resolve(root["$defs"][ref.split("/")[-1]], root)
    return schema


def _variants(schema, root):
    """The object schemas of `schema`: itself, or each branch of a tagged enum."""
    schema = _resolve(schema, root)
    branches = schema.get("oneOf") or schema.get("anyOf")
    if branches:
        return [v for b in branches for v in _variants(b, root)]
    if "allOf" in schema:
        return [v for b in schema["allOf"] for v in _variants(b, root)]
    return [schema]


def _json_types(schema, root):
    """The JSON types a property may take (`null` included when it is optional)."""
    schema = _resolve(schema, root)
    out = set()
    for key in ("oneOf", "anyOf"):
        for b in schema.get(key, []):
            out |= _json_types(b, root)
    t = schema.get("type")
    if isinstance(t, list):
        out |= set(t)
    elif t:
        out.add(t)
    if "const" in schema or "enum" in schema:
        out.add("string")
    if "properties" in schema:
        out.add("object")
    return out


def _py_types(hint):
    """The JSON types a Python annotation admits."""
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if origin is typing.Union:
        return set().union(*(_py_types(a) for a in args))
    if origin is typing.Literal:
        return {"string"}
    if origin in (list, tuple):
        return {"array"}
    if hint is type(None):
        return {"null"}
    if hint is float:
        return {"number", "integer"}
    if hint is int:
        return {"integer"}
    if hint is bool:
        return {"boolean"}
    if hint is str:
        return {"string"}
    if typing.is_typeddict(hint) or hint is dict:
        return {"object"}
    raise AssertionError(f"no JSON type for {hint!r}")


@pytest.mark.parametrize("name", sorted(_trowel.JSON_SCHEMAS))
def test_each_typeddict_has_the_rust_fields_with_their_types(name):
    root = _trowel.JSON_SCHEMAS[name]
    hints = typing.get_type_hints(getattr(types, name))
    variants = _variants(root, root)
    rust = {}
    required_everywhere = None
    for v in variants:
        for key, prop in v.get("properties", {}).items():
            rust.setdefault(key, set()).update(_json_types(prop, root))
        req = set(v.get("required", []))
        required_everywhere = req if required_everywhere is None else required_everywhere & req
    extra = ADDED_IN_PYTHON.get(name, set())
    assert set(hints) - extra == set(rust), f"{name}: Python {sorted(set(hints) - extra)} vs Rust {sorted(rust)}"
    typed = getattr(types, name)
    for key, json_types in rust.items():
        py = _py_types(hints[key])
        optional_in_rust = "null" in json_types or key not in (required_everywhere or set())
        if len(variants) == 1:
            assert optional_in_rust == ("null" in py), f"{name}.{key}: optional in Rust {optional_in_rust}, Python {hints[key]}"
        assert (json_types - {"null"}) & py, f"{name}.{key}: Rust {sorted(json_types)}, Python {hints[key]}"
        if len(variants) > 1:
            # A tagged union is a TypedDict with total=False: every key appears in some variant.
            assert not typed.__total__, f"{name} is a union in Rust: make it total=False"


def test_every_result_shape_has_a_schema():
    for name in ("PressSummary", "PressFault", "CampaignPress", "CellStats", "ReachBound", "PressRow", "Calibration"):
        assert name in _trowel.JSON_SCHEMAS


def test_the_table_columns_are_the_rust_row():
    from trowel.table import COLUMNS

    assert [c for c, _ in COLUMNS] == list(typing.get_type_hints(types.PressRow))
    result = trowel.campaign(methods=["feedback"], forces=[8.0], runs=1, plant="axis")
    (row,) = _trowel.press_rows(result["presses"])
    assert list(row) == [c for c, _ in COLUMNS]


def test_identify_defaults_are_the_rust_ones():
    # Robot.identify's keyword defaults are literals (stubtest reads literals); Rust's
    # IdentifySettings::default() is the one definition they must equal.
    import inspect

    params = inspect.signature(_trowel.Robot.identify).parameters
    for key, value in _trowel.IDENTIFY_DEFAULTS.items():
        assert params[key].default == value, (key, params[key].default, value)
