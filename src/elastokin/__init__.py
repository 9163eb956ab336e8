"""elastokin: kineto-elastodynamic analysis of flexible parallel robots."""

__version__ = "0.1.0"
