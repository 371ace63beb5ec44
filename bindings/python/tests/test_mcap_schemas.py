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
