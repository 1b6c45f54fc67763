"""Flexion pipeline: higher-order flexibility and rigidity of frameworks.

The mathematical background is in ``docs/background.md``; the seed transcripts are in
``../shared/seeds/`` (seed 001: the global redefinition of the flexion order).
"""

__version__ = "0.1.0"
