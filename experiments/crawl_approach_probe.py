"""Probe: how often a crawl comes close to an obstacle, and how often that ends
in a collision.

Reads the crawl frames that ``bioavoid run`` saves (``frames.npz``, key
``<controller>_crawlNN``, column ``nearest_obstacle``: trunk centre to the
nearest obstacle surface) and the crawl's collision count from
``results.json``. A close approach is an entry of ``nearest_obstacle`` below
``--within`` metres from at or above it. Per report and pooled over all
reports given: approaches per 100 m, collisions per approach and the share of
the time spent that close. A recovery sets the robot back only 2 s, so it may
stay close; a collision after it then counts to the same approach, and
collisions per approach include such repeats::

    python experiments/crawl_approach_probe.py [--within 0.35] [--controller lstm] DIR ...

Measured values are in ``sims/README.md`` ("Which way the parallax crawl was
turning").
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np


def approaches(report: Path, controller: str, within_m: float) -> dict[str, float]:
    """Collisions, distance, close approaches and time close for one report."""
    try:
        frames = np.load(report / "frames.npz")
        nearest_col = list(frames["columns"]).index("nearest_obstacle")
        crawl = json.loads((report / "results.json").read_text())["crawl"][controller]
    except (OSError, ValueError, KeyError) as exc:
        message = f"{report}: not a bioavoid run report with a {controller} crawl ({exc})"
        raise SystemExit(message) from None
    entries, close_s, total_s = 0, 0.0, 0.0
    for key in frames.files:
        if not key.startswith(f"{controller}_crawl"):
            continue
        seg = frames[key]
        nearest, t = seg[:, nearest_col], seg[:, 0]
        dt = float(np.median(np.diff(t))) if len(t) > 1 else 0.0
        entries += int(np.sum((nearest[1:] < within_m) & (nearest[:-1] >= within_m)))
        close_s += float(np.sum(nearest < within_m)) * dt
        total_s += len(nearest) * dt
    if total_s == 0:
        raise SystemExit(f"{report}: no {controller} crawl frames in frames.npz")
    return {
        "collisions": float(crawl["collisions"]),
        "distance_m": float(crawl["distance_m"]),
        "approaches": float(entries),
        "close_s": close_s,
        "total_s": total_s,
    }


def line(name: str, v: dict[str, float], within_m: float) -> str:
    per_100m = 100.0 * v["approaches"] / v["distance_m"]
    per_approach = v["collisions"] / v["approaches"] if v["approaches"] else float("nan")
    return (
        f"{name}: {v['collisions']:.0f} collisions in {v['distance_m']:.1f} m; "
        f"{v['approaches']:.0f} approaches below {within_m} m = {per_100m:.1f} per 100 m; "
        f"collisions per approach {per_approach:.2f}; "
        f"time below {within_m} m {100.0 * v['close_s'] / v['total_s']:.1f} %"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("reports", nargs="+", type=Path, help="bioavoid run --out folders")
    ap.add_argument("--within", type=float, default=0.35, help="close, in m (0.35)")
    ap.add_argument("--controller", default="lstm", help="the crawl's controller (lstm)")
    args = ap.parse_args()
    if not args.within > 0:
        ap.error(f"--within: must be > 0, got {args.within}")
    pooled = dict.fromkeys(("collisions", "distance_m", "approaches", "close_s", "total_s"), 0.0)
    for report in args.reports:
        v = approaches(report, args.controller, args.within)
        print(line(str(report), v, args.within))
        for k in pooled:
            pooled[k] += v[k]
    print(line("pooled", pooled, args.within))


if __name__ == "__main__":
    main()
