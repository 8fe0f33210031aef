$schema: "https://json-schema.org/draft/2020-12/schema"
title: sphflume scene
description: >
  One SPH run: geometry (walls as polylines), fluid, optional piston paddle, gauges, probes,
  force panels, physics, numerics and output. SI units (m, s, kg, Hz). docs/scene.md explains
  every field; null means "derive it" (the loader writes the derived value into the resolved
  scene). Defaults listed here are those of sphflume.scene.model.
type: object
additionalProperties: false
required: [numerics, walls, fluid, run]
properties:
  name: {type: string, default: scene, description: name written into outputs}
  description: {type: string, default: "", description: free text}
  water_level:
    type: [number, "null"]
    default: null
    description: still-water level z, m (null = highest surface of the fluid regions)
  numerics:
    type: object
    additionalProperties: false
    required: [dx]
    properties:
      dx: {type: number, exclusiveMinimum: 0, description: "initial particle spacing, m"}
      h_factor:
        type: number
        exclusiveMinimum: 0
        default: 1.3010764773832475
        description: smoothing length h = h_factor * dx (default 0.92 * sqrt(2))
      sound_speed_coef:
        type: number
        exclusiveMinimum: 0
        default: 16.0
        description: c0 = coef * sqrt(g * reference_depth) (10 to 40 is usual)
      reference_depth:
        type: [number, "null"]
        exclusiveMinimum: 0
        default: null
        description: depth for c0, m (null = water_level - lowest wall z)
      cfl: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.2, description: CFL number}
      integrator:
        type: string
        enum: [predictor_corrector, verlet]
        default: predictor_corrector
        description: "time integration: predictor_corrector (Monaghan 1989, the paper) or verlet (one rate evaluation per step, an Euler step every verlet_euler_every steps; docs/scene.md)"
      verlet_euler_every: {type: integer, minimum: 1, default: 10, description: "Verlet: an Euler step every N steps (SPHysics 2D, DualSPHysics: 40; 10 here: the leapfrog lets dissipative and velocity-dependent terms grow a mode that flips sign every step, docs/scene.md)"}
      verlet_lagged_damping: {type: boolean, default: true, description: "Verlet: the damping terms (viscosity, density diffusion, the wall barrier's velocity terms) of a leapfrog step with the t_{n-1} velocities and densities, so that they damp the leapfrog's flip mode instead of growing it (docs/scene.md)"}
      pair_precision:
        type: string
        enum: [float64, float32]
        default: float64
        description: "arithmetic of the fluid-fluid pair terms (positions and r stay float64): float32 is faster, its rates agree with float64 to about 1e-6 of their largest values (docs/scene.md)"
      rest_density: {type: number, exclusiveMinimum: 0, default: 1000.0, description: "rho0, kg/m^3"}
      gravity: {type: number, exclusiveMinimum: 0, default: 9.81, description: "g, m/s^2 (acts towards -z)"}
      wall_clearance:
        type: number
        minimum: 0
        default: 0.5
        description: fluid particles start at least wall_clearance * dx from every wall
      lattice_origin:
        $ref: "#/$defs/point"
        default: [0.0, 0.0]
        description: the fluid lattice has nodes at origin + (i + 1/2, j + 1/2) dx, m
      lattice_jitter:
        type: number
        minimum: 0
        maximum: 0.25
        default: 0.0
        description: "each lattice node moved by a uniform random offset of at most lattice_jitter * dx in x and in z (seeds the lattice's rearrangement everywhere at once instead of from the walls; docs/scene.md)"
      lattice_seed: {type: integer, minimum: 0, default: 0, description: "seed of the lattice jitter's random offsets"}
  physics:
    type: object
    additionalProperties: false
    default: {}
    properties:
      sps: {type: boolean, default: true, description: Sub-Particle-Scale turbulence (Gotoh 2001)}
      shepard_every:
        type: integer
        minimum: 0
        default: 30
        description: Shepard density filter every N steps (0 = off)
      xsph_epsilon: {type: number, minimum: 0, maximum: 1, default: 0.0, description: XSPH epsilon}
      viscosity: {type: number, minimum: 0, default: 1.0e-6, description: "kinematic viscosity nu0, m^2/s"}
      artificial_alpha: {type: number, minimum: 0, maximum: 1, default: 0.02, description: Monaghan artificial viscosity alpha (paper 0)}
      density_diffusion: {type: number, minimum: 0, maximum: 1, default: 0.1, description: delta-SPH density diffusion delta (paper 0)}
      density_diffusion_form:
        type: string
        enum: [hydrostatic, renormalized]
        default: hydrostatic
        description: "what the density diffusion takes from rho_b - rho_a: hydrostatic (its hydrostatic part, Fourtakas et al. 2019) or renormalized (its linear part from renormalised density gradients, Antuono et al. 2010)"
      particle_shifting: {type: number, minimum: 0, maximum: 1, default: 0.0, description: "interior particle shifting per step, dr = -D h^2 grad C (0 = off): keeps the fluid from compacting; docs/scene.md"}
      kernel_correction: {type: boolean, default: true, description: kernel gradient correction of the pressure term}
      kernel_correction_at_surface: {type: boolean, default: false, description: "apply the kernel gradient correction at the free surface too (SPHysics 2D, the paper); false: blended out where the free surface, not a wall, truncates the kernel"}
      wall_model:
        type: string
        enum: [consistent, consistent_corners, monaghan_kos]
        default: consistent_corners
        description: "consistent_corners: repulsive barrier within dx/2 plus ghost wall terms, corner-aware at convex corners (blocks, berm edge); consistent: the same with straight-wall ghost terms everywhere (the default until 2026-12-20); monaghan_kos: the classic 2h repulsive force only (SPHysics, the paper)"
      barrier_range:
        type: [number, "null"]
        exclusiveMinimum: 0
        maximum: 4
        default: null
        description: "range of the walls' repulsive barrier in dx (null: the wall model's, 0.5 dx for the ghost wall models, 2h for monaghan_kos); a particle at rest dx/2 from a wall is at its edge, so with 0.5 the barrier carries part of the bottom rows' weight (still tank, dx = 0.02 m: pressure within 5.3 %; 0.3: 2.7 %); docs/scene.md"
      ghost_row_sum: {type: boolean, default: false, description: "sum the ghost wall terms' rows over the columns of the fluid lattice mirrored about the wall instead of integrating them along it: a lattice at rest next to a flat wall is balanced exactly (the integral is 1.3 % short at dx/2 and leaves the rows pulled into the wall); docs/scene.md"}
      concave_corner_terms: {type: boolean, default: false, description: "with wall_model consistent_corners: a right-angle concave corner (bed and wall, berm and caisson) carries both segments' ghost terms and takes their shared quadrant off once, instead of a ghost half-plane along the bisector, which pushes the particle in the corner out at about 178 m/s^2 (still tank, dx = 0.02 m); docs/scene.md"}
      settle_time: {type: number, minimum: 0, default: 0.5, description: "damped relaxation of the initial lattice before t = 0, s"}
      sps_region:
        description: "the SPS turbulence stress acts only on fluid particles inside this box, m (null = everywhere, the paper); outside it the SPS terms cost nothing; docs/scene.md"
        type: [object, "null"]
        $ref: "#/$defs/open_box"
        default: null
  domain:
    description: particles leaving this box are removed and counted (null = derived, see docs)
    type: [object, "null"]
    $ref: "#/$defs/box"
    default: null
  walls:
    type: array
    minItems: 1
    items: {type: object, $ref: "#/$defs/wall"}
  fluid:
    type: array
    minItems: 1
    items: {type: object, $ref: "#/$defs/fluid_region"}
  paddle:
    description: optional piston wavemaker (null = none)
    type: [object, "null"]
    $ref: "#/$defs/paddle"
    default: null
  gauges:
    type: array
    default: []
    items:
      type: object
      additionalProperties: false
      required: [x]
      properties:
        name: {type: string, description: "unique name (default g0, g1, ...)"}
        x: {type: number, description: "gauge position, m"}
  probes:
    type: array
    default: []
    items:
      type: object
      additionalProperties: false
      required: [x, z]
      properties:
        name: {type: string, description: "unique name (default p0, p1, ...)"}
        x: {type: number, description: m}
        z: {type: number, description: m}
  force_panels:
    type: array
    default: []
    items: {type: object, $ref: "#/$defs/force_panel"}
  blocks:
    type: array
    default: []
    description: fixed rectangular blocks (armour units) whose force is recorded
    items: {type: object, $ref: "#/$defs/block"}
  sponges:
    type: array
    default: []
    description: >
      damping zones that absorb the waves reaching them: the velocity is damped at the rate
      beta(x) = strength * s^power, s from 0 at x_start to 1 at x_end (Carmigniani & Violeau
      2018; docs/scene.md "sponges")
    items: {type: object, $ref: "#/$defs/sponge"}
  shepard_region:
    description: the Shepard filter acts only on fluid particles inside this box (null = everywhere)
    type: [object, "null"]
    $ref: "#/$defs/open_box"
    default: null
  refinement:
    description: >
      split every fluid particle into daughters at split_time and go on at the fine spacing
      dx / sqrt(daughters) (Neves et al. 2013; docs/refinement.md) (null = no splitting)
    type: [object, "null"]
    default: null
    additionalProperties: false
    required: [split_time]
    properties:
      split_time: {type: number, exclusiveMinimum: 0, description: "simulated time of the split, s (before run.end_time)"}
      daughters:
        type: integer
        enum: [2, 3, 4]
        default: 4
        description: "daughters per particle: 4 (square, dx/2), 2 (diagonal pair, dx/sqrt 2) or 3 (triangle, dx/sqrt 3)"
      max_cfl:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.2
        description: "largest CFL number of the fine phase (it runs at min(numerics.cfl, max_cfl)): the split state is not stable at the 0.3 of config/fast.yaml (docs/refinement.md)"
      relax_time:
        type: number
        minimum: 0
        maximum: 1
        default: 0.03
        description: "damped relaxation of the daughters at frozen density right after the split, s (0 = off, the split in place; velocities restored after it; damping time relax_time / 3): keeps the level that the daughters' first rearrangement otherwise loses (docs/refinement.md)"
      shift_time:
        type: number
        minimum: 0
        maximum: 10
        default: 0.3
        description: "interior particle shifting for this long after the split, s (0 = none; only where physics.particle_shifting is 0): spreads the daughters, which sit on their mothers' disorder, evenly; without it the fine fluid packs closer than its volume says and loses level (docs/refinement.md, 'Shifting after the split')"
      shift_coefficient:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.2
        description: "D of the shifting after the split, dr = -D h^2 grad C per step (as physics.particle_shifting)"
  run:
    type: object
    additionalProperties: false
    required: [end_time]
    properties:
      end_time: {type: number, exclusiveMinimum: 0, description: "simulated time, s"}
      force_rate: {type: number, minimum: 1000, default: 1000.0, description: "force panel output rate, Hz"}
      probe_rate:
        type: [number, "null"]
        exclusiveMinimum: 0
        default: null
        description: pressure probe output rate, Hz (null = force_rate)
      gauge_rate: {type: number, minimum: 50, default: 50.0, description: "gauge output rate, Hz"}
      snapshot_times:
        type: array
        default: []
        items: {type: number, minimum: 0}
        description: particle snapshot times, s
      snapshot_windows:
        type: array
        default: []
        items:
          type: object
          additionalProperties: false
          required: [start, end, interval]
          properties:
            start: {type: number, minimum: 0, description: s}
            end: {type: number, minimum: 0, description: s}
            interval: {type: number, exclusiveMinimum: 0, description: s between snapshots}
      checkpoint_interval:
        type: [number, "null"]
        exclusiveMinimum: 0
        default: null
        description: simulated seconds between checkpoints (null = no checkpoints)

$defs:
  point:
    type: array
    items: {type: number}
    minItems: 2
    maxItems: 2
    description: "[x, z], m"
  box:
    additionalProperties: false
    required: [x_min, x_max, z_min, z_max]
    properties:
      x_min: {type: number}
      x_max: {type: number}
      z_min: {type: number}
      z_max: {type: number}
  open_box:
    additionalProperties: false
    properties:
      x_min: {type: [number, "null"], default: null}
      x_max: {type: [number, "null"], default: null}
      z_min: {type: [number, "null"], default: null}
      z_max: {type: [number, "null"], default: null}
  wall:
    type: object
    additionalProperties: false
    required: [vertices]
    properties:
      name: {type: string, description: "unique name (default wall0, wall1, ...)"}
      vertices:
        type: array
        minItems: 2
        items: {$ref: "#/$defs/point"}
        description: polyline vertices [[x, z], ...] in order of travel, m
      fluid_side:
        enum: [left, right]
        description: side of the direction of travel on which the fluid lies
      fluid_point:
        $ref: "#/$defs/point"
        description: a point on the fluid side (alternative to fluid_side)
  fluid_region:
    type: object
    required: [type]
    properties:
      type: {enum: [rectangle, fill], description: kind of region}
    allOf:
      - if: {required: [type], properties: {type: {const: rectangle}}}
        then:
          additionalProperties: false
          required: [x_min, x_max, z_min, z_max]
          properties:
            type: {const: rectangle}
            name: {type: string}
            x_min: {type: number}
            x_max: {type: number}
            z_min: {type: number}
            z_max: {type: number, description: "free surface of this region, m"}
      - if: {required: [type], properties: {type: {const: fill}}}
        then:
          additionalProperties: false
          required: [level]
          properties:
            type: {const: fill}
            name: {type: string}
            level: {type: number, description: "fill with water up to this z, m"}
            x_min: {type: [number, "null"], description: "m (null = paddle x0, else domain x_min)"}
            x_max: {type: [number, "null"], description: m (null = domain x_max)}
  paddle:
    additionalProperties: false
    required: [wave]
    properties:
      x0: {type: number, default: 0.0, description: "rest position of the paddle face, m"}
      z_min: {type: [number, "null"], default: null, description: "bottom of the face, m (null = bed at x0)"}
      z_max: {type: [number, "null"], default: null, description: "top of the face, m (null = domain z_max)"}
      depth:
        type: [number, "null"]
        exclusiveMinimum: 0
        default: null
        description: still-water depth at the paddle, m (null = water_level - bed z at x0)
      wave:
        type: object
        additionalProperties: false
        description: "target wave: regular (default) or an elevation series at a coupling section"
        properties:
          type:
            enum: [regular, series]
            default: regular
            description: "regular: height/period (linear or second order); series: coupling from an elevation record"
          height: {type: number, exclusiveMinimum: 0, description: "regular: target wave height H, m"}
          period: {type: number, exclusiveMinimum: 0, description: "regular: wave period T, s"}
          order:
            enum: [1, 2]
            default: 1
            description: "regular: 1 = linear generation; 2 = Madsen (1971) second-order stroke correction"
          file: {type: [string, "null"], description: "series: CSV (columns time, elevation) or netCDF file, relative to the scene file"}
          variable: {type: string, default: elevation, description: "series: elevation column (CSV) or variable (netCDF)"}
          gauge: {type: [string, "null"], default: null, description: "series: gauge name when the netCDF variable has a gauge dimension"}
          window:
            type: [array, "null"]
            items: {type: number}
            minItems: 2
            maxItems: 2
            default: null
            description: "series: [t_start, t_end] of the record to analyse, s (null = all)"
          x_coupling: {type: [number, "null"], default: null, description: "series: x of the coupling section, m (null = paddle x0)"}
          energy_fraction:
            type: number
            exclusiveMinimum: 0
            maximum: 1
            default: 0.999
            description: "series: share of the record's energy (within the band) kept in the significant components"
          min_frequency: {type: [number, "null"], minimum: 0, default: null, description: "series: lowest frequency kept, Hz (null = all)"}
          max_frequency: {type: [number, "null"], exclusiveMinimum: 0, default: null, description: "series: highest frequency kept, Hz (null = all)"}
          components:
            type: [object, "null"]
            default: null
            description: "series: resolved components at the coupling section, eta = sum a cos(2 pi f t + phase) (null = from the file)"
            additionalProperties: false
            required: [frequency, amplitude, phase]
            properties:
              frequency: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0}, description: Hz}
              amplitude: {type: array, minItems: 1, items: {type: number, minimum: 0}, description: m}
              phase: {type: array, minItems: 1, items: {type: number}, description: rad}
          ramp_time: {type: [number, "null"], minimum: 0, default: null, description: "s (null = 2 T; series: 2 peak periods)"}
          absorption: {type: boolean, default: true, description: active absorption on/off}
          absorption_gain:
            enum: [shallow_water, transfer_function]
            default: shallow_water
            description: "sqrt(g/h) (paper) or omega/(H/S) at the target (series: peak) period"
          drift_correction: {type: boolean, default: true, description: mean-position correction on/off}
          drift_time:
            type: [number, "null"]
            exclusiveMinimum: 0
            default: null
            description: "drift-correction time constant, s (null = 2 T; series: 2 peak periods)"
        allOf:
          - if: {properties: {type: {const: regular}}}
            then: {required: [height, period]}
  force_panel:
    type: object
    additionalProperties: false
    required: [start, end]
    properties:
      name: {type: string, description: "unique name (default panel0, ...)"}
      start: {$ref: "#/$defs/point"}
      end: {$ref: "#/$defs/point"}
      n_probes: {type: [integer, "null"], minimum: 1, default: null, description: number of probes}
      spacing:
        type: [number, "null"]
        exclusiveMinimum: 0
        default: null
        description: "probe spacing along the panel, m, at most dx (null = from n_probes, else dx)"
      offset:
        type: [number, "null"]
        minimum: 0
        default: null
        description: "distance of the probes from the wall into the fluid, m (null = dx)"
  sponge:
    type: object
    additionalProperties: false
    required: [x_start, x_end, strength]
    properties:
      name: {type: string, description: "unique name (default sponge0, sponge1, ...)"}
      x_start: {type: number, description: "where the damping begins (rate 0), m"}
      x_end: {type: number, description: "where it reaches its full strength (and stays beyond), m; > x_start for a zone at the far end, < x_start for one towards smaller x"}
      strength:
        type: number
        exclusiveMinimum: 0
        description: "largest damping rate beta (1/s): the velocity decays as exp(-beta t) there"
      power:
        type: number
        minimum: 0
        maximum: 8
        default: 2.0
        description: "exponent of the ramp s^power from x_start to x_end (0: the full strength over the whole zone)"
  block:
    type: object
    additionalProperties: false
    required: [center, width, height]
    properties:
      name: {type: string, description: "unique name (default block0, block1, ...)"}
      center: {$ref: "#/$defs/point", description: "[x, z] of the block's centre, m"}
      width: {type: number, exclusiveMinimum: 0, description: "side along the block's own x axis (bottom and top faces), m; at least dx"}
      height: {type: number, exclusiveMinimum: 0, description: "side along the block's own z axis (left and right faces), m; at least dx"}
      angle:
        type: number
        minimum: -360
        maximum: 360
        default: 0.0
        description: rotation of the block counter-clockwise about its centre, degrees
      dry_faces:
        type: array
        default: []
        items: {enum: [bottom, right, top, left]}
        description: "faces (in the block's own frame) that no water reaches, besides those found lying on another solid"
      spacing:
        type: [number, "null"]
        exclusiveMinimum: 0
        default: null
        description: "probe spacing along each face, m, dx/100 to dx (null = dx)"
      offset:
        type: [number, "null"]
        minimum: 0
        default: null
        description: "distance of the face probes from the block into the water, m (null = dx)"
