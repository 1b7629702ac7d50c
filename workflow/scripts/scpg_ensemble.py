"""An ensemble of one pace, free and metronome walks sharing frequency series."""

import sys
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from gaitfractal._io import write_table
from gaitfractal.scpg import PAPER_A, paired_ensemble, paper_params

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
pace = snakemake.wildcards.pace
fitted = snakemake.input.get("fit") if "fit" in snakemake.input.keys() else None
if fitted:
    table = pd.read_csv(fitted, sep="\t").set_index("condition")
    A = {walk: float(table.loc[f"{pace}-{walk}", "A"]) for walk in ("free", "metronome")}
    f0 = float(table.loc[f"{pace}-free", "f0"])
else:
    A = {walk: PAPER_A[(pace, walk == "metronome")] for walk in ("free", "metronome")}
    f0 = None
base = paper_params(pace, False, **p.overrides, **({"f0": f0} if f0 else {}))
lengths = {"free": p.lengths, "metronome": p.lengths // 2}
seeds = [int(s) for s in np.random.SeedSequence([p.seed, ("slow", "normal", "fast").index(pace)])
         .generate_state(p.n_seeds)]
series = paired_ensemble(base, A, lengths, seeds)
frames = [pd.DataFrame({"seed": seed, "walk": walk, "A": A[walk], "f0": base.f0,
                        "stride": np.arange(x.size), "interval_s": x})
          for (seed, walk), x in series.items()]
write_table(pd.concat(frames, ignore_index=True), snakemake.output[0])
print(f"{pace}: f0 {base.f0:.4f} Hz, A {A}, {len(seeds)} seeds", file=sys.stderr)
