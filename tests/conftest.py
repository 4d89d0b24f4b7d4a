import sys
from pathlib import Path

# Test helpers (the NumPy reference) live beside the tests; the package itself is
# imported from the installed wheel.
sys.path.insert(0, str(Path(__file__).parent))
