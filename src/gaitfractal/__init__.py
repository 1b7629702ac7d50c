"""gaitfractal: a reproducible pipeline for fractal gait analysis.

Reproduces B. J. West and N. Scafetta, "A nonlinear dynamical model of human gait",
Phys. Rev. E 67, 051917 (2003), from the PhysioNet ``umwdb`` database.

Modules, in the order of the data flow:

- :mod:`gaitfractal.physionet`: fetch a database version, sha256-verified (HTTP or mirror)
- :mod:`gaitfractal.records`: read stride files, map them to conditions, clean, tabulate
- :mod:`gaitfractal.holder`: Struzik's wavelet mean-field local Hölder exponents
- :mod:`gaitfractal.surrogates`: exact fGn (Davies-Harte), phase-randomised and shuffled
  surrogates; :mod:`gaitfractal.dfa`: the DFA cross-check
- :mod:`gaitfractal.analysis`: one series to its statistics, cohort histograms
- :mod:`gaitfractal.scpg`: the super central pattern generator model
- :mod:`gaitfractal.synthetic`: the synthetic stand-in cohort
- :mod:`gaitfractal.fit`: simulation-based fits of the model to the data
- :mod:`gaitfractal.paper`, :mod:`gaitfractal.report`: the published numbers, the
  reproduction table and the headline summary
- :mod:`gaitfractal.figures`: the figures; :mod:`gaitfractal.cli`: the command line
"""

__version__ = "0.1.0"
