"""``python -m answers``: write the encoded answers that ``bikelib.exercises.check`` reads."""

import sys

from answers import main

sys.exit(main())
