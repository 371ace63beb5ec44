"""The CLI's Foxglove logs, read with tools that share no code with trowel: every `trowel.*`
message validates against its channel's JSON Schema (the official `mcap` reader, `jsonschema`),
every `foxglove.*` message decodes as the official Foxglove protobuf message
(`foxglove-schemas-protobuf`, `mcap-protobuf-support`), and the file says which build wrote it.
The live view (`--live`) is read with a WebSocket client speaking the Foxglove protocol."""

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
        builds = [m.metadata for m in r.iter_metadata() if m.name == "trowel"]
        assert len(builds) == 1 and re.fullmatch(
            r"trowel \d+\.\d+\.\d+ \(([0-9a-f]{12}|unknown)\)", builds[0]["library"]), builds
        validators = {}
        for schema, channel, message in r.iter_messages():
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
            if schema.name.startswith("foxglove."):
                assert schema.encoding == "protobuf" and channel.message_encoding == "protobuf"
                continue
            assert schema.encoding == "jsonschema" and channel.message_encoding == "json"
            if channel.topic not in validators:
                doc = json.loads(schema.data)
                jsonschema.Draft202012Validator.check_schema(doc)
                assert doc.get("title") == schema.name
                validators[channel.topic] = jsonschema.Draft202012Validator(doc)
            errors = list(validators[channel.topic].iter_errors(json.loads(message.data)))
            assert not errors, f"{channel.topic}: {errors[0].message}"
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


def _official_classes():
    """The official protobuf classes of the foxglove.* messages the logs carry."""
    pb = pytest.importorskip("foxglove_schemas_protobuf")
    from foxglove_schemas_protobuf.FrameTransforms_pb2 import FrameTransforms
    from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate

    assert pb is not None
    return {"foxglove.SceneUpdate": SceneUpdate, "foxglove.FrameTransforms": FrameTransforms}


def _check_official(schema_name, schema_data, data, classes):
    """Decodes `data` as the official message, checks the channel's schema declares that same
    message (field for field), and that nothing in `data` is unknown to the official definition."""
    from google.protobuf import descriptor_pb2

    cls = classes[schema_name]
    fds = descriptor_pb2.FileDescriptorSet.FromString(schema_data)
    short = schema_name.split(".", 1)[1]
    declared = [m for f in fds.file if f.package == "foxglove" for m in f.message_type if m.name == short]
    assert len(declared) == 1, schema_name
    official = descriptor_pb2.DescriptorProto()
    cls.DESCRIPTOR.CopyToProto(official)
    fields = lambda d: sorted((f.name, f.number, f.type, f.label, f.type_name.lstrip(".")) for f in d.field)
    assert fields(declared[0]) == fields(official), schema_name
    message = cls.FromString(data)
    known = cls()
    known.CopyFrom(message)
    known.DiscardUnknownFields()
    assert known.SerializeToString() == data, f"{schema_name}: fields the official message does not define"
    return message


def test_foxglove_messages_are_the_official_protobuf_messages(trowel_cli, tmp_path):
    # Not checked against our own types but against Foxglove's published definitions: every /scene
    # and /tf message of a press, a campaign and a wall log.
    classes = _official_classes()
    decoder = pytest.importorskip("mcap_protobuf.decoder")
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
        cubes = 0
        with open(path, "rb") as fh:
            r = reader.make_reader(fh, decoder_factories=[decoder.DecoderFactory()])
            foxglove = [c.topic for c in r.get_summary().channels.values() if c.message_encoding == "protobuf"]
            assert sorted(foxglove) == ["/scene", "/tf"], foxglove
            for schema, channel, message, decoded in r.iter_decoded_messages(topics=foxglove):
                official = _check_official(schema.name, schema.data, message.data, classes)
                # The standard MCAP protobuf decoder reads the same message.
                assert decoded.SerializeToString() == official.SerializeToString()
                checked[schema.name] = checked.get(schema.name, 0) + 1
                if schema.name == "foxglove.SceneUpdate":
                    cubes += sum(len(e.cubes) for e in official.entities)
                    assert all(e.frame_id == "world" and len(e.cubes) == 1 for e in official.entities)
                else:
                    assert all(t.child_frame_id for t in official.transforms)
        assert checked.get("foxglove.SceneUpdate", 0) > 0 and cubes > 0, (name, checked)
        assert checked.get("foxglove.FrameTransforms", 0) > 0, (name, checked)


def test_the_official_check_rejects_a_message_of_another_type(trowel_cli, tmp_path):
    # The check can fail: a FrameTransforms payload is not a SceneUpdate's, and a schema that
    # declares other fields does not pass as the official one.
    classes = _official_classes()
    path = tmp_path / "p.mcap"
    subprocess.run([trowel_cli, "press", "--mcap", str(path)], check=True, capture_output=True)
    with open(path, "rb") as fh:
        messages = {s.name: (s.data, m.data) for s, c, m in reader.make_reader(fh).iter_messages()
                    if s.name.startswith("foxglove.")}
    tf_schema, tf_data = messages["foxglove.FrameTransforms"]
    scene_schema, _ = messages["foxglove.SceneUpdate"]
    with pytest.raises(AssertionError):
        _check_official("foxglove.SceneUpdate", tf_schema, tf_data, classes)
    with pytest.raises(Exception):
        _check_official("foxglove.SceneUpdate", scene_schema, tf_data, classes)


def _live_messages(trowel_cli, args, tmp_path):
    """Runs `trowel ARGS --live 127.0.0.1:0 --mcap FILE`, subscribes to every advertised channel
    as the Foxglove app does, and returns the channels and every message received."""
    import struct

    ws_client = pytest.importorskip("websockets.sync.client")
    log = tmp_path / "live.mcap"
    proc = subprocess.Popen([trowel_cli, *args, "--live", "127.0.0.1:0", "--live-speed", "4", "--mcap", str(log)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        line = proc.stderr.readline()
        url = re.search(r"ws://[0-9.]+:\d+", line)
        assert url, line
        channels, received = {}, []
        with ws_client.connect(url.group(0), subprotocols=["foxglove.sdk.v1"], open_timeout=10) as ws:
            while not channels:
                m = ws.recv(timeout=10)
                if isinstance(m, str) and json.loads(m)["op"] == "advertise":
                    channels = {c["id"]: c for c in json.loads(m)["channels"]}
            ws.send(json.dumps({"op": "subscribe",
                                "subscriptions": [{"id": i, "channelId": i} for i in channels]}))
            try:
                while True:
                    m = ws.recv(timeout=30)
                    if isinstance(m, bytes) and m[0] == 1:
                        sub, log_time = struct.unpack_from("<IQ", m, 1)
                        received.append((channels[sub], log_time, m[13:]))
            except Exception as e:  # the server closes the connection when the run ends
                assert type(e).__name__.startswith("ConnectionClosed"), e
        assert proc.wait(timeout=60) == 0, proc.stderr.read()
    finally:
        proc.kill()
    return channels, received, log


def test_the_live_view_streams_what_the_log_holds(trowel_cli, tmp_path):
    import base64

    classes = _official_classes()
    channels, received, log = _live_messages(trowel_cli, ["press"], tmp_path)
    topics = {c["topic"]: c for c in channels.values()}
    assert {"/press/force", "/press/state", "/joint_states", "/tf", "/scene", "/events", "/summary"} <= topics.keys()
    counts = {}
    for channel, _, data in received:
        counts[channel["topic"]] = counts.get(channel["topic"], 0) + 1
        if channel["schemaName"].startswith("foxglove."):
            assert channel["encoding"] == "protobuf" and channel["schemaEncoding"] == "protobuf"
            _check_official(channel["schemaName"], base64.b64decode(channel["schema"]), data, classes)
        else:
            v = jsonschema.Draft202012Validator(json.loads(channel["schema"]))
            errors = list(v.iter_errors(json.loads(data)))
            assert not errors, f"{channel['topic']}: {errors[0].message}"
    # A viewer that subscribes when the run waits for it sees every message the file holds.
    assert counts == validate_log(log)
    summary = [json.loads(d) for c, _, d in received if c["topic"] == "/summary"]
    assert len(summary) == 1 and summary[0]["method"] == "feedback"
    times = [t for _, t, _ in received]
    assert times == sorted(times)


def test_live_refuses_a_bad_address(trowel_cli):
    r = subprocess.run([trowel_cli, "press", "--live", "127.0.0.1:notaport"], capture_output=True, text=True)
    assert r.returncode != 0 and "--live HOST:PORT" in r.stderr and "port" in r.stderr


def test_the_foxglove_layout_names_only_fields_the_logs_carry(trowel_cli, tmp_path):
    # layouts/foxglove/press.json: every topic it plots or shows is in a press log, and every
    # message path's field is a property of that topic's JSON Schema.
    import pathlib

    layout = json.loads((pathlib.Path(__file__).parents[3] / "layouts" / "foxglove" / "press.json").read_text())
    path = tmp_path / "p.mcap"
    subprocess.run([trowel_cli, "press", "--mcap", str(path)], check=True, capture_output=True)
    with open(path, "rb") as fh:
        summary = reader.make_reader(fh).get_summary()
    schemas = {c.topic: summary.schemas[c.schema_id] for c in summary.channels.values()}
    used = []
    for panel in layout["configById"].values():
        used += [p["value"] for p in panel.get("paths", [])]
        used += [panel["topicPath"]] if "topicPath" in panel else []
        used += [t + ".*" for t in panel.get("topics", {})]
    assert len(used) >= 10
    for value in used:
        topic, _, field = value.partition(".")
        assert topic in schemas, value
        if field not in ("", "*"):
            properties = json.loads(schemas[topic].data)["properties"]
            assert field in properties, value
