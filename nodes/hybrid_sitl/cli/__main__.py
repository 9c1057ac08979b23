"""``python -m hybrid_sitl.cli``."""

import sys

from hybrid_sitl.cli import main

sys.exit(main())
