"""Compatibility name: ``import cranemaster`` is ``cranefmu.master``."""
import sys

from cranefmu import master as _master

sys.modules[__name__] = _master
