# Faster numerics for any profile (README, "Time step and integrator" and "Cost"):
#   snakemake --configfile config/paper.yaml config/fast.yaml --profile workflow/profiles/slurm
# Verlet time integration (one rate evaluation per step instead of the predictor-corrector's
# two), a 25 % longer step (CFL 0.25 instead of the paper's 0.2) and the pair loop in float32:
# 2.5x fewer rate evaluations and about 1.1x faster ones. On the breakwater at dx = 20 mm
# (the hard cases, 10 s) every force statistic stayed within the noise twins' spread, the
# incident heights within 3 %, and no particle was lost; the paper's case projects to about
# 5 h on 2 cores instead of 12 h. Keys not given here keep the values of the other files.
resolution:
  integrator: verlet
  cfl: 0.25
  pair_precision: float32
