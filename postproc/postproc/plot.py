"""Plot a gauge CSV (written by ``postproc gauges``): one panel per quantity against time.

The plot is made from the data file alone (and its ``.meta.json`` sidecar, whose gauge
method is printed on the figure), never from the code that computed the data.
"""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

_LABELS = {"eta": "surface elevation η [m]", "u": "horizontal velocity u [m/s]",
           "w": "vertical velocity w [m/s]"}


def meta_path(csv_path: Path) -> Path:
    """Sidecar ``FILE.meta.json`` of ``FILE.csv``."""
    return csv_path.with_name(csv_path.stem + ".meta.json")


def read_gauge_csv(path: Path) -> pd.DataFrame:
    """Read a gauge CSV and check it has a time column and at least one ``QUANTITY:NAME`` column."""
    try:
        df = pd.read_csv(path)
    except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError) as e:
        raise ValueError(f"{path}: cannot read gauge CSV: {e}") from None
    if "time" not in df.columns:
        raise ValueError(f"{path}: no 'time' column (columns: {list(df.columns)})")
    if not [c for c in df.columns if ":" in c]:
        raise ValueError(f"{path}: no gauge columns named QUANTITY:NAME (columns: {list(df.columns)})")
    return df


def plot_gauges(csv_path: Path, out_path: Path, title: str | None = None) -> Path:
    """Plot every ``QUANTITY:NAME`` column of the CSV against time into a PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    df = read_gauge_csv(csv_path)
    groups: dict[str, list[str]] = {}
    for col in df.columns:
        if ":" in col:
            groups.setdefault(col.split(":", 1)[0], []).append(col)
    fig, axes = plt.subplots(len(groups), 1, figsize=(9, 2.8 * len(groups)), sharex=True,
                             squeeze=False)
    for ax, (qty, cols) in zip(axes[:, 0], groups.items()):
        for col in cols:
            ax.plot(df["time"], df[col], label=col.split(":", 1)[1], lw=1.2)
        ax.set_ylabel(_LABELS.get(qty, qty))
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
    axes[-1, 0].set_xlabel("time t [s]")
    note = None
    mp = meta_path(csv_path)
    if mp.exists():
        try:
            note = "η: " + json.loads(mp.read_text(encoding="utf-8"))["eta_method"]
        except (json.JSONDecodeError, KeyError, TypeError):
            note = None
    fig.suptitle(title or csv_path.name)
    if note:
        fig.text(0.01, 0.005, note, fontsize=7, color="0.3")
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    out_path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out_path, dpi=120)
    plt.close(fig)
    return out_path
