"""``python -m gencase``: same as the ``gencase`` command."""
import sys

from gencase.cli import main

sys.exit(main())
