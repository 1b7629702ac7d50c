"""gaitfractal: a reproducible pipeline for fractal gait analysis.

Reproduces B. J. West and N. Scafetta, "A nonlinear dynamical model of human gait",
Phys. Rev. E 67, 051917 (2003), from the PhysioNet ``umwdb`` database; the methods and
every choice the paper leaves open are described in ``docs/method.md``.

The subpackages follow the data flow,
download -> records -> holder / scpg -> fit -> figures -> report:

- :mod:`gaitfractal.data`: fetch a database (sha256-verified), read, map and clean its
  records into tidy tables;
- :mod:`gaitfractal.estimators`: Struzik's local Hölder exponents, Gaussian fits, DFA,
  monofractal surrogates, and :func:`~gaitfractal.estimators.summarise`, the one path
  from a series to its statistics;
- :mod:`gaitfractal.model`: the super central pattern generator (SCPG) and the synthetic
  stand-in cohort;
- :mod:`gaitfractal.fit`: simulation-based fits of the model to the data;
- :mod:`gaitfractal.figures`: the paper's figures and the checks;
- :mod:`gaitfractal.report`: the paper-vs-reproduction table and the headline;
- :mod:`gaitfractal.cli`: the command line.

They rest on a small typed core: :mod:`gaitfractal.conditions` (paces, walks,
conditions), :mod:`gaitfractal.paper` (the paper's facts and its figure catalogue),
:mod:`gaitfractal.settings` (one settings object per config group),
:mod:`gaitfractal.rng` (named seed streams), :mod:`gaitfractal.io` (tables and figures
on disk) and two private modules, ``_validation`` (argument checks) and ``_config``
(flat config keys to typed settings fields).

Imports: every Snakemake job is a new Python process that imports the package, so the
stage packages (:mod:`~gaitfractal.model`, :mod:`~gaitfractal.fit`,
:mod:`~gaitfractal.figures`) import a public name's module only on its first use
(PEP 562) and each module imports what it needs (numba, scipy) at its top: a job pays
only for the modules it uses, and no import hides in a function.
"""

__version__ = "0.2.0"
