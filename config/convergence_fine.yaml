# A finer speed-against-error study beside the default one (issue #7: dx 20, 14, 10, 7 mm):
#   snakemake convergence --cores 2 --configfile config/config.yaml config/fast.yaml config/convergence_fine.yaml
# with config/fast.yaml's numerics (Verlet, CFL 0.3, float32 pairs), which make the 7 mm runs
# affordable here (25-51 min each on one core beside other work, 2026-12-24; the 12 runs 1 h 34 min), and a longer window than the quick
# profile's (10 s of statistics, about 7 waves, against 4 s and 2 waves: the sampling noise
# of one wave's maximum is the limit of the coarse study). Outputs in
# results/convergence_fine/ (table, figure; docs/convergence/fine/ holds the recorded one).
convergence:
  cases: [d0.326_H0.14, d0.326_H0.08, d0.206_H0.12]   # impact, quasi-standing, broken
  dx: [0.02, 0.014, 0.01, 0.007]                      # m; the finest is the reference
  end_time: 16.0
  window: [6.0, 16.0]
  directory: results/convergence_fine
