#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets into tests/fuzz/corpus/<target>/.

Seeds come from the real NimbRo captures (tests/data/nimbro), from packets made exactly as
our encoders make them (the pose packet with the fuzzers' fixed key, HMAC-SHA256 truncated
to 16 bytes), and from the shipped config files. Deterministic; standard library only.
Usage: tests/fuzz/make_corpus.py   (rewrites the seed files it owns; keeps other files)
"""
import hashlib
import hmac
import json
import os
import shutil
import struct
import zlib

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
CORPUS = os.path.join(ROOT, "tests", "fuzz", "corpus")
NIMBRO = os.path.join(ROOT, "tests", "data", "nimbro")
KEY = b"twinsight-fuzz-team-key-32-bytes"  # the same key as pose_packet_fuzz.cpp


def write(target, name, data):
    d = os.path.join(CORPUS, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def capture(name):
    out = []
    with open(os.path.join(NIMBRO, name + ".jsonl")) as f:
        for line in f:
            o = json.loads(line)
            out.append((o["t_recv"], bytes.fromhex(o["hex"])))
    return out


def published(name):
    with open(os.path.join(NIMBRO, name + ".published.jsonl")) as f:
        return [bytes.fromhex(json.loads(line)["serialized_hex"]) for line in f]


def records(datagrams, dt_codes=None):
    """nimbro_fuzz input: [dt u8][len u16 LE][bytes] per datagram (dt in 10 ms units)."""
    out = b""
    for i, d in enumerate(datagrams):
        dt = 3 if dt_codes is None else dt_codes[i]
        out += struct.pack("<BH", dt, len(d)) + d
    return out


def nimbro():
    plain = [d for _, d in capture("robot_heading_plain")]
    bz2 = [d for _, d in capture("robot_heading_bz2")]
    large = [d for _, d in capture("large_fragmented")]
    large_bz2 = [d for _, d in capture("large_fragmented_bz2")]
    write("nimbro_fuzz", "datagram_heading_plain", plain[0])
    write("nimbro_fuzz", "datagram_heading_bz2", bz2[0])
    write("nimbro_fuzz", "datagram_data_fragment", large[1])
    write("nimbro_fuzz", "seq_heading_plain_3", records(plain[:3]))
    write("nimbro_fuzz", "seq_heading_bz2_3", records(bz2[:3]))
    write("nimbro_fuzz", "seq_large_4_fragments", records(large[:4]))
    write("nimbro_fuzz", "seq_large_bz2_5_fragments", records(large_bz2[:5]))
    # Reordered, duplicated and late fragments; a repeated counter; a long silence.
    write("nimbro_fuzz", "seq_large_reordered_dup",
          records([large[3], large[1], large[1], large[0], large[2], large[2]]))
    write("nimbro_fuzz", "seq_heading_repeat_gap",
          records([bz2[0], bz2[0], bz2[1], plain[0]], [0, 1, 250, 250]))


def robot_heading():
    msgs = published("robot_heading_plain")
    for i in (0, 1, 29, 75, 149):
        write("robot_heading_fuzz", "msg_%03d" % i, msgs[i])
    bad = bytearray(msgs[1])
    bad[4:8] = struct.pack("<I", 1_000_000_000)  # stamp_nsec out of range
    write("robot_heading_fuzz", "bad_stamp", bytes(bad))
    write("robot_heading_fuzz", "short", msgs[2][:47])


def pose_packet(robots, team=1, observer=2, seq=7, stamp=123_456_789, flags=0, obs=(0, 0, 0),
                v2=None):
    """Bytes exactly as pose::encode() writes them (docs/pose_packet.md); v2 = (frame,
    inputs, cov_xx, cov_xy, cov_yy, cov_theta) for wire version 2, None for version 1."""
    b = b"TWSP" + struct.pack("<BBHHHIQq3f", 1 if v2 is None else 2, len(robots), team,
                              observer, 0, flags, seq, stamp, *obs)
    if v2 is not None:
        b += struct.pack("<BBH4f", v2[0], 0, v2[1], *v2[2:])
    for r in robots:
        b += struct.pack("<BBH11fI", r["id"], 0, r["state"], *r["f"], r["age"])
    return b + hmac.new(KEY, b, hashlib.sha256).digest()[:16]


def pose():
    def robot(i):
        return {"id": i if i < 6 else 0xFF, "state": (1 << 0) | (1 << 2) | (1 << 5) | (1 << 6),
                "f": [1.5 + i, -0.25 * i, 3.0, 1.0, 0.5 * i, 0.1, -0.1, 0.04, 0.0, 0.04, 0.9],
                "age": 33 * i}
    write("pose_packet_fuzz", "packet_0_robots", pose_packet([]))
    write("pose_packet_fuzz", "packet_1_robot", pose_packet([robot(1)], flags=3,
                                                           obs=(-2.0, 1.0, 0.5)))
    write("pose_packet_fuzz", "packet_3_robots", pose_packet([robot(i) for i in range(3)],
                                                             seq=2**40))
    write("pose_packet_fuzz", "packet_16_robots", pose_packet([robot(i) for i in range(16)],
                                                              team=0xFFFF, seq=2**64 - 1))
    write("pose_packet_fuzz", "key_hex", b"00112233445566778899aabbccddeeff\n")
    write("pose_packet_fuzz", "packet_v2_1_robot",
          pose_packet([robot(1)], flags=3, obs=(-2.0, 1.0, 0.5),
                      v2=(1, 0xDF, 0.04, 0.0, 0.09, 0.01)))
    write("pose_packet_fuzz", "packet_v2_static_camera",
          pose_packet([robot(i) for i in range(3)], v2=(0, 0x100 | 0x19, 0, 0, 0, 0)))


def joint_state():
    """The real sender's JointState payloads (2 and 20 joints) and broken variants."""
    for name, idx in (("joint_state_plain", (0, 75)), ("joint_state_full", (0,))):
        msgs = published(name)
        for i in idx:
            write("joint_state_fuzz", "%s_%d" % (name, i), msgs[i])
    msgs = published("joint_state_plain")
    write("joint_state_fuzz", "truncated", msgs[0][:-3])
    write("joint_state_fuzz", "trailing", msgs[0] + b"\0")


def twos(flags, *values):
    """An observer-state datagram exactly as encode_observer_datagram() writes it."""
    n = 32 + (8 if flags & 1 else 0) + (12 if flags & 2 else 0) + (24 if flags & 4 else 0)
    body = struct.pack("<4sBBHIQ", b"TWOS", 1, flags, n, 1, 10**9)
    body += struct.pack("<%df" % len(values), *values)
    return body + struct.pack("<I", zlib.crc32(body))


def observer_datagram():
    write("observer_datagram_fuzz", "head", twos(0, 0.5, 0.25))
    write("observer_datagram_fuzz", "trunk", twos(1, 0.5, 0.25, 0.1, -0.05))
    write("observer_datagram_fuzz", "field", twos(2, 0.5, 0.25, 1.5, -2.0, 0.75))
    write("observer_datagram_fuzz", "all", twos(7, 0.5, 0.25, 0.1, -0.05, 1.5, -2.0, 0.75,
                                                0.04, 0.0, 0.0, 0.09, 0.0, 0.01))


def configs():
    for rel in ("twinsight.yaml", "examples/gstreamer-test.yaml", "examples/image-folder.yaml",
                "examples/v4l2-camera.yaml", "examples/video-file.yaml"):
        shutil.copyfile(os.path.join(ROOT, "config", rel),
                        os.path.join(CORPUS, "config_fuzz", rel.replace("/", "_")))
    write("config_fuzz", "small_sections.yaml",
          b"logging:\n  level: debug\npipeline:\n  consume: oldest\n"
          b"tracker: {}\nidentifier:\n  robot_ids: [1, 2, 3]\n")
    write("config_fuzz", "empty.yaml", b"")


def main():
    for t in ("nimbro_fuzz", "robot_heading_fuzz", "pose_packet_fuzz", "config_fuzz",
              "joint_state_fuzz", "observer_datagram_fuzz"):
        os.makedirs(os.path.join(CORPUS, t), exist_ok=True)
    nimbro()
    robot_heading()
    pose()
    joint_state()
    observer_datagram()
    configs()


if __name__ == "__main__":
    main()
