"""The MCAP recording read back with the reference Python reader (``mcap``) and the
protobuf decoder of ``mcap-protobuf-support``: the file produced by the ``record_demo``
example (a synthetic right-arm raise) must validate (CRCs), decode on every channel, and
show the right hand moving."""

from __future__ import annotations

import json
import subprocess
from collections import defaultdict
from pathlib import Path

import pytest
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory

from conftest import rust_command, wsm_command

ROOT = Path(__file__).resolve().parents[2]
DURATION_S, RATE_HZ = 2.0, 50.0
N = int(round(DURATION_S * RATE_HZ))

CHANNELS = {
    # topic: (message encoding, schema name, schema encoding)
    "/tf": ("protobuf", "foxglove.FrameTransforms", "protobuf"),
    "/scene": ("protobuf", "foxglove.SceneUpdate", "protobuf"),
    "/joint_states": ("protobuf", "foxglove.JointStates", "protobuf"),
    "/analysis": ("json", "wsm.Analysis", "jsonschema"),
}


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    """Decoded messages of the demo recording: topic -> [(log_time, message)], plus the
    channel descriptions and the summary."""
    out = tmp_path_factory.mktemp("mcap") / "demo.mcap"
    cmd = [*rust_command("WSM_RECORD_DEMO", ["--example", "record_demo"]), str(out),
           str(DURATION_S), str(RATE_HZ)]
    subprocess.run(cmd, cwd=ROOT, check=True, timeout=3600)
    return decode(out)


def decode(path):
    """Every message of the MCAP file `path`, decoded (CRCs validated): `messages` (topic ->
    [(log_time, message)]), `channels` (topic -> encodings and schema) and `summary`."""
    protobuf = DecoderFactory()
    messages = defaultdict(list)
    channels = {}
    with open(path, "rb") as f:
        reader = make_reader(f, validate_crcs=True)
        summary = reader.get_summary()
        for schema, channel, message in reader.iter_messages(log_time_order=False):
            channels[channel.topic] = (channel.message_encoding, schema.name, schema.encoding)
            if channel.message_encoding == "json":
                decoded = json.loads(message.data)
            else:
                decoded = protobuf.decoder_for(channel.message_encoding, schema)(message.data)
            messages[channel.topic].append((message.log_time, decoded))
    return {"messages": messages, "channels": channels, "summary": summary}


def test_channels_and_schemas(recording):
    assert recording["channels"] == CHANNELS


def test_one_message_per_sample_at_increasing_times(recording):
    msgs = recording["messages"]
    for topic in ("/tf", "/joint_states", "/analysis"):
        times = [t for t, _ in msgs[topic]]
        assert len(times) == N, topic
        assert all(b > a for a, b in zip(times, times[1:])), topic
        assert times[0] == 0 and abs(times[-1] - (N - 1) / RATE_HZ * 1e9) < 1.0, topic
    assert [t for t, _ in msgs["/scene"]] == [0]
    stats = recording["summary"].statistics
    assert stats.message_count == 3 * N + 1
    counts = {recording["summary"].channels[c].topic: n
              for c, n in stats.channel_message_counts.items()}
    assert counts == {"/tf": N, "/scene": 1, "/joint_states": N, "/analysis": N}


def _translation(tf_msg, frame):
    (t,) = [t for t in tf_msg.transforms if t.child_frame_id == frame]
    return (t.translation.x, t.translation.y, t.translation.z)


def test_the_right_hand_moves_and_the_feet_do_not(recording):
    tfs = [m for _, m in recording["messages"]["/tf"]]
    assert all(t.parent_frame_id == "world" for t in tfs[0].transforms)
    frames = {t.child_frame_id for t in tfs[0].transforms}
    assert {"pelvis", "right_hand", "left_foot", "com", "tool"} <= frames

    def moved(frame):
        a, b = _translation(tfs[0], frame), _translation(tfs[N // 2], frame)
        return sum((x - y) ** 2 for x, y in zip(a, b)) ** 0.5

    assert moved("right_hand") > 0.3
    assert moved("tool") > 0.3
    assert moved("left_foot") < 1e-9


def test_scene_entities_follow_published_frames(recording):
    ((_, scene),) = recording["messages"]["/scene"]
    frames = {t.child_frame_id for t in recording["messages"]["/tf"][0][1].transforms}
    ids = {e.id for e in scene.entities}
    assert {"body/pelvis", "body/right_upper_arm", "world/belt", "world/panel", "tool",
            "com"} <= ids
    for e in scene.entities:
        assert e.frame_locked, e.id
        assert e.frame_id == "world" or e.frame_id in frames, e.id
        assert e.cubes or e.spheres or e.cylinders, e.id
    (arm,) = [e for e in scene.entities if e.id == "body/right_upper_arm"]
    # capsules: a cylinder and two spheres each
    assert arm.cylinders and len(arm.spheres) >= 2 * len(arm.cylinders)


def test_joint_states_and_analysis(recording):
    _, js = recording["messages"]["/joint_states"][N // 2]
    names = [j.name for j in js.joints]
    assert len(names) == 46 and "right_shoulder_flexion" in names
    (sh,) = [j for j in js.joints if j.name == "right_shoulder_flexion"]
    assert sh.position > 1.0 and sh.HasField("effort")
    _, a = recording["messages"]["/analysis"][N // 2]
    assert set(a) == {"t", "back_flexion_deg", "com_margin_m", "tracking_error_m",
                      "belt_force_n", "lumbar",
                      "com", "joint_effort", "joint_effort_mean"}
    assert set(a["lumbar"]) == {"flexion", "lateral_bending", "axial_rotation"}
    assert len(a["joint_effort"]) == 20 and "right_shoulder" in a["joint_effort"]
    assert a["back_flexion_deg"] > 5.0


# --- a recording of a real evaluation (`wsm simulate --record`) ---------------------------

SIMULATED = ("posture_gain=250,hand_gain=6000,torque_weight=1,feet_x_root=0.25,"
             "feet_y_root=0.35,com_x_ref=0.2,torso_posture_weight=1,legs_posture_weight=10")


@pytest.fixture(scope="module")
def simulated(tmp_path_factory):
    """Decoded messages of `wsm simulate scenario_b.toml --record` (the hand-tuned
    behaviour of tests/it/activity.rs, 10 s at 100 Hz)."""
    out = tmp_path_factory.mktemp("mcap") / "simulated.mcap"
    cmd = [*wsm_command(), "simulate", "scenario_b.toml", "--height", "1.75", "--bmi", "24", "--params", SIMULATED,
           "--record", str(out)]
    subprocess.run(cmd, cwd=ROOT, check=True, timeout=3600)
    return decode(out)


def test_simulated_recording_has_every_channel_and_the_tool_reaches_the_holes(simulated):
    assert simulated["channels"] == CHANNELS
    msgs = simulated["messages"]
    n = len(msgs["/tf"])
    assert n == 1000 and len(msgs["/joint_states"]) == n and len(msgs["/analysis"]) == n
    tfs = [m for _, m in msgs["/tf"]]
    tool = [_translation(t, "tool") for t in tfs]
    # On the holder at the start; at the end 25 cm (tool length) before the panel at x = 0.8
    # at most, after moving well over 0.5 m.
    assert abs(tool[0][0] - (-0.15)) < 0.01 and abs(tool[0][1] - (-0.40)) < 0.01
    travelled = sum((a - b) ** 2 for a, b in zip(tool[0], tool[-1])) ** 0.5
    assert travelled > 0.5
    feet = [_translation(t, "left_foot") for t in tfs]
    slide = max(((a[0] - feet[0][0]) ** 2 + (a[1] - feet[0][1]) ** 2) ** 0.5 for a in feet)
    assert slide < 0.005
    _, js = msgs["/joint_states"][n // 2]
    assert len(js.joints) == 46 and all(j.HasField("effort") for j in js.joints)
