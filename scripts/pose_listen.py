#!/usr/bin/env python3
"""Decoder and listener for twinsight fused-pose packets (wire v2 and v1, docs/pose_packet.md).

Standard library only: copy this one file to any machine of the team.

  pose_listen.py --key team.key [--group 239.255.43.21] [--port 17010]
                 [--interface 127.0.0.1] [--count N] [--timeout-s S] [--json]
  pose_listen.py --key team.key --decode-hex HEX...   # decode packets, print JSON lines

Every packet's MAC (HMAC-SHA256 under the team key, first 16 bytes) is checked, and in listen
mode a 64-packet replay window per (team, observer) drops repeated or stale sequence numbers.
The key file must not be accessible by group or others (chmod 600).

Exit codes: 0 ok (listen: after N packets, the timeout or Ctrl-C), 1 start-up error (key,
socket), 2 usage, 3 a --decode-hex packet was rejected (its line says why).
"""

import argparse
import hashlib
import hmac
import json
import math
import os
import select
import socket
import stat
import struct
import sys
import time

MAGIC = b"TWSP"
WIRE_VERSION = 2
WIRE_VERSION_V1 = 1
HEADER = struct.Struct("<4sBBHHHIQqfff")  # 44 bytes: the v1 header, the start of v2's
HEADER_V2 = struct.Struct("<BBHffff")  # 20 bytes after it in v2: frame, reserved, inputs, cov
HEADER_SIZE = {WIRE_VERSION_V1: HEADER.size, WIRE_VERSION: HEADER.size + HEADER_V2.size}
ROBOT = struct.Struct("<BBHfffffffffffI")  # 52 bytes
MAC_SIZE = 16
MAX_ROBOTS = 16
MIN_KEY_SIZE = 16
MAX_KEY_SIZE = 1024
MIN_PACKET = HEADER.size + MAC_SIZE  # the smallest (v1, no robots)
UNIDENTIFIED = 0xFF

HEADER_FIELDS = ("flags", "seq", "stamp_ns", "observer_field_x_m", "observer_field_y_m",
                 "observer_field_heading_rad")
ROBOT_FIELDS = ("robot_id", "_reserved", "state", "x_m", "y_m", "field_x_m", "field_y_m",
                "heading_rad", "vx_m_s", "vy_m_s", "cov_xx_m2", "cov_xy_m2", "cov_yy_m2",
                "confidence", "age_ms")
STATE_NAMES = ("visible", "predicted", "heading_identified", "position_only", "fallen",
               "field_position", "heading", "velocity")
FLAG_OBSERVER_POSE = 1 << 0
FLAG_OBSERVER_HEADING = 1 << 1
STATE_FIELD_POSITION = 1 << 5
FRAME_NAMES = ("egocentric", "field")
INPUT_NAMES = ("heading", "head_joints", "trunk", "field_pose")
INPUT_STATE_NAMES = ("not_used", "missing", "stale", "fresh")
INPUTS_STATIC_CAMERA = 1 << 8


def frame_name(frame):
    return FRAME_NAMES[frame] if frame < len(FRAME_NAMES) else "frame%d" % frame


def input_states(inputs):
    """PosePacket inputs bits -> {input name: state name}, in wire order."""
    return {name: INPUT_STATE_NAMES[(inputs >> (2 * i)) & 3] for i, name in enumerate(INPUT_NAMES)}


class KeyError_(Exception):
    pass


def parse_key(contents, name):
    """Key-file bytes -> key bytes: hex text (even number of hex digits) or raw bytes."""
    text = contents.strip(b" \t\r\n")
    is_hex = len(text) > 0 and all(c in b"0123456789abcdefABCDEF" for c in text)
    if is_hex and len(text) % 2:
        raise KeyError_("key file '%s': hex key has an odd number of hex digits (%d)"
                        % (name, len(text)))
    key = bytes.fromhex(text.decode("ascii")) if is_hex else contents
    kind = "hex key" if is_hex else "raw key"
    if len(key) < MIN_KEY_SIZE:
        raise KeyError_("key file '%s': %s has %d bytes, expected at least %d"
                        % (name, kind, len(key), MIN_KEY_SIZE))
    if len(key) > MAX_KEY_SIZE:
        raise KeyError_("key file '%s': %s has %d bytes, expected at most %d"
                        % (name, kind, len(key), MAX_KEY_SIZE))
    return key


def load_key(path):
    """Loads a team key, refusing files that group or others may access."""
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_CLOEXEC", 0))
    except OSError as e:
        raise KeyError_("key file '%s': cannot open: %s" % (path, e.strerror))
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise KeyError_("key file '%s': not a regular file" % path)
        mode = stat.S_IMODE(st.st_mode)
        if mode & 0o077:
            raise KeyError_("key file '%s' has mode %04o: it must not be accessible by group or "
                            "others (run: chmod 600 %s)" % (path, mode, path))
        limit = 2 * MAX_KEY_SIZE + 64
        contents = os.read(fd, limit + 1)
        if len(contents) > limit:
            raise KeyError_("key file '%s': too large for a key" % path)
    finally:
        os.close(fd)
    return parse_key(contents, path)


def compute_mac(key, body):
    return hmac.new(key, body, hashlib.sha256).digest()[:MAC_SIZE]


def verify(data, key):
    """Framing + MAC check. Returns a result name ('ok', 'too_short', ...)."""
    if len(data) < MIN_PACKET:
        return "too_short"
    if data[:4] != MAGIC:
        return "bad_magic"
    if data[4] not in HEADER_SIZE:
        return "bad_version"
    header = HEADER_SIZE[data[4]]
    if len(data) < header + MAC_SIZE:
        return "too_short"
    count = data[5]
    if count > MAX_ROBOTS:
        return "too_many_robots"
    if len(data) != header + MAC_SIZE + count * ROBOT.size:
        return "bad_length"
    if len(key) < MIN_KEY_SIZE:
        return "bad_mac"
    if not hmac.compare_digest(compute_mac(key, data[:-MAC_SIZE]), data[-MAC_SIZE:]):
        return "bad_mac"
    return "ok"


def decode(data, key):
    """Returns (result, packet dict or None). No replay check (see ReplayFilter)."""
    result = verify(data, key)
    if result != "ok":
        return result, None
    h = HEADER.unpack_from(data, 0)
    packet = {"version": h[1], "team_id": h[3], "observer_id": h[4]}
    packet.update(zip(HEADER_FIELDS, h[6:]))
    if h[1] == WIRE_VERSION:
        frame, _, inputs, cxx, cxy, cyy, ctt = HEADER_V2.unpack_from(data, HEADER.size)
        packet.update({"frame": frame_name(frame), "inputs": inputs,
                       "input_status": input_states(inputs),
                       "static_camera": bool(inputs & INPUTS_STATIC_CAMERA),
                       "observer_cov_xx_m2": cxx, "observer_cov_xy_m2": cxy,
                       "observer_cov_yy_m2": cyy, "observer_cov_theta_rad2": ctt})
    header = HEADER_SIZE[h[1]]
    robots = []
    for i in range(h[2]):
        r = dict(zip(ROBOT_FIELDS, ROBOT.unpack_from(data, header + i * ROBOT.size)))
        del r["_reserved"]
        robots.append(r)
    packet["robots"] = robots
    return "ok", packet


class ReplayWindow:
    """64-packet sliding anti-replay window for one sender (IPsec/DTLS style)."""
    SIZE = 64

    def __init__(self):
        self.top = None
        self.bits = 0

    def check_and_update(self, seq):
        if self.top is None:
            self.top, self.bits = seq, 1
            return True
        if seq > self.top:
            shift = seq - self.top
            self.bits = ((self.bits << shift) | 1) & ((1 << self.SIZE) - 1) \
                if shift < self.SIZE else 1
            self.top = seq
            return True
        behind = self.top - seq
        if behind >= self.SIZE or (self.bits >> behind) & 1:
            return False
        self.bits |= 1 << behind
        return True


class ReplayFilter:
    """One ReplayWindow per (team_id, observer_id), created for authenticated packets only."""

    def __init__(self):
        self.windows = {}

    def check_and_update(self, packet):
        w = self.windows.setdefault((packet["team_id"], packet["observer_id"]), ReplayWindow())
        return w.check_and_update(packet["seq"])


def _finite(v):
    return v if not isinstance(v, float) or math.isfinite(v) else None


def to_json(packet):
    """One line, same keys and order as the C++ twinsight::pose::to_json."""
    p = {k: (v if isinstance(v, dict) else _finite(v))
         for k, v in packet.items() if k != "robots"}
    p["robots"] = [{k: _finite(v) for k, v in r.items()} for r in packet["robots"]]
    return json.dumps(p, separators=(",", ":"), allow_nan=False)


def state_names(state):
    if state == 0:
        return "none"
    names = []
    for i in range(16):
        if state >> i & 1:
            names.append(STATE_NAMES[i] if i < len(STATE_NAMES) else "bit%d" % i)
    return "|".join(names)


def to_text(packet):
    head = "team=%d observer=%d seq=%d stamp_ns=%d" % (
        packet["team_id"], packet["observer_id"], packet["seq"], packet["stamp_ns"])
    if packet["flags"] & (FLAG_OBSERVER_POSE | FLAG_OBSERVER_HEADING):
        head += " obs_x_m=%r obs_y_m=%r obs_heading_rad=%r" % (
            packet["observer_field_x_m"], packet["observer_field_y_m"],
            packet["observer_field_heading_rad"])
    if packet["version"] == WIRE_VERSION:
        head += " frame=%s inputs=%s camera=%s" % (
            packet["frame"],
            ",".join("%s:%s" % kv for kv in packet["input_status"].items()),
            "static" if packet["static_camera"] else "chain")
    if not packet["robots"]:
        return head + " robots=0"
    lines = []
    for r in packet["robots"]:
        rid = "unidentified" if r["robot_id"] == UNIDENTIFIED else str(r["robot_id"])
        s = "%s robot=%s state=%s x_m=%r y_m=%r" % (head, rid, state_names(r["state"]),
                                                    r["x_m"], r["y_m"])
        if r["state"] & STATE_FIELD_POSITION:
            s += " field_x_m=%r field_y_m=%r" % (r["field_x_m"], r["field_y_m"])
        s += (" heading_rad=%r vx_m_s=%r vy_m_s=%r cov_xx_m2=%r cov_xy_m2=%r cov_yy_m2=%r"
              " confidence=%r age_ms=%d" % (
                  r["heading_rad"], r["vx_m_s"], r["vy_m_s"], r["cov_xx_m2"], r["cov_xy_m2"],
                  r["cov_yy_m2"], r["confidence"], r["age_ms"]))
        lines.append(s)
    return "\n".join(lines)


def listen(args, key):
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM, socket.IPPROTO_UDP)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    iface = args.interface if args.interface else "0.0.0.0"
    try:
        sock.bind((args.group, args.port))  # only this group's datagrams (Linux)
        sock.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP,
                        socket.inet_aton(args.group) + socket.inet_aton(iface))
    except OSError as e:
        print("pose_listen: cannot join %s:%d on interface '%s': %s"
              % (args.group, args.port, args.interface, e.strerror), file=sys.stderr)
        return 1
    replay = ReplayFilter()
    counts = {}
    accepted = 0
    deadline = time.monotonic() + args.timeout_s if args.timeout_s > 0 else None
    try:
        while args.count == 0 or accepted < args.count:
            wait = None
            if deadline is not None:
                wait = deadline - time.monotonic()
                if wait <= 0:
                    break
            ready, _, _ = select.select([sock], [], [], wait)
            if not ready:
                continue
            data, _ = sock.recvfrom(65535)
            result, packet = decode(data, key)
            if result == "ok" and not replay.check_and_update(packet):
                result = "replayed"
            counts[result] = counts.get(result, 0) + 1
            if result != "ok":
                continue
            accepted += 1
            print(to_json(packet) if args.json else to_text(packet), flush=True)
    except KeyboardInterrupt:
        pass
    rejected = sum(v for k, v in counts.items() if k != "ok")
    reasons = " ".join("%s=%d" % (k, v) for k, v in sorted(counts.items()) if k != "ok")
    print("pose_listen: accepted=%d rejected=%d%s" % (accepted, rejected,
                                                       " (%s)" % reasons if reasons else ""),
          file=sys.stderr)
    return 0


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--key", required=True, help="team key file (hex or raw, mode 0600)")
    ap.add_argument("--group", default="239.255.43.21")
    ap.add_argument("--port", type=int, default=17010)
    ap.add_argument("--interface", default="127.0.0.1",
                    help="IPv4 address of the interface to join on ('' = system's choice)")
    ap.add_argument("--count", type=int, default=0, help="exit after N packets (0 = no limit)")
    ap.add_argument("--timeout-s", type=float, default=0.0, help="exit after S seconds")
    ap.add_argument("--json", action="store_true", help="JSON lines instead of text")
    ap.add_argument("--decode-hex", metavar="HEX", nargs="+",
                    help="decode the packets given in hex (no replay check); print one line "
                         "each: the JSON, or 'rejected: <reason>'")
    args = ap.parse_args(argv)
    try:
        key = load_key(args.key)
    except KeyError_ as e:
        print("pose_listen: %s" % e, file=sys.stderr)
        return 1
    if args.decode_hex is not None:
        # One output line per packet, in order: its JSON, or "rejected: <reason>".
        status = 0
        for text in args.decode_hex:
            try:
                data = bytes.fromhex(text)
            except ValueError:
                print("pose_listen: --decode-hex: not hex: %r" % text[:40], file=sys.stderr)
                return 2
            result, packet = decode(data, key)
            if result != "ok":
                print("rejected: %s" % result, flush=True)
                status = 3
            else:
                print(to_json(packet), flush=True)
        return status
    return listen(args, key)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
