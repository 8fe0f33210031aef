# Config validation (defaults filled in) and the case table shared by every rule.
import os
import re

from sphflume.study import cases_from_config, validate_config


# ../schemas/config.schema.yaml plus the checks across keys (the analysis window within the
# run, case depths between the mound and the crest); fills in the defaults. A ConfigError
# names every bad key at once.
validate_config(config, source="config")

CASES = {case.id: case for case in cases_from_config(config)}
CASE_IDS = sorted(CASES)
CASE_DIR = "results/cases"


def stable(value):
    """A config block with its keys sorted (recursively), for params: Snakemake compares params
    by their text, so reordering keys in a config file must not look like a change."""
    if isinstance(value, dict):
        return {k: stable(value[k]) for k in sorted(value)}
    if isinstance(value, (list, tuple)):
        return [stable(v) for v in value]
    return value


def case_params(wildcards):
    """The parameters of one case (d, H in m): only these, so editing one case reruns it alone."""
    case = CASES[wildcards.case]
    return {"d": case.d, "H": case.H}


wildcard_constraints:
    case="|".join(re.escape(c) for c in CASE_IDS),
