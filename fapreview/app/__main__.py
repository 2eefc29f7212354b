"""``python -m fapreview.app``: the review window."""

import sys

from .main import main

sys.exit(main())
