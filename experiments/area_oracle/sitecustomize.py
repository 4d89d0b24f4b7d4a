"""Loaded by Python at start-up when this folder is on PYTHONPATH (every worker of
``bioavoid run`` and ``bioavoid train hexapod`` too). A measurement patch, not
part of the package (fifteenth session, ``sims/README.md``, "The range cue on
the depth render, and a graded cue"):

- ``AREA_ORACLE=1``: the ``nearness`` perception gives the LSTM the ``parallax``
  perception's cue, computed on the env's rendered nearness image instead of the
  parallax estimate: per camera half u = σ(10 × the share of the half nearer
  than 1 m) (:func:`bioavoid.parallax.near_share`, :func:`range_cue`). The
  rendered image is exact depth, floor removed: the cue with a perfect estimate.
- ``AREA_ORACLE=graded``: the same, with the graded cue instead of the share
  (:func:`bioavoid.parallax.near_weight`, gain ``GRADED_GAIN`` = 30): per half
  u = σ(30 × the mean over the half of clip((n − n₁)/(255 − n₁), 0, 1)), n the
  nearness (255·min(1, 0.25 m / depth)) and n₁ its value at 1 m: 0 beyond 1 m,
  rising linearly in 1/depth to 1 at 0.25 m. The gain makes a surface at 0.5 m
  give the share cue's u (its weight there is 1/3). Since the fifteenth session
  this is the ``parallax`` perception's cue, on its estimate.
"""

import os

if os.environ.get("AREA_ORACLE") in ("1", "graded"):
    from typing import Any

    import numpy as np
    from bioavoid.experiments import perception as P
    from bioavoid.parallax import AREA_GAIN, GRADED_GAIN, NEAR_M, near_share, near_weight, range_cue

    _plain_step = P.BinocularEye.step

    def _area_step(self: Any, obs: np.ndarray, info: dict[str, Any]) -> tuple[float, float]:
        if self.perception != "nearness":
            return _plain_step(self, obs, info)
        graded = os.environ["AREA_ORACLE"] == "graded"
        left, right = (near_weight if graded else near_share)(obs, near_m=NEAR_M, overlap=P.OVERLAP)
        gain = GRADED_GAIN if graded else AREA_GAIN
        return range_cue(left, gain=gain), range_cue(right, gain=gain)

    P.BinocularEye.step = _area_step
