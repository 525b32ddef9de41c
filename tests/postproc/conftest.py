"""Make the working-tree postproc package importable even when it is not pip-installed.

(Without this, running pytest from the repository root would import the folder
``postproc/`` as an empty namespace package instead of ``postproc/postproc``.)
"""

import sys
from pathlib import Path

SRC = Path(__file__).resolve().parents[2] / "postproc"
if str(SRC) not in sys.path:
    sys.path.insert(0, str(SRC))
