"""validation/lone_particles.py's full-water volume fraction (the floor of its probe variant)."""
import importlib.util
from pathlib import Path

import pytest

from sphflume.sph.kernel import DEFAULT_H_FACTOR

SCRIPT = Path(__file__).resolve().parents[1] / "validation" / "lone_particles.py"


def load_script():
    spec = importlib.util.spec_from_file_location("lone_particles", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("offset_in_h, expected", [(2.5, 1.0), (0.0, 0.5)])
def test_full_water_fraction_is_the_kernel_share_on_the_water_side(offset_in_h, expected):
    """A probe 2h or more off the wall sees a full kernel of water (1); one on the wall line
    half of it (the lattice starts dx/2 off the wall, so the half-kernel's lattice sum)."""
    dx = 0.025
    h = DEFAULT_H_FACTOR * dx
    fraction = load_script().full_water_fraction(offset_in_h * h, dx, h)
    assert fraction == pytest.approx(expected, abs=0.01)


def test_the_breakwater_probes_see_most_of_a_full_kernel():
    """The panel's probes sit 1 dx off the wall: between half and all of the kernel (0.879)."""
    dx = 0.025
    h = DEFAULT_H_FACTOR * dx
    fraction = load_script().full_water_fraction(dx, dx, h)
    assert 0.85 < fraction < 0.90
