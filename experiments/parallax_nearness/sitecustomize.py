"""Loaded by Python at start-up when this folder is on PYTHONPATH (every worker of
``bioavoid run`` and ``bioavoid train hexapod`` too). Measurement patches of
``experiments/parallax_nearness_probe.py``, not part of the package:

- ``PARALLAX_NEARNESS=1``: the ``grey-derotated`` perception becomes the
  motion-parallax nearness estimate into the derotated LGMD (``install``);
- ``NEAR_GATE=depth`` or ``NEAR_GATE=parallax`` (``NEAR_GATE_M``, default 1.0):
  the ``grey`` perception becomes the derotated grey LGMD counting S' only where
  the depth render or the parallax estimate says near (``install_gate``);
  ``NEAR_GATE_AREA=S``: S' is the constant S on the masked pixels (the area
  control);
- ``PARALLAX_CARRY=registered``: the eleventh session's carry-over, sampled
  without the rotation (to reproduce its numbers); default: through it;
- ``PARALLAX_GYRO_DEG``, ``PARALLAX_ODOMETRY``: the estimate's gyro and
  odometry errors per frame interval (``ParallaxNearness``; default 0).

The area control is in the package since the fourteenth session, without a
patch: ``--perception parallax`` (``bioavoid.parallax``), whose estimate
restarts with the perception rather than on a jump of the camera.
"""

import os
import sys

if os.environ.get("PARALLAX_NEARNESS") == "1" or os.environ.get("NEAR_GATE"):
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    import parallax_nearness_probe

    rotate_carry = os.environ.get("PARALLAX_CARRY", "rotated") != "registered"
    noise = {
        "gyro_noise_deg": float(os.environ.get("PARALLAX_GYRO_DEG", "0")),
        "odometry_noise": float(os.environ.get("PARALLAX_ODOMETRY", "0")),
    }

    if os.environ.get("PARALLAX_NEARNESS") == "1":
        parallax_nearness_probe.install(rotate_carry, **noise)
    if os.environ.get("NEAR_GATE"):
        area = os.environ.get("NEAR_GATE_AREA")
        parallax_nearness_probe.install_gate(
            os.environ["NEAR_GATE"],
            float(os.environ.get("NEAR_GATE_M", "1.0")),
            None if area is None else float(area),
            rotate_carry,
            **noise,
        )
