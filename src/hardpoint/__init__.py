"""hardpoint: double-wishbone suspension corners designed for low tyre wear."""

from __future__ import annotations

__version__ = "0.1.0"
