# Conda environment for cluster users running
#   snakemake --software-deployment-method conda
# Keep in sync with pyproject.toml [project.dependencies] and its `test` extra
# (tests/test_packaging.py checks it).
name: sphflume
channels:
  - conda-forge
  - bioconda
dependencies:
  - python>=3.11
  - pip
  - snakemake>=9,<10
  - snakemake-executor-plugin-slurm>=1.0
  - numpy>=1.26
  - numba>=0.59
  - pandas>=2.1
  - xarray>=2024.1
  - netCDF4>=1.6
  - matplotlib>=3.8
  - seaborn>=0.13
  - scipy>=1.11
  - pyyaml>=6
  - jsonschema>=4.20
  - pytest>=8
  - pytest-xdist>=3.5
  - hypothesis>=6.90
  - pip:
      - -e ../
