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

from typing import Any, Dict, List, Optional

from .types import CampaignResult

#: Column names in order, with their pyarrow type constructors (`bool_` is pyarrow's boolean);
#: every SI column carries its unit.
COLUMNS = (
    ("brick", "int64"), ("seed", "uint64"), ("method", "string"), ("f_d_n", "float64"),
    ("thickness_mm", "float64"), ("mortar_law", "string"), ("mortar_a_n_s_per_m2", "float64"),
    ("mortar_b_n_per_m", "float64"), ("mortar_tau_s", "float64"), ("mortar_ratio", "float64"),
    ("mortar_k", "float64"), ("mortar_c", "float64"), ("mortar_n", "float64"), ("f_max_n", "float64"),
    ("position_error_mm", "float64"), ("duration_s", "float64"), ("reachable", "bool_"),
    ("reach_low_n", "float64"), ("reach_high_n", "float64"), ("completed", "bool_"), ("faults", "string"),
)

#: Columns that may be null: parameters of the other mortar laws, and open-loop methods' reach.
NULLABLE = frozenset(("mortar_a_n_s_per_m2", "mortar_b_n_per_m", "mortar_tau_s", "mortar_ratio", "mortar_k",
                      "mortar_c", "mortar_n", "reach_low_n", "reach_high_n"))

# The plant mortar's parameters per law, as the summary's ``mortar`` dict names them.
_MORTAR = {"a": "mortar_a_n_s_per_m2", "b": "mortar_b_n_per_m", "tau": "mortar_tau_s", "ratio": "mortar_ratio",
           "k": "mortar_k", "c": "mortar_c", "n": "mortar_n"}


def _row(p: Dict[str, Any]) -> Dict[str, Any]:
    s = p["summary"]
    mortar = dict(s["mortar"])
    row: Dict[str, Any] = {"brick": p["brick"], "seed": p["seed"], "method": s["method"], "f_d_n": s["f_d_n"],
                           "thickness_mm": s["thickness_mm"], "mortar_law": mortar.pop("law")}
    row.update({col: mortar.get(key) for key, col in _MORTAR.items()})
    reach: Optional[Dict[str, float]] = p["reach"]
    row.update({"f_max_n": s["f_max_n"], "position_error_mm": s["position_error_mm"], "duration_s": s["duration_s"],
                "reachable": p["reachable"], "reach_low_n": reach["low"] if reach else None,
                "reach_high_n": reach["high"] if reach else None, "completed": s["completed"],
                "faults": "; ".join(s["faults"])})
    return row


def presses_table(result: CampaignResult, kind: str = "pyarrow") -> Any:
    """The presses of ``result`` (from :func:`trowel.campaign` or
    :func:`trowel.distributed.campaign`) as a ``pyarrow.Table`` (``kind="pyarrow"``) or a
    ``pandas.DataFrame`` (``kind="pandas"``), one row per press in the result's order."""
    if kind not in ("pyarrow", "pandas"):
        raise ValueError(f"kind must be 'pyarrow' or 'pandas', got {kind!r}")
    import pyarrow as pa

    rows: List[Dict[str, Any]] = [_row(p) for p in result["presses"]]
    # The Parquet file's REQUIRED columns are not nullable; the mortar's other laws' parameters
    # and the reach of open-loop methods are.
    schema = pa.schema([pa.field(name, getattr(pa, ty)(), nullable=name in NULLABLE) for name, ty in COLUMNS])
    table = pa.Table.from_pylist(rows, schema=schema)
    return table.to_pandas() if kind == "pandas" else table
