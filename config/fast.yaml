# Faster numerics for any profile (README, "Time step and integrator" and "Cost"):
#   snakemake --configfile config/paper.yaml config/fast.yaml --profile workflow/profiles/slurm
# Verlet time integration (one rate evaluation per step instead of the predictor-corrector's
# two), a 1.5x longer step (CFL 0.3 instead of the paper's 0.2) and the pair loop in float32:
# 3x fewer rate evaluations, each about 1.1x faster. On the breakwater's impact cases at
# dx = 20 mm and the breaking one at 10 mm (10 s each) the force statistics stayed within the
# noise twins' spread, the incident heights within 2 % at 20 mm (4 % low at 10 mm, where a
# noise twin alone moves it by 3 %), and no particle was lost to the numerics; the paper's case projects to 3.9-4.5 h on
# 2 cores instead of about 12 h. Rerun with the corner-aware walls (2026-12-22, README "Time step and
# integrator"): the same at d = 0.326 m (H = 0.08, 0.14, 0.16 m); at the almost-dry toe (d = 0.186 m,
# 25 mm) its two-wave maxima moved +26 / -31 % against the noise twin's +2 / -7 %, the incident height -4 %.
# An Euler step every 10 steps (the scene default; SPHysics 2D's 40 let a thin layer on the
# almost-dry berm, d = 0.206 m, flip its density every step until it left the density range:
# sph/integrator.py; since the walls' drop limit lost its switch at rest density, 2026-12-24,
# every 40 lost nothing in validation/toe_corner.py's four runs at 14 mm: README "the drop limit
# without a switch"), and its damping terms lagged to t_{n-1} in the leapfrog steps (the scene
# default numerics.verlet_lagged_damping: README "Verlet's damping terms lagged").
# Keys not given here keep the values of the other files.
resolution:
  integrator: verlet
  cfl: 0.3
  verlet_euler_every: 10
  pair_precision: float32
