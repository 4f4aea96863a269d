"""Where the FMUs are: ``$CRANEFMU_DIST`` if set, else the checkout's ``dist/`` (the package is
installed editable from ``python/`` of a checkout), else ``./dist`` of the working directory."""

from __future__ import annotations

import os

_HERE = os.path.dirname(os.path.abspath(__file__))
# python/cranefmu/paths.py -> the checkout root, when the package runs from a checkout
_CHECKOUT = os.path.dirname(os.path.dirname(_HERE))
ROOT = _CHECKOUT if os.path.isfile(os.path.join(_CHECKOUT, "Cargo.toml")) else os.getcwd()
DIST = os.environ.get("CRANEFMU_DIST") or os.path.join(ROOT, "dist")


def fmu_path(name: str) -> str:
    """Path of ``dist/<name>.fmu`` (built by ``cargo run --release --bin package``)."""
    return os.path.join(DIST, name + ".fmu")
