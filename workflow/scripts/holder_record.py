"""Hölder exponents, Gaussian fit, DFA and surrogate widths of one cleaned record."""

import sys
import zlib
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from gaitfractal._io import write_table
from gaitfractal.analysis import AnalysisSettings, analyse_series
from gaitfractal.records import record_series
from gaitfractal.surrogates import empirical_test, surrogate_widths

if TYPE_CHECKING:
    from snakemake.script import snakemake

sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: SIM115

p = snakemake.params
record = snakemake.wildcards.record
strides = pd.read_csv(snakemake.input.strides, sep="\t", dtype={"subject": str})
x = record_series(strides, record)
meta = strides.loc[strides.record == record, ["database", "record", "subject", "pace",
                                              "metronome"]].iloc[0].to_dict()
settings = AnalysisSettings.from_config(p.analysis)
result, summary = analyse_series(x, settings)
row = {**meta, **summary}
rng = np.random.default_rng([p.surrogates_seed, zlib.crc32(record.encode())])
null = surrogate_widths(x, h0=summary["h0"], n_surrogates=p.surrogates_n, rng=rng,
                        kinds=p.surrogates_kinds, bin_width=settings.bin_width,
                        **settings.holder_kwargs(x.size))
row["fgn_hurst"] = float(null["fgn_hurst"])
if "fgn_h0" in null:  # spread of h0 over same-length monofractal series: its uncertainty
    row["h0_fgn_sd"] = float(np.std(null["fgn_h0"], ddof=1))
for kind in p.surrogates_kinds:
    widths = null[kind]
    z, pval = empirical_test(summary["sigma"], widths)
    row.update({f"sigma_{kind}_mean": widths.mean(), f"sigma_{kind}_sd": widths.std(ddof=1),
                f"sigma_{kind}_q05": np.quantile(widths, 0.05),
                f"sigma_{kind}_q95": np.quantile(widths, 0.95), f"z_{kind}": z,
                f"p_{kind}": pval})
write_table(pd.DataFrame({"record": record, "position": result.positions, "h": result.h}),
            snakemake.output.h)
write_table(pd.DataFrame([row]), snakemake.output.summary)
print(f"{record}: h0 {summary['h0']:.3f}, sigma {summary['sigma']:.3f}, "
      f"alpha {summary['alpha']:.3f}", file=sys.stderr)
