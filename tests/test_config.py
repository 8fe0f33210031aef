"""Config schema: defaults filled, wrong types and unknown keys rejected with the key named."""
import copy
import math

import numpy as np
import pytest
import yaml
from snakemake.exceptions import WorkflowError
from snakemake.utils import validate

from sphflume.study import cases_from_config


def load(path):
    with open(path) as fh:
        return yaml.safe_load(fh)


@pytest.fixture
def schema(root):
    return str(root / "workflow" / "schemas" / "config.schema.yaml")


@pytest.mark.parametrize("name", ["config/config.yaml", "tests/data/tiny_config.yaml"])
def test_shipped_configs_validate(root, schema, name):
    config = load(root / name)
    validate(config, schema, set_default=True)
    cases = cases_from_config(config)
    assert len(cases) >= 2
    assert config["waves"]["period"] > 0  # default filled in for the tiny config


def test_default_config_is_the_papers_two_series(root, schema):
    config = load(root / "config/config.yaml")
    validate(config, schema, set_default=True)
    cases = cases_from_config(config)
    depth = sorted(c.d for c in cases if "depth" in c.series)
    height = sorted(c.H for c in cases if "height" in c.series)
    assert len(cases) == 14
    assert depth == pytest.approx([0.186 + 0.02 * i for i in range(9)])
    assert height == pytest.approx([0.06, 0.08, 0.10, 0.12, 0.14, 0.16])


def test_paper_profile_overlays_validate(root, schema):
    config = load(root / "config/config.yaml")
    config.update(load(root / "config/paper.yaml"))
    validate(config, schema, set_default=True)
    assert config["resolution"]["dx"] == pytest.approx(3.97e-3)


def test_defaults_filled_in_nested(root, schema):
    config = {"cases": [{"id": "a", "d": 0.3, "H": 0.1}]}
    validate(config, schema, set_default=True)
    assert config["geometry"]["toe_x"] == pytest.approx(3.62)
    assert config["resolution"]["dx"] > 0


def test_wrong_type_names_the_key(root, schema):
    config = load(root / "tests/data/tiny_config.yaml")
    config["resolution"]["dx"] = "fine"
    with pytest.raises(WorkflowError, match="dx"):
        validate(config, schema, set_default=True)


def test_unknown_key_names_the_key(root, schema):
    config = load(root / "tests/data/tiny_config.yaml")
    bad = copy.deepcopy(config)
    bad["resolution"]["dxx"] = 0.01
    with pytest.raises(WorkflowError, match="dxx"):
        validate(bad, schema, set_default=True)
    bad = copy.deepcopy(config)
    bad["sovler"] = {}
    with pytest.raises(WorkflowError, match="sovler"):
        validate(bad, schema, set_default=True)


def test_grid_expands_every_d_with_every_h():
    config = {"grid": {"enabled": True, "d": [0.2, 0.3], "H": [0.1, 0.12, 0.14]}}
    cases = cases_from_config(config)
    assert len(cases) == 6
    assert {c.id for c in cases} >= {"d0.200_H0.10", "d0.300_H0.14"}


def test_duplicate_id_with_other_parameters_is_an_error():
    config = {"cases": [{"id": "x", "d": 0.3, "H": 0.1}, {"id": "x", "d": 0.2, "H": 0.1}]}
    with pytest.raises(ValueError, match="'x'"):
        cases_from_config(config)


@pytest.mark.parametrize("name", ["config/config.yaml", "tests/data/tiny_config.yaml", "{}"])
def test_validate_config_fills_the_same_defaults_as_snakemake(root, schema, name):
    from sphflume.study import validate_config

    config = {"cases": [{"id": "a", "d": 0.3, "H": 0.1}]} if name == "{}" else load(root / name)
    ours, theirs = copy.deepcopy(config), copy.deepcopy(config)
    validate(theirs, schema, set_default=True)
    assert validate_config(ours) is ours
    assert ours == theirs


def test_package_config_schema_is_the_workflow_schema(root):
    from sphflume.study import config_schema

    assert config_schema() == load(root / "workflow" / "schemas" / "config.schema.yaml")


def test_workflow_stops_on_a_bad_config_naming_the_key(root, tmp_path):
    import subprocess
    import sys

    config = load(root / "tests/data/tiny_config.yaml")
    config["analysis"]["window"] = [1.0, 30.0]
    path = tmp_path / "config.yaml"
    path.write_text(yaml.safe_dump(config))
    out = subprocess.run([sys.executable, "-m", "snakemake", "-s", str(root / "Snakefile"),
                          "-d", str(tmp_path), "--cores", "1", "-n", "--configfile", str(path)],
                         capture_output=True, text=True, timeout=300)
    assert out.returncode != 0
    assert "analysis.window: [1.0, 30.0] ends after resolution.end_time = 5 s" in (
        out.stdout + out.stderr)


def test_readme_error_example_is_what_the_check_prints(root):
    from sphflume.study import ConfigError, validate_config

    text = (root / "config" / "README.md").read_text()
    example = text.split("```\n")[1].split("```")[0].strip()
    config = {"cases": [{"id": "a", "d": 0.3, "H": 0.1}], "resolution": {"dx": "fine"},
              "analysis": {"windw": [1, 2]}}
    with pytest.raises(ConfigError) as info:
        validate_config(config)
    assert str(info.value) == example


def test_physics_overrides_reach_every_scene_and_bad_ones_are_named():
    from sphflume.scene.breakwater import breakwater_from_config
    from sphflume.study import ConfigError, validate_config

    case = [{"id": "d0.326_H0.08", "d": 0.326, "H": 0.08}]
    config = validate_config({"cases": case,
                              "physics": {"density_diffusion": 0.02, "sps": False}})
    scene = breakwater_from_config(config, 0.326, 0.08, dx=0.04, warn=False)
    assert scene.physics.density_diffusion == 0.02 and scene.physics.sps is False
    assert scene.physics.artificial_alpha == 0.02          # not given: the scene's default
    plain = breakwater_from_config(validate_config({"cases": case}), 0.326, 0.08, dx=0.04,
                                   warn=False)
    assert plain.physics.density_diffusion == 0.1
    with pytest.raises(ConfigError) as err:
        validate_config({"cases": case,
                         "physics": {"density_difusion": 0.02, "artificial_alpha": 2}})
    text = str(err.value)
    assert "physics: unknown field 'density_difusion'" in text
    assert "physics.artificial_alpha: 2 is out of range" in text


def test_resolution_numerics_reach_every_scene_and_bad_ones_are_named():
    from sphflume.scene.breakwater import breakwater_from_config
    from sphflume.study import ConfigError, validate_config

    case = [{"id": "d0.326_H0.08", "d": 0.326, "H": 0.08}]
    fast = {"integrator": "verlet", "cfl": 0.3, "verlet_euler_every": 20,
            "verlet_lagged_damping": False, "pair_precision": "float32"}
    config = validate_config({"cases": case, "resolution": fast})
    numerics = breakwater_from_config(config, 0.326, 0.08, dx=0.04, warn=False).numerics
    assert (numerics.integrator, numerics.cfl, numerics.verlet_euler_every,
            numerics.verlet_lagged_damping, numerics.pair_precision) == (
                "verlet", 0.3, 20, False, "float32")
    plain = breakwater_from_config(validate_config({"cases": case}), 0.326, 0.08, dx=0.04,
                                   warn=False).numerics
    assert (plain.integrator, plain.cfl, plain.verlet_lagged_damping) == (
        "predictor_corrector", 0.2, True)
    with pytest.raises(ConfigError, match=r"resolution.verlet_euler_every: 0 is"):
        validate_config({"cases": case, "resolution": {"verlet_euler_every": 0}})
    jittered = validate_config({"cases": case, "resolution": {"lattice_jitter": 0.02,
                                                              "lattice_seed": 3}})
    scene = breakwater_from_config(jittered, 0.326, 0.08, dx=0.04, warn=False)
    assert (scene.numerics.lattice_jitter, scene.numerics.lattice_seed) == (0.02, 3)
    lattice = breakwater_from_config(validate_config({"cases": case}), 0.326, 0.08, dx=0.04,
                                     warn=False)
    assert lattice.numerics.lattice_jitter == 0.0
    moved = np.hypot(scene.fluid_particles().x - lattice.fluid_particles().x,
                     scene.fluid_particles().z - lattice.fluid_particles().z)
    assert 0.0 < moved.max() <= 0.02 * 0.04 * math.sqrt(2.0) + 1e-15
    with pytest.raises(ConfigError, match=r"resolution.lattice_jitter: 0.5 is out of range"):
        validate_config({"cases": case, "resolution": {"lattice_jitter": 0.5}})


def test_a_physics_override_with_a_box_reaches_the_scene_and_a_bad_one_is_named():
    # physics.sps_region refers to the scene schema's shared box definition: the config's
    # physics check must resolve it
    from sphflume.scene.breakwater import breakwater_from_config
    from sphflume.study import ConfigError, validate_config

    case = [{"id": "d0.326_H0.08", "d": 0.326, "H": 0.08}]
    config = validate_config({"cases": case, "physics": {"sps_region": {"x_min": 3.4}}})
    scene = breakwater_from_config(config, 0.326, 0.08, dx=0.04, warn=False)
    assert scene.physics.sps_region.x_min == 3.4 and scene.physics.sps_region.x_max is None
    with pytest.raises(ConfigError, match=r"physics.sps_region: unknown field 'x_mn'"):
        validate_config({"cases": case, "physics": {"sps_region": {"x_mn": 3.4}}})


def test_schema_descriptions_are_text():
    # a flow mapping {description: spacing, m} parses as a description "spacing" plus a key
    # "m": every description must survive YAML whole, and no key may be left without a value
    from sphflume.scene.loader import scene_schema
    from sphflume.study import config_schema

    def keys_without_value(node, path=""):
        if isinstance(node, dict):
            for key, value in node.items():
                if value is None and key != "default":
                    yield f"{path}/{key}"
                yield from keys_without_value(value, f"{path}/{key}")
        elif isinstance(node, list):
            for i, value in enumerate(node):
                yield from keys_without_value(value, f"{path}/{i}")

    for schema in (scene_schema(), config_schema()):
        assert list(keys_without_value(schema)) == []
