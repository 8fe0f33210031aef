"""Fuzzing the scene loader and the study-config check with documents derived from the schemas.

Invalid mutations of valid documents (tests/schema_mutations.py) must be rejected with a
SceneError / ConfigError whose message starts with the mutated field's path and says what is
allowed; random numbers anywhere must give a scene or such an error, never another exception;
mutations that keep a document valid must load and round-trip.
"""
import copy
import math
import os
import re

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from schema_mutations import check_message, invalid_mutation, locations, mutation_kinds, set_at
from sphflume.scene import SceneError, scene_from_dict, scene_schema, scene_to_dict
from sphflume.scene.breakwater import composite_breakwater, flat_flume
from sphflume.study import ConfigError, config_schema, validate_config

# a fixed, fast sequence in the suite; SPHFLUME_FUZZ_EXAMPLES=5000 for a longer random hunt
_LONG = os.environ.get("SPHFLUME_FUZZ_EXAMPLES")
FUZZ = settings(max_examples=int(_LONG or 150), deadline=None, derandomize=not _LONG,
                database=None, suppress_health_check=[HealthCheck.too_slow])

pytestmark = pytest.mark.filterwarnings("error::RuntimeWarning")  # no overflow, no 0/0

TOP_LEVEL = set(scene_schema()["properties"]) | {"(top level)"}


def _tank():
    return {
        "numerics": {"dx": 0.05},
        "walls": [{"name": "tank", "vertices": [[0, 0.75], [0, 0], [1, 0], [1, 0.75]],
                   "fluid_side": "left"}],
        "fluid": [{"type": "fill", "level": 0.5}],
        "run": {"end_time": 1.0},
    }


def _flume():
    """A resolved flat flume with every optional block used: panel, probes, windows, Shepard,
    blocks."""
    doc = scene_to_dict(flat_flume(0.3, 0.1, 1.3, 0.025, length=2.0, warn=False))
    doc["force_panels"] = [{"name": "end", "start": [2.0, 0.0], "end": [2.0, 0.4],
                            "spacing": 0.01, "offset": 0.025}]
    doc["probes"] = [{"name": "bed", "x": 1.0, "z": 0.03}]
    doc["shepard_region"] = {"x_min": 1.5, "x_max": None, "z_min": None, "z_max": None}
    doc["run"].update(snapshot_times=[0.5, 1.0],
                      snapshot_windows=[{"start": 1.0, "end": 2.0, "interval": 0.5}],
                      checkpoint_interval=1.0, end_time=2.0)
    doc["fluid"].append({"type": "rectangle", "name": "box", "x_min": 1.0, "x_max": 1.5,
                         "z_min": 0.3, "z_max": 0.35})
    doc["blocks"] = [{"name": "on_bed", "center": [1.3, 0.03], "width": 0.1, "height": 0.06},
                     {"name": "tilted", "center": [1.7, 0.15], "width": 0.1, "height": 0.05,
                      "angle": 20.0, "dry_faces": ["top"], "spacing": 0.02, "offset": 0.025}]
    doc["refinement"] = {"split_time": 1.5, "daughters": 4}
    return doc


def _docs_example(root):
    text = (root / "docs" / "scene.md").read_text()
    return yaml.safe_load(text.split("## Example")[1].split("```yaml\n")[1].split("```")[0])


@pytest.fixture(scope="module")
def scene_docs(root):
    docs = {"tank": _tank(), "flume": _flume(), "beach": _docs_example(root),
            "breakwater": scene_to_dict(composite_breakwater(0.326, 0.12, 1.3, 0.04, end_time=3.0,
                                                             warn=False))}
    for name, doc in docs.items():
        scene_from_dict(copy.deepcopy(doc), warn=False)  # every base document is valid
    return docs


def _messages(data):
    with pytest.raises(SceneError) as info:
        scene_from_dict(data, warn=False)
    assert info.value.messages, "a SceneError lists its problems"
    return info.value.messages


def _names_a_field(message: str) -> bool:
    head = re.match(r"[^.\[:( ]+|\(top level\)", message)
    return bool(head) and head.group(0) in TOP_LEVEL and ": " in message


# --- invalid mutations from the schema --------------------------------------------------------
@FUZZ
@given(data=st.data(), name=st.sampled_from(["tank", "flume", "beach", "breakwater"]))
def test_scene_schema_violations_name_the_field(scene_docs, data, name):
    mutation = data.draw(invalid_mutation(scene_docs[name], scene_schema()))
    check_message(mutation, _messages(mutation.doc))


def test_every_kind_of_mutation_is_generated(scene_docs):
    """The generator can reach every kind of violation and every top-level block."""
    locs = list(locations(scene_docs["flume"], scene_schema()))
    kinds = set().union(*(mutation_kinds(loc) for loc in locs))
    assert kinds == {"wrong_type", "non_finite", "out_of_range", "unknown_key",
                     "missing_required", "bad_enum", "too_few_items", "too_many_items"}
    paths = {str(loc.path[0]) for loc in locs if loc.path}
    assert paths >= {"numerics", "physics", "domain", "walls", "fluid", "paddle", "gauges",
                     "probes", "force_panels", "blocks", "shepard_region", "run"}


# --- random numbers anywhere: a scene or a SceneError, never another exception --------------
NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(-10.0, 10.0),
    st.sampled_from([0.0, -0.0, 1e-300, 1e-12, 1e12, 1e300, -1e300, 5e-324, 1.7e308]),
    st.integers(-10**6, 10**6),
    st.just(10**400),
)


@FUZZ
@given(data=st.data(), name=st.sampled_from(["tank", "flume", "beach", "breakwater"]))
def test_random_numbers_give_a_scene_or_a_scene_error(scene_docs, data, name):
    doc = scene_docs[name]
    numeric = [loc.path for loc in locations(doc, scene_schema())
               if isinstance(loc.value, (int, float)) and not isinstance(loc.value, bool)]
    paths = data.draw(st.lists(st.sampled_from(numeric), min_size=1, max_size=3, unique=True))
    for path in paths:
        doc = set_at(doc, path, data.draw(NUMBERS))
    try:
        scene = scene_from_dict(doc, warn=False)
    except SceneError as exc:
        assert exc.messages
        for message in exc.messages:
            assert _names_a_field(message), message
        return
    # a scene that loads is usable: finite particles inside the domain, finite constants
    p = scene.fluid_particles()
    assert p.x.size > 0
    assert np.all(np.isfinite(p.x) & np.isfinite(p.z) & np.isfinite(p.density))
    assert np.all(scene.domain.contains(p.x, p.z))
    assert math.isfinite(scene.numerics.sound_speed) and scene.numerics.sound_speed > 0
    if scene.paddle is not None:
        assert math.isfinite(scene.make_paddle().stroke)


# --- mutations that keep a document valid ---------------------------------------------------
def schema_enum(section: str, field: str) -> list:
    """The values the scene schema allows for section.field (so a new one is fuzzed too)."""
    return scene_schema()["properties"][section]["properties"][field]["enum"]


FREE_VALUES = {  # fields whose every schema-valid value is also consistent with the rest
    ("physics", "sps"): st.booleans(),
    ("physics", "shepard_every"): st.integers(0, 1000),
    ("physics", "xsph_epsilon"): st.floats(0, 1),
    ("physics", "viscosity"): st.floats(0, 1e-2),
    ("physics", "artificial_alpha"): st.floats(0, 1),
    ("physics", "density_diffusion"): st.floats(0, 1),
    ("physics", "particle_shifting"): st.floats(0, 1),
    ("physics", "kernel_correction"): st.booleans(),
    ("physics", "density_diffusion_form"): st.sampled_from(
        schema_enum("physics", "density_diffusion_form")),
    ("physics", "wall_model"): st.sampled_from(schema_enum("physics", "wall_model")),
    ("physics", "settle_time"): st.floats(0, 5),
    ("numerics", "cfl"): st.floats(1e-3, 1),
    ("numerics", "integrator"): st.sampled_from(schema_enum("numerics", "integrator")),
    ("numerics", "verlet_euler_every"): st.integers(1, 1000),
    ("numerics", "pair_precision"): st.sampled_from(schema_enum("numerics", "pair_precision")),
    ("numerics", "sound_speed_coef"): st.floats(1, 100),
    ("numerics", "rest_density"): st.floats(1, 1e4),
    ("run", "force_rate"): st.floats(1000, 1e5),
    ("run", "gauge_rate"): st.floats(50, 1e4),
    ("run", "probe_rate"): st.one_of(st.none(), st.floats(1, 1e5)),
    ("run", "checkpoint_interval"): st.one_of(st.none(), st.floats(1e-3, 100)),
    ("name",): st.text(max_size=20),
    ("description",): st.text(max_size=40),
}
NOT_DROPPABLE = {"fluid_side"}  # a wall needs fluid_side or fluid_point (a loader check)


@st.composite
def valid_mutation(draw, doc):
    """Drop optional keys, null nullable fields, change free fields, write floats as ints."""
    schema = scene_schema()
    doc = copy.deepcopy(doc)
    for _ in range(draw(st.integers(1, 4))):
        locs = list(locations(doc, schema))
        kind = draw(st.sampled_from(["drop", "null", "free", "int"]))
        if kind == "drop":
            options = [(loc.path, key) for loc in locs if isinstance(loc.value, dict)
                       for key in loc.value
                       if key in loc.schema.get("properties", {})
                       and key not in loc.schema.get("required", ()) and key not in NOT_DROPPABLE]
            if options:
                path, key = draw(st.sampled_from(options))
                target = doc
                for part in path:
                    target = target[part]
                del target[key]
        elif kind == "null":
            options = [loc.path for loc in locs if loc.path and loc.value is not None
                       and "null" in (loc.schema.get("type") or ())]
            if options:
                doc = set_at(doc, draw(st.sampled_from(options)), None)
        elif kind == "free":
            path = draw(st.sampled_from(sorted(FREE_VALUES)))
            if len(path) == 2:
                doc.setdefault(path[0], {})  # physics may be absent
            doc = set_at(doc, path, draw(FREE_VALUES[path]))
        else:
            options = [loc.path for loc in locs if isinstance(loc.value, float)
                       and loc.value.is_integer() and abs(loc.value) < 1e6]
            if options:
                path = draw(st.sampled_from(options))
                target = doc
                for part in path[:-1]:
                    target = target[part]
                target[path[-1]] = int(target[path[-1]])
    return doc


@FUZZ
@given(data=st.data(), name=st.sampled_from(["tank", "flume", "beach", "breakwater"]))
def test_valid_mutations_load_and_round_trip(scene_docs, data, name):
    doc = data.draw(valid_mutation(scene_docs[name]))
    scene = scene_from_dict(doc, warn=False)
    again = scene_from_dict(scene_to_dict(scene), warn=False)
    assert again == scene
    assert scene.fluid_particles().x.size > 0


# --- study config --------------------------------------------------------------------------
@pytest.fixture(scope="module")
def config_docs(root):
    full = yaml.safe_load((root / "config" / "config.yaml").read_text())
    full["grid"] = {"enabled": True, "d": [0.25, 0.3], "H": [0.1]}
    tiny = yaml.safe_load((root / "tests" / "data" / "tiny_config.yaml").read_text())
    docs = {"full": full, "tiny": tiny}
    for doc in docs.values():
        validate_config(copy.deepcopy(doc))
    return docs


def _config_messages(data):
    with pytest.raises(ConfigError) as info:
        validate_config(data)
    assert info.value.messages
    return info.value.messages


@FUZZ
@given(data=st.data(), name=st.sampled_from(["full", "tiny"]))
def test_config_schema_violations_name_the_field(config_docs, data, name):
    mutation = data.draw(invalid_mutation(config_docs[name], config_schema()))
    check_message(mutation, _config_messages(mutation.doc))


@FUZZ
@given(data=st.data(), name=st.sampled_from(["full", "tiny"]))
def test_config_random_numbers_give_a_config_or_a_config_error(config_docs, data, name):
    doc = config_docs[name]
    numeric = [loc.path for loc in locations(doc, config_schema())
               if isinstance(loc.value, (int, float)) and not isinstance(loc.value, bool)]
    path = data.draw(st.sampled_from(numeric))
    doc = set_at(doc, path, data.draw(NUMBERS))
    top = set(config_schema()["properties"]) | {"(top level)"}
    try:
        config = validate_config(doc)
    except ConfigError as exc:
        for message in exc.messages:
            head = re.match(r"[^.\[:( ]+|\(top level\)", message)
            assert head and head.group(0) in top and ": " in message, message
        return
    from sphflume.study import cases_from_config

    assert cases_from_config(config)
    assert config["analysis"]["window"][1] <= config["resolution"]["end_time"]


# --- YAML text ---------------------------------------------------------------------------
TANK_YAML = """numerics: {dx: 0.05}
walls: [{vertices: [[0, 0.75], [0, 0], [1, 0], [1, 0.75]], fluid_side: left}]
fluid: [{type: fill, level: 0.5}]
run: {end_time: 1.0}
"""

YAML_ODDITIES = {  # text -> what the single message must contain
    "": "(top level): expected a mapping of scene fields, got None",
    "- 1\n- 2\n": "(top level): expected a mapping of scene fields, got [1, 2]",
    TANK_YAML + "1: 2\n": "(top level): unknown field 1 (allowed: ",
    TANK_YAML + "null: 2\nyes: 3\n": "(top level): unknown field None, 'yes'",
    TANK_YAML + "run: {end_time: 2.0}\n": "found the key 'run' twice",
    TANK_YAML.replace("end_time: 1.0", "end_time: 1:30"): "run.end_time: '1:30' has the wrong "
                                                          "type (allowed: a number)",
    TANK_YAML.replace("end_time: 1.0", "end_time: 2024-01-01"): "run.end_time: '2024-01-01'",
    TANK_YAML.replace("end_time: 1.0", "end_time: 1_000"): "run.end_time: '1_000'",
    TANK_YAML.replace("fluid_side: left", "fluid_side: yes"): "walls[0].fluid_side: 'yes' is "
                                                              "not allowed",
    TANK_YAML.replace("dx: 0.05", "dx: .nan"): "numerics.dx: nan is not a finite number",
    TANK_YAML.replace("dx: 0.05", "dx: 1e400"): "numerics.dx: inf is not a finite number",
    TANK_YAML.replace("dx: 0.05", "dx: 1e13"): "numerics.dx: 10000000000000.0 is too large",
    TANK_YAML.replace("end_time: 1.0", "end_time: " + "9" * 5000): "YAML: cannot read a value",
    TANK_YAML + "name: !!python/object:os.system ls\n": "YAML syntax error: could not "
                                                        "determine a constructor",
    TANK_YAML + "name: !!binary aGVsbG8=\n": "name: b'hello' has the wrong type",
    "numerics:\n\t dx: 1\n": "YAML syntax error",
}


@pytest.mark.parametrize("text", list(YAML_ODDITIES), ids=range(len(YAML_ODDITIES)))
def test_yaml_oddities_are_scene_errors(tmp_path, text):
    from sphflume.scene import load_scene

    path = tmp_path / "s.yaml"
    path.write_text(text)
    with pytest.raises(SceneError) as info:
        load_scene(path, warn=False)
    assert YAML_ODDITIES[text] in info.value.messages[0]
    assert all("\n" not in m for m in info.value.messages)  # one line each


def test_yaml_12_integers_and_a_file_that_is_not_text(tmp_path):
    from sphflume.scene import load_scene

    path = tmp_path / "s.yaml"
    path.write_text(TANK_YAML.replace("end_time: 1.0", "end_time: 017").replace(
        "level: 0.5", "level: 0.5}, {type: fill, level: 0x0, x_max: 0o1"))
    with pytest.raises(SceneError, match="fluid.1. .fluid1.: no lattice node"):
        load_scene(path, warn=False)  # 0x0 = 0 and 0o1 = 1: an empty second region
    path.write_text(TANK_YAML.replace("end_time: 1.0", "end_time: 017"))
    assert load_scene(path, warn=False).run.end_time == 17  # YAML 1.1 would read 15 (octal)
    path.write_bytes(b"\xff\xfe\x00garbage")
    with pytest.raises(SceneError, match="cannot read the scene file"):
        load_scene(path)


@FUZZ
@given(data=st.data())
def test_mangled_yaml_text_gives_a_scene_or_a_scene_error(tmp_path_factory, data):
    from sphflume.scene import load_scene

    text = TANK_YAML
    for _ in range(data.draw(st.integers(1, 4))):
        k = data.draw(st.integers(0, len(text)))
        piece = data.draw(st.sampled_from(["", "-", ":", "[", "]", "{", "}", ",", " ", "\n",
                                           "&a ", "*a", "!!", "<<: ", "'", '"', "#", "0",
                                           ".inf", "e9", "\t", "?"]) | st.text(max_size=3))
        cut = data.draw(st.integers(0, 3))
        text = text[:k] + piece + text[k + cut:]
    path = tmp_path_factory.mktemp("yaml") / "s.yaml"
    path.write_text(text)
    try:
        load_scene(path, warn=False)
    except SceneError as exc:
        assert exc.messages and all("\n" not in m for m in exc.messages)


CONFIG_FREE_VALUES = {  # keys whose every schema-valid value is consistent with the rest
    ("study",): st.text(max_size=20),
    ("waves", "period"): st.floats(0.1, 20),
    ("geometry", "toe_x"): st.floats(0.5, 50),
    ("geometry", "slope"): st.floats(0.1, 10),
    ("geometry", "berm_width"): st.floats(0, 5),
    ("resolution", "profile"): st.text(max_size=10),
    ("resolution", "dx"): st.floats(1e-3, 0.1),
    ("analysis", "lowpass_hz"): st.floats(0.1, 100),
    ("snapshots", "periods"): st.floats(0.1, 10),
    ("snapshots", "interval"): st.floats(1e-3, 1),
    ("resources", "threads"): st.integers(1, 64),
    ("resources", "mem_mb"): st.integers(100, 10**6),
    ("resources", "runtime_min"): st.integers(1, 10**5),
}
CONFIG_KEEP = {"cases", "analysis", "window", "d", "grid"}  # dropping these changes the checks


@FUZZ
@given(data=st.data(), name=st.sampled_from(["full", "tiny"]))
def test_config_valid_mutations_validate(config_docs, data, name):
    from sphflume.study import cases_from_config

    doc = copy.deepcopy(config_docs[name])
    for _ in range(data.draw(st.integers(1, 4))):
        if data.draw(st.booleans()):
            path = data.draw(st.sampled_from(sorted(CONFIG_FREE_VALUES)))
            if len(path) == 2:
                doc.setdefault(path[0], {})
            doc = set_at(doc, path, data.draw(CONFIG_FREE_VALUES[path]))
        else:
            options = [(loc.path, key) for loc in locations(doc, config_schema())
                       if isinstance(loc.value, dict) for key in loc.value
                       if key in loc.schema.get("properties", {}) and key not in CONFIG_KEEP
                       and key not in loc.schema.get("required", ())]
            if options:
                path, key = data.draw(st.sampled_from(options))
                target = doc
                for part in path:
                    target = target[part]
                del target[key]
    config = validate_config(doc)
    assert cases_from_config(config) and config["resolution"]["dx"] > 0
