"""Every message of the CLI's MCAP logs validates against its channel's JSON Schema, read with the
official `mcap` reader and checked with the `jsonschema` validator (both from PyPI, sharing no
code with trowel), and the file says which build wrote it."""

import json
import re
import subprocess

import pytest

jsonschema = pytest.importorskip("jsonschema")
reader = pytest.importorskip("mcap.reader")


def validate_log(path):
    counts = {}
    with open(path, "rb") as fh:
        r = reader.make_reader(fh)
        header = r.get_header()
        assert re.fullmatch(r"trowel \d+\.\d+\.\d+ \(([0-9a-f]{12}|unknown)\)", header.library), header.library
        validators = {}
        for schema, channel, message in r.iter_messages():
            assert schema.encoding == "jsonschema" and channel.message_encoding == "json"
            if channel.topic not in validators:
                doc = json.loads(schema.data)
                jsonschema.Draft202012Validator.check_schema(doc)
                assert doc.get("title") == schema.name
                validators[channel.topic] = jsonschema.Draft202012Validator(doc)
            errors = list(validators[channel.topic].iter_errors(json.loads(message.data)))
            assert not errors, f"{channel.topic}: {errors[0].message}"
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
    return counts


def test_press_campaign_and_wall_logs_match_their_schemas(trowel_cli, tmp_path):
    press = tmp_path / "press.mcap"
    subprocess.run([trowel_cli, "press", "--mcap", str(press)], check=True, capture_output=True)
    counts = validate_log(press)
    assert {"/press/force", "/press/state", "/joint_states", "/tf", "/scene", "/events", "/summary"} <= counts.keys()
    campaign = tmp_path / "campaign.mcap"
    subprocess.run([trowel_cli, "campaign", "--runs", "2", "--methods", "feedback,constant", "--forces-n", "8", "--mcap", str(campaign)], check=True, capture_output=True)
    assert validate_log(campaign)["/summary"] == 4
    wall = tmp_path / "wall.mcap"
    layout = tmp_path / "two.toml"
    layout.write_text('name = "two"\nbricks = [[400.0, 0.0, 100.0, 0.0], [445.0, 0.0, 100.0, 0.0]]\n')
    subprocess.run([trowel_cli, "wall", "--method", "feedback", "--layout", str(layout), "--mcap", str(wall)], check=True, capture_output=True)
    counts = validate_log(wall)
    assert counts["/summary"] == 2 and counts["/scene"] > 2


def test_a_message_that_breaks_its_schema_is_caught(trowel_cli, tmp_path):
    # The check itself can fail: the force schema rejects a message without `true_n`.
    path = tmp_path / "p.mcap"
    subprocess.run([trowel_cli, "press", "--plant", "axis", "--mcap", str(path)], check=True, capture_output=True)
    with open(path, "rb") as fh:
        for schema, channel, _ in reader.make_reader(fh).iter_messages(topics=["/press/force"]):
            v = jsonschema.Draft202012Validator(json.loads(schema.data))
            assert not v.is_valid({"brick": 0, "measured_n": 1.0, "estimated_n": None, "desired_n": 8.0})
            assert not v.is_valid({"brick": 0, "measured_n": "x", "true_n": 1.0, "estimated_n": None, "desired_n": 8.0})
            break


def _official_validators():
    """The official Foxglove JSON Schemas (`scripts/foxglove-schemas.sh` writes them; the test
    script sets FOXGLOVE_JSONSCHEMA to their folder), by schema name."""
    import os
    import pathlib

    folder = os.environ.get("FOXGLOVE_JSONSCHEMA")
    if not folder:
        pytest.skip("FOXGLOVE_JSONSCHEMA is not set: run scripts/foxglove-schemas.sh DIR and point it there")
    out = {}
    for path in pathlib.Path(folder).glob("*.json"):
        doc = json.loads(path.read_text())
        out[doc["title"]] = jsonschema.Draft202012Validator(doc)
    assert "foxglove.SceneUpdate" in out and "foxglove.FrameTransforms" in out
    return out


def test_foxglove_messages_conform_to_the_official_schemas(trowel_cli, tmp_path):
    # Not our schemas (generated from our own types) but Foxglove's: every /scene and /tf message
    # of a press, a campaign and a wall log.
    official = _official_validators()
    layout = tmp_path / "two.toml"
    layout.write_text('name = "two"\nbricks = [[400.0, 0.0, 100.0, 0.0], [445.0, 0.0, 100.0, 0.0]]\n')
    runs = {
        "press": ["press"],
        "campaign": ["campaign", "--runs", "2", "--methods", "feedback", "--forces-n", "8"],
        "wall": ["wall", "--method", "feedback", "--layout", str(layout)],
    }
    for name, args in runs.items():
        path = tmp_path / f"{name}.mcap"
        subprocess.run([trowel_cli, *args, "--mcap", str(path)], check=True, capture_output=True)
        checked = {}
        with open(path, "rb") as fh:
            for schema, channel, message in reader.make_reader(fh).iter_messages():
                if not schema.name.startswith("foxglove."):
                    continue
                errors = list(official[schema.name].iter_errors(json.loads(message.data)))
                assert not errors, f"{name} {channel.topic}: {errors[0].message}"
                checked[schema.name] = checked.get(schema.name, 0) + 1
        if name != "campaign":
            assert checked.get("foxglove.SceneUpdate", 0) > 0, (name, checked)
        assert checked.get("foxglove.FrameTransforms", 0) > 0 or name == "campaign", (name, checked)


def test_the_official_scene_schema_rejects_an_entity_without_its_primitive_arrays():
    # What the scene sent before it conformed: the check can fail.
    official = _official_validators()
    entity = {"timestamp": {"sec": 0, "nsec": 0}, "frame_id": "world", "id": "brick", "lifetime": {"sec": 0, "nsec": 0},
              "frame_locked": False, "metadata": [], "cubes": []}
    assert not official["foxglove.SceneUpdate"].is_valid({"deletions": [], "entities": [entity]})
    full = dict(entity, arrows=[], spheres=[], cylinders=[], lines=[], triangles=[], texts=[], models=[])
    assert official["foxglove.SceneUpdate"].is_valid({"deletions": [], "entities": [full]})
