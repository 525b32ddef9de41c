"""Make the working-tree postproc package importable even when it is not pip-installed.

(Without this, running pytest from the repository root would import the folder
``postproc/`` as an empty namespace package instead of ``postproc/postproc``.)
"""

import sys
from pathlib import Path

SRC = Path(__file__).resolve().parents[2] / "postproc"
if str(SRC) not in sys.path:
    sys.path.insert(0, str(SRC))


import pytest  # noqa: E402


@pytest.fixture
def theory_case():
    """postproc_testlib.theory_case: a gencase paper case with snapshots that follow its theory."""
    sys.path.insert(0, str(Path(__file__).parent))
    from postproc_testlib import theory_case as make

    return make
