"""``bioavoid sweep hexapod``: one aimed trial (seed 000 §4.2) as a sweep job.

:class:`SweepConfig` holds the run config's fields that shape one trial (the
controller, the weights, the perception, the lighting, the camera rate, the sensor
errors, the path, the timeout and the LSTM gain), with the run config's defaults,
help and checks. Trial ``index`` of experiment ``seed`` is the trial of
``bioavoid run hexapod --seed SEED`` with that index: it gives the same outcome.
"""

from __future__ import annotations

from typing import Any

from bioavoid.config import subconfig
from bioavoid.errors import ConfigError
from bioavoid.systems.hexapod.config import RunConfig

__all__ = ["SWEEP_FIELDS", "SweepConfig", "trial"]

#: The run config's fields a sweep job takes.
SWEEP_FIELDS = ("controller", "weights", "perception", "lighting", "camera_hz", "path_m",
                "timeout_s", "gyro_error_deg", "odometry_error", "lstm_gain")  # fmt: skip


def run_config(config: Any) -> RunConfig:
    """The run config of a sweep job's fields (its checks raise ConfigError)."""
    values = {name: getattr(config, name) for name in SWEEP_FIELDS}
    if values["controller"] == "all":
        raise ConfigError("controller", "a sweep job runs one controller, not all")
    return RunConfig(**values, crawl=False)


SweepConfig = subconfig(
    "SweepConfig", RunConfig, lambda name: name in SWEEP_FIELDS, module=__name__,
    doc="One aimed trial's settings: the run config's fields of SWEEP_FIELDS, with its "
        "defaults and checks.",
    check=run_config,
)  # fmt: skip


def trial(config: Any, *, seed: int, index: int) -> dict[str, Any]:
    """Trial ``index`` of experiment ``seed`` by ``config.controller`` (default lstm)
    (module docstring). Returns the scalar metrics: ``success`` (1/0, the headline),
    ``collision``, ``outcome``, ``walked_m`` (the path walked) and ``sim_time_s``."""
    from bioavoid.systems.hexapod import runner
    from bioavoid.systems.hexapod import trials as T
    from bioavoid.systems.hexapod.config import camera_rate_or_default
    from bioavoid.systems.hexapod.perception import Sensing
    from bioavoid.systems.hexapod.protocol import resolve_weights

    rc = run_config(config)
    T._check_seed(seed)
    sensing = Sensing(
        perception=rc.perception,
        camera_rate=camera_rate_or_default(rc.camera_hz),
        lighting=rc.lighting,
        sensor_errors=(rc.gyro_error_deg, rc.odometry_error),
    )
    job = runner.Job("trial", rc.controller or "lstm", index, seed, str(resolve_weights(rc)),
                     path_m=rc.path_m, timeout_s=rc.timeout_s, sensing=sensing,
                     lstm_gain=rc.lstm_gain)  # fmt: skip
    rec = runner.run_job(job)
    return {
        "success": int(rec["success"]),
        "collision": int(rec["outcome"] == "collision"),
        "outcome": rec["outcome"],
        "walked_m": round(float(rec["path_m"]), 6),
        "sim_time_s": round(float(rec["sim_time_s"]), 6),
    }
