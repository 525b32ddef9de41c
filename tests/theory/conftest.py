"""Make the gencase package importable when pytest runs from the repository root."""
import pathlib
import sys

_ROOT = pathlib.Path(__file__).resolve().parents[2] / "gencase"
if str(_ROOT) not in sys.path:
    sys.path.insert(0, str(_ROOT))
