"""Suite-wide settings: every batch run in the tests checks that components declaring
``canonical_outputs`` publish canonical messages (``hybrid_sitl.engine.batch``)."""

import os

from hybrid_sitl.engine.batch import CHECK_ENV

os.environ.setdefault(CHECK_ENV, "1")
