"""gaitfractal: a reproducible pipeline for fractal gait analysis.

Reproduces B. J. West and N. Scafetta, "A nonlinear dynamical model of human
gait", Phys. Rev. E 67, 051917 (2003), from the PhysioNet ``umwdb`` database.
"""

__version__ = "0.1.0"
