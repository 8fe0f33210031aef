$schema: "https://json-schema.org/draft/2020-12/schema"
description: sphflume study configuration (config/README.md explains every key)
type: object
additionalProperties: false
properties:
  study:
    type: string
    description: name of the study, written into every output
    default: sphflume_study
  waves:
    type: object
    additionalProperties: false
    default: {}
    properties:
      period:
        type: number
        exclusiveMinimum: 0
        default: 1.3
        description: regular wave period T, s
  geometry:
    type: object
    additionalProperties: false
    default: {}
    properties:
      toe_x: {type: number, exclusiveMinimum: 0, default: 3.62, description: "mound toe x from the paddle, m"}
      mound_height: {type: number, exclusiveMinimum: 0, default: 0.181, description: "mound height, m"}
      slope: {type: number, exclusiveMinimum: 0, default: 3.0, description: seaward slope run/rise}
      berm_width: {type: number, minimum: 0, default: 0.2, description: "berm width in front of the wall, m"}
      wall_crest: {type: number, exclusiveMinimum: 0, default: 0.566, description: "wall crest above the bottom, m"}
  cases:
    type: array
    description: explicit case list (the paper's two series by default)
    default: []
    items:
      type: object
      additionalProperties: false
      required: [id, d, H]
      properties:
        id: {type: string, pattern: "^[A-Za-z0-9_.-]+$", description: case id (a Snakemake wildcard)}
        d: {type: number, exclusiveMinimum: 0, description: "still-water depth at the paddle, m"}
        H: {type: number, exclusiveMinimum: 0, description: "target wave height, m"}
        series:
          description: which paper series (tables/figures) the case belongs to
          oneOf:
            - {type: string, enum: [depth, height, extra]}
            - {type: array, items: {type: string, enum: [depth, height, extra]}, minItems: 1}
          default: extra
  grid:
    type: object
    additionalProperties: false
    description: optional full d x H matrix, added to the explicit cases
    default: {enabled: false}
    properties:
      enabled: {type: boolean, default: false}
      d: {type: array, items: {type: number, exclusiveMinimum: 0}, default: []}
      H: {type: array, items: {type: number, exclusiveMinimum: 0}, default: []}
  resolution:
    type: object
    additionalProperties: false
    default: {}
    properties:
      profile: {type: string, default: quick, description: name of the resolution profile}
      dx: {type: number, exclusiveMinimum: 0, maximum: 0.1, default: 0.02, description: "particle spacing, m"}
      end_time: {type: number, exclusiveMinimum: 0, default: 20.0, description: "simulated time, s"}
      integrator:
        type: string
        enum: [predictor_corrector, verlet]
        default: predictor_corrector
        description: "time integration of every case (the scene's numerics.integrator): predictor_corrector (the paper) or verlet (one rate evaluation per step: about half the cost; README, Time step and integrator)"
      cfl:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.2
        description: "Courant number of every case's time step (the scene's numerics.cfl; the paper: 0.2); the cost of a simulated second scales with 1/cfl (README, Time step and integrator)"
      verlet_euler_every:
        type: integer
        minimum: 1
        description: "Verlet only: an Euler step every N steps (the scene's numerics.verlet_euler_every; README, Time step and integrator)"
      verlet_lagged_damping:
        type: boolean
        description: "Verlet only: the damping terms of a leapfrog step at t_{n-1} (the scene's numerics.verlet_lagged_damping, default true; README, Time step and integrator)"
      pair_precision:
        type: string
        enum: [float64, float32]
        default: float64
        description: "arithmetic of the fluid-fluid pair terms of every case (the scene's numerics.pair_precision): float32 is about 1.1x faster per step (README, Time step and integrator)"
      lattice_jitter:
        type: number
        minimum: 0
        maximum: 0.25
        default: 0.0
        description: "every case's initial lattice nodes moved by a seeded uniform offset of at most this fraction of dx (the scene's numerics.lattice_jitter; validation/README.md, The lattice's rearrangement fronts)"
      lattice_seed: {type: integer, minimum: 0, default: 0, description: "seed of the lattice jitter (the scene's numerics.lattice_seed)"}
  physics:
    type: object
    default: {}
    description: "physics fields of every case's scene (docs/scene.md, physics; e.g. density_diffusion: 0.02), checked against the scene schema; fields not given keep the scene's defaults"
  analysis:
    type: object
    additionalProperties: false
    default: {}
    properties:
      window:
        type: array
        items: {type: number, minimum: 0}
        minItems: 2
        maxItems: 2
        default: [8.0, 20.0]
        description: statistics window [start, end], s
      lowpass_hz: {type: number, exclusiveMinimum: 0, default: 10.0, description: "zero-phase low-pass cutoff, Hz"}
  snapshots:
    type: object
    additionalProperties: false
    default: {}
    description: particle snapshots for the figures at the force maxima (dense window at the end)
    properties:
      periods: {type: number, exclusiveMinimum: 0, default: 2.0, description: "snapshot window length before end_time, in wave periods (2: it holds a whole wave, whatever the phase of the run end)"}
      interval: {type: number, exclusiveMinimum: 0, default: 0.02, description: "time between snapshots, s"}
  convergence:
    type: object
    additionalProperties: false
    default: {}
    description: "`snakemake convergence`: chosen cases re-run at a series of dx (speed against error)"
    properties:
      cases: {type: array, items: {type: string}, default: [], description: case ids from cases (or grid)}
      dx: {type: array, items: {type: number, exclusiveMinimum: 0, maximum: 0.1}, default: [], description: "particle spacings, m"}
      end_time: {type: number, exclusiveMinimum: 0, description: "simulated time, s (default: resolution.end_time)"}
      window:
        type: array
        items: {type: number, minimum: 0}
        minItems: 2
        maxItems: 2
        description: "statistics window [start, end] of these runs, s (default: analysis.window)"
      directory: {type: string, minLength: 1, default: results/convergence, description: "where the runs, the table and the figure go (a second study beside the first)"}
  cost:
    type: object
    additionalProperties: false
    default: {}
    description: "the cost projection (results/tables/table_cost.*, results/figures/cost_projection.*): each case's run projected to dx and end_time, the cost per particle-step timed on this machine"
    properties:
      dx: {type: number, exclusiveMinimum: 0, maximum: 0.1, default: 0.00397, description: "particle spacing projected to, m (the paper's 3.97 mm)"}
      end_time: {type: number, exclusiveMinimum: 0, default: 40.0, description: "simulated time projected to, s (the paper's 40 s)"}
      case:
        type: object
        additionalProperties: false
        default: {}
        description: the breakwater case timed at dx (any d, H of the breakwater; need not be a study case)
        properties:
          d: {type: number, exclusiveMinimum: 0, default: 0.326, description: "still-water depth, m"}
          H: {type: number, exclusiveMinimum: 0, default: 0.12, description: "wave height, m"}
      timing_time: {type: number, exclusiveMinimum: 0, maximum: 1.0, default: 0.004, description: "simulated time of the shorter timing run at dx, s; the longer runs twice as long, and their difference is the cost (about 110 and 230 steps at 3.97 mm)"}
      repeats: {type: integer, minimum: 1, default: 3, description: "timing passes (a run to timing_time and one to twice that per thread count, the counts alternating); the median cost counts"}
      threads: {type: array, items: {type: integer, minimum: 1}, minItems: 1, default: [1, 2], description: "thread counts timed (1 must be one; the largest is the timing job's threads)"}
      cores: {type: array, items: {type: integer, minimum: 2}, default: [16, 32], description: "cores per cluster node projected to (not measured)"}
  resources:
    type: object
    additionalProperties: false
    default: {}
    properties:
      threads: {type: integer, minimum: 1, default: 2}
      mem_mb: {type: integer, minimum: 100, default: 2000}
      runtime_min: {type: integer, minimum: 1, default: 120}
