"""A campaign's presses as a table for analysis: one typed row per press, the same columns as
the CLI's ``trowel campaign --out presses.parquet``.

    >>> import trowel
    >>> from trowel.table import presses_table
    >>> result = trowel.campaign(methods=["feedback"], forces=[8.0], runs=3, plant="axis")
    >>> presses_table(result).num_rows
    3

pyarrow (and pandas for ``kind="pandas"``) are imported only when a table is asked for.
"""

from __future__ import annotations

from typing import Any, Dict, List

from . import _trowel
from .types import CampaignResult

#: Column names in order with their pyarrow type constructors (`bool_` is pyarrow's boolean),
#: read from the Rust row type (``trowel_sim::row::PressRow``) that the CLI's Parquet writer
#: uses too; every SI column carries its unit.
_ARROW = {"int64": "int64", "uint64": "uint64", "float64": "float64", "nullable_float64": "float64",
          "bool": "bool_", "utf8": "string"}
COLUMNS = tuple((c["name"], _ARROW[c["kind"]]) for c in _trowel.PRESS_COLUMNS)

#: Columns that may be null: parameters of the other mortar laws, and open-loop methods' reach.
NULLABLE = frozenset(c["name"] for c in _trowel.PRESS_COLUMNS if c["kind"] == "nullable_float64")


def presses_table(result: CampaignResult, kind: str = "pyarrow") -> Any:
    """The presses of ``result`` (from :func:`trowel.campaign` or
    :func:`trowel.distributed.campaign`) as a ``pyarrow.Table`` (``kind="pyarrow"``) or a
    ``pandas.DataFrame`` (``kind="pandas"``), one row per press in the result's order."""
    if kind not in ("pyarrow", "pandas"):
        raise ValueError(f"kind must be 'pyarrow' or 'pandas', got {kind!r}")
    import pyarrow as pa

    rows: List[Dict[str, Any]] = _trowel.press_rows(result["presses"])
    # The Parquet file's REQUIRED columns are not nullable; the mortar's other laws' parameters
    # and the reach of open-loop methods are.
    schema = pa.schema([pa.field(name, getattr(pa, ty)(), nullable=name in NULLABLE) for name, ty in COLUMNS])
    table = pa.Table.from_pylist(rows, schema=schema)
    return table.to_pandas() if kind == "pandas" else table
