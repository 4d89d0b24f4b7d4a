"""Experiments on the seed 000 hexapod: the expert, data collection, the trials,
the continuous crawl and their runner."""

import math

#: Camera frames per second of the seed 000 experiment (training data, trials and
#: the crawl): the LGMD and the controllers run once per frame. Seed 000 gives no
#: rate; 5 Hz was chosen by measurement (``sims/README.md``, "LGMD rate"): at the
#: PhantomX walking speed (0.12 m/s) an obstacle's edges move well under a pixel
#: per frame at 20 Hz, and the LGMD (which differences consecutive frames) barely
#: rises before contact (by > 0.1 in 1 of the 20 trial approaches); at 4–5 Hz it
#: does in 10 of 20. It also matches §4.1's "16 hidden states ... to traverse 0.4 m
#: given its dimensions, speed and camera frame rate" if one state holds one frame
#: (16 frames × 0.2 s × 0.12 m/s ≈ 0.4 m).
CAMERA_HZ = 5.0

#: The MuJoCo release the shipped weights were made and the docs' numbers measured
#: with (``pyproject.toml`` pins it). Other releases change the simulation in its
#: last bits, which closed loop grows into other walks: under 4.2.0 the grey
#: crawl of ``bioavoid run`` has 94 collisions instead of 91 (same trial counts).
MUJOCO_MEASURED = "4.1.0"


def camera_rate_or_default(camera_rate: float | None) -> float:
    """``camera_rate`` (Hz) as a float, :data:`CAMERA_HZ` for None; ValueError
    naming it unless it is finite and > 0."""
    rate = CAMERA_HZ if camera_rate is None else float(camera_rate)
    if not (math.isfinite(rate) and rate > 0):
        raise ValueError(f"camera_rate: must be > 0 Hz, got {camera_rate}")
    return rate
