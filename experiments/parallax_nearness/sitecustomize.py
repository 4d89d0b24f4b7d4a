"""Loaded by Python at start-up when this folder is on PYTHONPATH (every worker of
``bioavoid run`` and ``bioavoid train hexapod`` too): with PARALLAX_NEARNESS=1 the
``grey-derotated`` perception becomes the motion-parallax nearness estimate of
``experiments/parallax_nearness_probe.py``. A measurement patch, not part of the
package."""

import os
import sys

if os.environ.get("PARALLAX_NEARNESS") == "1":
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    import parallax_nearness_probe

    parallax_nearness_probe.install()
