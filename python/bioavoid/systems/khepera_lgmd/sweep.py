"""``bioavoid sweep khepera-lgmd``: one seeded corridor variant (seed 001 §III; the
binocular LGMD of eqs. (1)–(7) steering the wheels by eqs. (8)–(10)) as a sweep job,
with the summation form, K_c and u0 as fields (:class:`SweepConfig`).

Trial ``index`` of experiment ``seed`` is corridor variant ``index`` of ``bioavoid
run khepera-lgmd --seed SEED`` (world seed ``1000·seed + index + 1``, the west
entrance for an even index, the east for an odd one, the same start jitter): at the
run's K_c 15 and u0 6 it gives the run's outcome for that variant.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from bioavoid.config import option
from bioavoid.errors import ConfigError
from bioavoid.systems.khepera_lgmd.protocol import MAX_SEED, SUMMATIONS

__all__ = ["SweepConfig", "trial"]


@dataclass(frozen=True)
class SweepConfig:
    """One corridor trial: the S layer's form (eq. (3)), the gain K_c (eq. (8)) and the
    base speed u0 (eqs. (9)–(10)), with the run's defaults and limits."""

    summation: str = option("canonical", "S layer of eq. (3)", choices=SUMMATIONS)
    kc: float = option(15.0, "K_c, the steering gain of eq. (8), in (0, 100]", metavar="K")
    u0: float = option(6.0, "u0, the base wheel speed of eqs. (9)-(10), in (0, 14]",
                       metavar="U")  # fmt: skip

    def __post_init__(self) -> None:
        for name, value, high in (("kc", self.kc, 100.0), ("u0", self.u0, 14.0)):
            if not (math.isfinite(value) and 0.0 < value <= high):
                raise ConfigError(name, f"must be in (0, {high}], got {value}")


def trial(config: SweepConfig, *, seed: int, index: int) -> dict[str, Any]:
    """Corridor variant ``index`` of experiment ``seed`` (module docstring). Returns the
    scalar metrics: ``success`` (1/0, the headline: through the bend without a
    collision), ``stayed``, ``collisions``, ``min_clearance_m`` and ``frames``."""
    from bioavoid.systems.khepera_lgmd.runner import Job, Setting, run_job, variant_seed

    if not 0 <= seed < MAX_SEED:
        raise ValueError(f"seed: expected 0 ≤ seed < {MAX_SEED}, got {seed}")
    if index < 0:
        raise ValueError(f"index: must be >= 0, got {index}")
    ws = variant_seed(seed, index)
    setting = Setting("sweep", config.summation, config.kc, config.u0, ws)
    job = Job("corridor", ws, "west" if index % 2 == 0 else "east", (setting,), variant=index)
    t = run_job(job)["trials"][0]
    return {
        "success": int(t["success"]),
        "stayed": int(t["stayed"]),
        "collisions": int(t["collisions"]),
        "min_clearance_m": round(float(t["min_clearance_m"]), 6),
        "frames": len(t["frames"]),
    }
