"""``bioavoid sweep gecko``: one closed-loop trial on the obstacle course (seed 004,
the loop of eqs. (8)–(11); :mod:`bioavoid.systems.gecko.loop`) as a sweep job, with
the controller's parameters as fields (:class:`SweepConfig`).

Trial ``index`` of experiment ``seed`` runs on course seed
``EVAL_SEED0 + 1000·seed + index``, so that seed 0's trials 0…49 are the courses of
``bioavoid run gecko``. The time limit (the success deadline) is a field here;
``bioavoid run gecko`` measures it as twice the open loop's time to the goal on the
empty course (≈ 70 s, the default).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from bioavoid.config import option
from bioavoid.errors import ConfigError
from bioavoid.systems.gecko.avoidance import MODES, AvoidanceConfig
from bioavoid.systems.gecko.course import LAYOUTS

__all__ = ["SweepConfig", "trial"]

_DEFAULT = AvoidanceConfig()
#: AvoidanceConfig's fields a sweep sets (the others keep their defaults).
_AVOIDANCE = ("threshold", "rho_max", "region_deg", "front_deg", "hold_frames", "tau_s",
              "k_omega", "delta_phi", "knee_gain", "spine_bend_deg")  # fmt: skip


@dataclass(frozen=True)
class SweepConfig:
    """One trial of the gecko's loop: the course, the controller (mode and the
    parameters of :class:`~bioavoid.systems.gecko.avoidance.AvoidanceConfig`, spec 004
    §7.2–7.3), the detector and the time limit."""

    layout: str = option("single", "the course's obstacles", choices=LAYOUTS)
    mode: str = option("paper", "the controller (open: no loop)", choices=("open", *MODES))
    detector: str = option("ground_truth", "boxes from the segmentation (ground_truth), "
                           "with the paper's errors (noisy), or the ONNX model (onnx)",
                           choices=("ground_truth", "noisy", "onnx"))  # fmt: skip
    detector_model: str | None = option(None, "the ONNX model (default: the shipped one)")
    t_max_s: float = option(70.0, "time limit and success deadline (s)", metavar="S")
    threshold: float = option(_DEFAULT.threshold, "box confidence kept (eq. (11) input)")
    rho_max: float = option(_DEFAULT.rho_max, "distance where f(ρ) reaches 0 (m)")
    region_deg: float = option(_DEFAULT.region_deg, "half-width of the avoidance region (°)")
    front_deg: float = option(_DEFAULT.front_deg, "half-width of the frontal sector (°)")
    hold_frames: int = option(_DEFAULT.hold_frames, "perception frames of hysteresis")
    tau_s: float = option(_DEFAULT.tau_s, "the modulation's filter time constant (s)")
    k_omega: float = option(_DEFAULT.k_omega, "eq. (9)'s frequency gain")
    delta_phi: float = option(_DEFAULT.delta_phi, "eq. (10)'s turning phase shift (rad)")
    knee_gain: float = option(_DEFAULT.knee_gain, "eq. (8)'s knee amplitude gain")
    spine_bend_deg: float = option(_DEFAULT.spine_bend_deg, "mode spine's bend (°)")

    def __post_init__(self) -> None:
        if not (self.t_max_s > 0 and math.isfinite(self.t_max_s)):
            raise ConfigError("t_max_s", f"must be > 0, got {self.t_max_s}")
        if self.detector_model is not None and self.detector != "onnx":
            raise ConfigError("detector_model", "only with detector onnx")
        # Each parameter alone against AvoidanceConfig's checks: the error names it.
        for name in _AVOIDANCE:
            try:
                AvoidanceConfig(**{name: getattr(self, name)})
            except ValueError as exc:
                raise ConfigError(name, str(exc).removeprefix(f"{name}: ")) from None


def avoidance(config: SweepConfig) -> AvoidanceConfig:
    """The loop's parameters of a sweep job (ValueError naming a bad one)."""
    mode = config.mode if config.mode != "open" else "paper"
    return AvoidanceConfig(**{n: getattr(config, n) for n in _AVOIDANCE}, mode=mode)


def trial(config: SweepConfig, *, seed: int, index: int) -> dict[str, Any]:
    """Trial ``index`` of experiment ``seed`` (module docstring). Returns the scalar
    metrics: ``success`` (1/0, the headline), ``collided``, ``collisions``, ``fell``,
    ``outcome``, ``time_to_goal_s``, ``min_clearance_m``, ``path_m``, ``frames`` and
    the obstacles' ``classes``; no timings, so that every backend gives the same row."""
    from bioavoid.perception.detector import NoiseModel
    from bioavoid.systems.gecko.loop import TrialConfig, run_trial
    from bioavoid.systems.gecko.runner import EVAL_SEED0

    if seed < 0 or index < 0:
        raise ValueError(f"seed, index: must be >= 0, got {seed}, {index}")
    mode = config.mode
    result = run_trial(TrialConfig(
        seed=EVAL_SEED0 + 1000 * seed + index, layout=config.layout, mode=mode,
        detector="onnx" if config.detector == "onnx" else "ground_truth",
        noise=NoiseModel() if config.detector == "noisy" else None,
        model=config.detector_model, t_max_s=config.t_max_s, avoidance=avoidance(config),
        stop_at_collision=mode in ("open", "frequency"),
    ))  # fmt: skip

    def finite(v: Any) -> Any:
        return None if v is None or (isinstance(v, float) and not math.isfinite(v)) else v

    return {
        "success": int(result["success"]),
        "collided": int(result["collisions"] > 0),
        "collisions": int(result["collisions"]),
        "fell": int(result["outcome"] == "fell"),
        "outcome": result["outcome"],
        "time_to_goal_s": finite(result["time_to_goal_s"]),
        "min_clearance_m": finite(result["min_clearance_m"]),
        "path_m": finite(result["path_m"]),
        "frames": int(result["frames"]),
        "classes": " ".join(result["classes"]),
    }
