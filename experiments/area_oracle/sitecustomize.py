"""Loaded by Python at start-up when this folder is on PYTHONPATH (every worker of
``bioavoid run`` and ``bioavoid train hexapod`` too). A measurement patch, not
part of the package (fifteenth session, ``sims/README.md``, "The range cue with
the depth render"):

- ``AREA_ORACLE=1``: the ``nearness`` perception gives the LSTM the ``parallax``
  perception's cue, computed on the env's rendered nearness image instead of the
  parallax estimate: per camera half u = σ(10 × the share of the half nearer
  than 1 m) (:func:`bioavoid.parallax.near_share`, :func:`range_cue`). The
  rendered image is exact depth, floor removed: the cue with a perfect estimate.
- ``AREA_ORACLE=graded``: the same, with the graded cue instead of the share:
  per half u = σ(30 × the mean over the half of clip((n − n₁)/(255 − n₁), 0, 1)),
  n the nearness (255·min(1, 0.25 m / depth)) and n₁ its value at 1 m: 0 beyond
  1 m, rising linearly in 1/depth to 1 at 0.25 m. The gain 30 makes a surface at
  0.5 m give the share cue's u (its weight there is 1/3).
"""

import os

GRADED_GAIN = 30.0

if os.environ.get("AREA_ORACLE") in ("1", "graded"):
    from typing import Any

    import numpy as np
    from bioavoid.experiments import perception as P
    from bioavoid.parallax import NEAR_M, NEARNESS_RANGE_M, near_share, range_cue

    _plain_step = P.BinocularEye.step

    def _area_step(self: Any, obs: np.ndarray, info: dict[str, Any]) -> tuple[float, float]:
        if self.perception != "nearness":
            return _plain_step(self, obs, info)
        if os.environ["AREA_ORACLE"] == "graded":
            return _graded(obs)
        left, right = near_share(obs, near_m=NEAR_M, overlap=P.OVERLAP)
        return range_cue(left), range_cue(right)

    def _graded(obs: np.ndarray) -> tuple[float, float]:
        n1 = 255.0 * NEARNESS_RANGE_M / NEAR_M
        weight = np.clip((obs.astype(np.float64) - n1) / (255.0 - n1), 0.0, 1.0)
        half = round(obs.shape[1] * (1.0 + P.OVERLAP) / 2.0)
        left, right = weight[:, :half].mean(), weight[:, obs.shape[1] - half :].mean()
        return (range_cue(float(left), gain=GRADED_GAIN), range_cue(float(right), gain=GRADED_GAIN))

    P.BinocularEye.step = _area_step
