"""Compatibility name: ``import seed000`` is ``cranefmu.seed000``."""
import sys

from cranefmu import seed000 as _seed000

sys.modules[__name__] = _seed000
