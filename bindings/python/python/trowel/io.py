"""Loading press data for identification: CSV files and trowel MCAP logs."""

from __future__ import annotations

import csv
import json
from typing import Dict

import numpy as np


def load_press_csv(path: str) -> Dict[str, np.ndarray]:
    """Reads columns ``penetration_m``, ``velocity_m_s``, ``force_n`` (SI) from a CSV file."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    need = ("penetration_m", "velocity_m_s", "force_n")
    if not rows or any(k not in rows[0] for k in need):
        raise ValueError(f"{path}: needs a header with columns {', '.join(need)}")
    return {k: np.array([float(r[k]) for r in rows]) for k in need}


def load_press_mcap(path: str, thickness: float, gap: float = 0.5e-3) -> Dict[str, np.ndarray]:
    """Penetration, velocity and measured force from the ``/press/state`` and ``/press/force``
    topics of a trowel MCAP log (needs the ``mcap`` package); penetration is measured from the
    contact point x = −(thickness − gap) (m)."""
    try:
        from mcap.reader import make_reader  # type: ignore
    except ImportError as e:
        raise ImportError("reading MCAP logs needs `pip install mcap`") from e
    x, v, f = [], [], []
    with open(path, "rb") as fh:
        pending = {}
        for _schema, channel, message in make_reader(fh).iter_messages(topics=["/press/state", "/press/force"]):
            data = json.loads(message.data)
            key = (data.get("brick"), message.log_time)
            slot = pending.setdefault(key, {})
            slot[channel.topic] = data
            if len(slot) == 2:
                st, fo = slot["/press/state"], slot["/press/force"]
                x.append(st["x_mm"] * 1e-3)
                v.append(st["v_mm_s"] * 1e-3)
                f.append(fo["measured_n"] if fo["measured_n"] is not None else np.nan)
                del pending[key]
    p = np.array(x) + (thickness - gap)
    return {"penetration_m": p, "velocity_m_s": np.array(v), "force_n": np.array(f)}
