"""validation/face_probes.py: the second panel it adds to a study scene."""
import numpy as np

from sphflume.scene import load_scene, write_scene
from sphflume.scene.breakwater import composite_breakwater


def test_the_1dx_panel_is_the_wall_panel_moved_1dx_into_the_fluid(validation_script, tmp_path):
    script = validation_script("face_probes")
    dx = 0.025
    path = tmp_path / "scene.yaml"
    write_scene(composite_breakwater(d=0.326, H=0.12, T=1.3, dx=dx, end_time=1.0, warn=False),
                path)
    script.add_1dx_panel(path, dx)
    face, one_dx = load_scene(path, warn=False).force_panels
    assert (face.name, one_dx.name) == script.PANELS
    assert face.offset == 0.0 and one_dx.offset == dx
    (x0, z0), (x1, z1) = face.probe_points(), one_dx.probe_points()
    assert np.allclose(x1, x0 - dx) and np.array_equal(z0, z1)  # the wall faces -x
    assert one_dx.hydrostatic_force(0.326, 1000.0, 9.81) == face.hydrostatic_force(
        0.326, 1000.0, 9.81)
