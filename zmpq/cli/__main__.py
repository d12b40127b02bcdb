"""Allow ``python -m zmpq.cli``."""

import sys

from zmpq.cli import main

sys.exit(main())
