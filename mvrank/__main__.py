"""``python -m mvrank …``: the same command as the ``mvrank`` console script."""

import sys

from mvrank.cli import main

sys.exit(main())
