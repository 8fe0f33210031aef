# Default study: the paper's two series (Didier et al., LNEC, section 3) at the quick resolution.
# Every key is explained in config/README.md; the schema is workflow/schemas/config.schema.yaml.
study: didier_lnec_quick

waves:
  period: 1.3            # s, regular waves (paper: T = 1.3 s)

geometry:                # composite breakwater (paper section 3, DESIGN.md section 1)
  toe_x: 3.62            # m, mound toe distance from the paddle rest position
  mound_height: 0.181    # m
  slope: 3.0             # seaward slope, horizontal:vertical (1:3)
  berm_width: 0.2        # m
  wall_crest: 0.566      # m above the flat bottom

# The paper's cross of two series; string ids are the Snakemake wildcards (no float wildcards).
cases:
  - {id: d0.186_H0.12, d: 0.186, H: 0.12, series: depth}
  - {id: d0.206_H0.12, d: 0.206, H: 0.12, series: depth}
  - {id: d0.226_H0.12, d: 0.226, H: 0.12, series: depth}
  - {id: d0.246_H0.12, d: 0.246, H: 0.12, series: depth}
  - {id: d0.266_H0.12, d: 0.266, H: 0.12, series: depth}
  - {id: d0.286_H0.12, d: 0.286, H: 0.12, series: depth}
  - {id: d0.306_H0.12, d: 0.306, H: 0.12, series: depth}
  - {id: d0.326_H0.12, d: 0.326, H: 0.12, series: [depth, height]}
  - {id: d0.346_H0.12, d: 0.346, H: 0.12, series: depth}
  - {id: d0.326_H0.06, d: 0.326, H: 0.06, series: height}
  - {id: d0.326_H0.08, d: 0.326, H: 0.08, series: height}
  - {id: d0.326_H0.10, d: 0.326, H: 0.10, series: height}
  - {id: d0.326_H0.14, d: 0.326, H: 0.14, series: height}
  - {id: d0.326_H0.16, d: 0.326, H: 0.16, series: height}

resolution:              # the quick profile (a laptop, <= 30 min for all 14 cases on 2 cores);
  profile: quick         # config/paper.yaml has the paper's
  dx: 0.025              # m, particle spacing (about 2,100 particles at d = 0.326 m)
  end_time: 10.0         # s, simulated time (13 s with window [6, 13]: 5 waves, 32 min)

analysis:
  window: [6.0, 10.0]    # s, statistics window [start, end]: waves at full height at the
                         # wall; 3 periods, 2 waves per statistic (sampling noise: README)
  lowpass_hz: 10.0       # zero-phase low-pass cutoff for the filtered maxima

snapshots:               # particle snapshots for Figs 6-9, 15-17 (instants of the force maxima)
  periods: 2.0           # window over the last `periods` wave periods of the run (2: it holds
                         # the last whole wave of the analysis window, whose maxima the figures show)
  interval: 0.02         # s between snapshots

cost:                    # the cost projection (part of `all`): each case's run projected to the
                         # paper's resolution; the cost per particle-step timed here (~3 min)
  dx: 0.00397            # m, projected to (the paper's)
  end_time: 40.0         # s, projected to (the paper's)
  case: {d: 0.326, H: 0.12}   # timed at dx: runs to timing_time and to twice that
  timing_time: 0.004
  repeats: 3             # passes, thread counts alternating; the median cost counts
  threads: [1, 2]        # timed; the largest is the job's threads (it runs alone on 2 cores)
  cores: [16, 32]        # cluster nodes projected to (a range: not measured)

resources:
  threads: 1             # per simulation: two cases run side by side on 2 cores
  mem_mb: 2000
  runtime_min: 120

convergence:             # `snakemake convergence` (speed against error; not part of `all`)
  cases: [d0.326_H0.14, d0.326_H0.08, d0.206_H0.12]   # impact, quasi-standing, broken
  dx: [0.03, 0.025, 0.02, 0.015]                      # m; the finest is the reference
