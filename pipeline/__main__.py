"""``python -m pipeline`` is the ``flexion`` command."""

import sys

from pipeline.cli import main

sys.exit(main())
