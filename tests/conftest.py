import os
import sys
from pathlib import Path

# Test helpers (the NumPy reference) live beside the tests; the package itself is
# imported from the installed wheel.
sys.path.insert(0, str(Path(__file__).parent))

# MuJoCo renders offscreen through EGL (Mesa's software renderer without a GPU).
os.environ.setdefault("MUJOCO_GL", "egl")
