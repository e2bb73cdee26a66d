"""``python -m riser``: the same as the ``riser`` console command."""
import sys

from riser.cli import main

sys.exit(main())
