# gaitfractal: West & Scafetta (2003), "A nonlinear dynamical model of human gait".
# Data flow: download -> samples -> records -> holder / scpg -> fit -> figures -> report.
# Job priorities: 30 for the long data-independent jobs and the head of the data path,
# 10 for the per-record and design jobs, 20 for the chain from the last record to the fit,
# so that no long job is left to delay that chain at the end (measured on the demo).
import os

from snakemake.utils import min_version

from gaitfractal._jobenv import job_environment

min_version("9.0")

# Every job inherits this: glibc's allocator keeps large freed blocks instead of faulting
# them in again for each series (same outputs, faster; docs/method.md §6.1).
os.environ.update(job_environment())


configfile: "config/config.yaml"


report: "workflow/report/workflow.rst"


include: "workflow/rules/config.smk"
include: "workflow/rules/inputs.smk"
include: "workflow/rules/targets.smk"
include: "workflow/rules/download.smk"
include: "workflow/rules/records.smk"
include: "workflow/rules/holder.smk"
include: "workflow/rules/scpg.smk"
include: "workflow/rules/groups.smk"
include: "workflow/rules/engine.smk"
include: "workflow/rules/fit.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/sensitivity.smk"
include: "workflow/rules/multifractal.smk"
include: "workflow/rules/calibrate.smk"


rule all:
    default_target: True
    input:
        get_final_output,
    localrule: True
