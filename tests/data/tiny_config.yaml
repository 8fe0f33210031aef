# Tiny study used by the tests (dry runs: tests/test_workflow_dry.py; real runs, locally and
# through SLURM: tests/workflow/): two cases, very coarse. d0.326_H0.12 is in both series (as in
# config/config.yaml), so the tables of both series have rows; figures of d or H values not in
# this run say so on the figure.
study: tiny
cases:
  - {id: d0.326_H0.12, d: 0.326, H: 0.12, series: [depth, height]}
  - {id: d0.206_H0.12, d: 0.206, H: 0.12, series: depth}
resolution:
  profile: smoke
  dx: 0.04
  end_time: 5.0          # s: 3.8 periods (the first wave reaches the wall at 3.5 s); 20-40 s of solver time per case on one core
analysis:
  window: [2.5, 5.0]     # s, inside the run: one wave per case (to 4.5 s the d0.326 wave,
                         # its force segment from 3.51 s since the absorption reference at its
                         # gauge, stop 8, did not fit)
resources:
  threads: 1
cost:                    # the projection, cheap: from the runs' 0.04 m to 0.02 m, timed there
  dx: 0.02
  end_time: 10.0
  timing_time: 0.02
