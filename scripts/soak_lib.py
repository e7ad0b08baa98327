"""Shared by scripts/soak and scripts/flood_bench (python3, stdlib only).

Runs twinsightd on a copy of its embedded default (config/twinsight.yaml: sim:crossing, the
three robots broadcasting their headings over loopback) with the pose output switched on with
a fresh team key, parses its status lines and samples its RSS from /proc/PID/status.
"""
import os
import re
import secrets
import signal
import statistics
import subprocess
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

STATUS_RE = re.compile(
    r"status: src=.* state=(?P<state>\S+) fps_in=(?P<fps_in>[\d.]+) fps_out=(?P<fps_out>[\d.]+) "
    r"drops=(?P<drops>\d+) \(total (?P<drops_total>\d+)\).*"
    r"latency_ms\[p50=(?P<p50>[\d.]+) p99=(?P<p99>[\d.]+) max=(?P<max>[\d.]+) n=(?P<n>\d+)\]"
    r".*faults\[reopens=(?P<reopens>\d+) unknown_sender=(?P<unknown>\d+) "
    r"send_errors=(?P<send_errors>\d+)\]")


def build_dir():
    return os.environ.get("BUILD_DIR", os.path.join(ROOT, "build"))


def binary(name):
    path = os.path.join(build_dir(), name)
    if not os.access(path, os.X_OK):
        raise SystemExit(f"{path}: not built (run scripts/build first)")
    return path


def replace_once(text, old, new):
    if text.count(old) != 1:
        raise SystemExit(f"config/twinsight.yaml: expected exactly one '{old.strip()}'")
    return text.replace(old, new)


def write_config(work, port_base=27000, status_period_s=5, latency_csv="", extra_robots=()):
    """The embedded default with pose output on, its UDP ports moved to port_base + ... (so
    that it can run beside a demo on the default ports). Returns (config path, key path)."""
    key = os.path.join(work, "team.key")
    fd = os.open(key, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    os.write(fd, (secrets.token_hex(32) + "\n").encode())
    os.close(fd)
    with open(os.path.join(ROOT, "config", "twinsight.yaml")) as f:
        cfg = f.read()
    heading, robot0, pose = port_base + 1, port_base + 101, port_base + 10
    cfg = replace_once(cfg, "heading_port: 17001", f"heading_port: {heading}")
    cfg = replace_once(cfg, "first_source_port: 17101", f"first_source_port: {robot0}")
    cfg = replace_once(cfg, "  port: 17001 ", f"  port: {heading} ")
    for i in range(3):
        cfg = replace_once(cfg, f"port: {17101 + i}}}", f"port: {robot0 + i}}}")
    robots_line = f"    - {{id: 3, address: 127.0.0.1, port: {robot0 + 2}}}\n"
    cfg = replace_once(cfg, robots_line, robots_line + "".join(
        f"    - {{id: {rid}, address: 127.0.0.1, port: {rport}}}\n" for rid, rport in extra_robots))
    cfg = replace_once(cfg, "  enabled: false              # true needs key_file",
                       "  enabled: true               # true needs key_file")
    cfg = replace_once(cfg, "  port: 17010 ", f"  port: {pose} ")
    cfg = replace_once(cfg, "key_file: /etc/twinsight/team.key", f"key_file: {key}")
    cfg = replace_once(cfg, "status_period_s: 5 ", f"status_period_s: {status_period_s} ")
    cfg = replace_once(cfg, 'latency_histogram_path: ""', f'latency_histogram_path: "{latency_csv}"')
    path = os.path.join(work, "soak.yaml")
    with open(path, "w") as f:
        f.write(cfg)
    return path, key, {"heading": heading, "robot0": robot0, "pose": pose}


def rss_kib(pid):
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return -1


class Daemon:
    """twinsightd as a child; every status line is parsed into a sample dict (with t_s since
    start and rss_kib read when the line arrived); the whole output goes to log_path."""

    def __init__(self, config, log_path):
        self.samples = []
        self.lines = []
        self.start = time.monotonic()
        self.log = open(log_path, "w")
        self.proc = subprocess.Popen([binary("twinsightd"), "--config", config],
                                     stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                     bufsize=1)
        self.lock = threading.Lock()
        self.reader = threading.Thread(target=self._read, daemon=True)
        self.reader.start()

    def _read(self):
        for line in self.proc.stdout:
            self.log.write(line)
            self.log.flush()
            now = time.monotonic() - self.start
            m = STATUS_RE.search(line)
            with self.lock:
                self.lines.append(line)
                if m:
                    s = {k: float(v) if k != "state" else v for k, v in m.groupdict().items()}
                    s["t_s"] = now
                    s["rss_kib"] = rss_kib(self.proc.pid)
                    self.samples.append(s)

    def snapshot(self):
        with self.lock:
            return list(self.samples)

    def wait_ready(self, timeout_s=120):
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            with self.lock:
                if any("ready:" in l for l in self.lines):
                    return True
            if self.proc.poll() is not None:
                return False
            time.sleep(0.1)
        return False

    def stop(self, timeout_s=30):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
        try:
            rc = self.proc.wait(timeout_s)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            rc = self.proc.wait()
        self.reader.join(5)
        self.log.close()
        return rc


def median(xs):
    return statistics.median(xs) if xs else float("nan")


def histogram_percentiles(csv_path, qs=(0.5, 0.99)):
    """Percentiles (upper bin edges, as the daemon reports them) from bin_lo_ms,bin_hi_ms,count."""
    bins = []
    with open(csv_path) as f:
        header = f.readline().strip()
        if header != "bin_lo_ms,bin_hi_ms,count":
            raise SystemExit(f"{csv_path}: unexpected header '{header}'")
        for line in f:
            lo, hi, n = line.strip().split(",")
            bins.append((float(lo), float(hi), int(n)))
    total = sum(n for _, _, n in bins)
    out = {}
    for q in qs:
        rank = max(1, int(-(-q * total // 1)))
        seen = 0
        for lo, hi, n in bins:
            seen += n
            if seen >= rank:
                out[q] = hi
                break
    nonempty = [b for b in bins if b[2] > 0]
    out["max_bin_hi"] = nonempty[-1][1] if nonempty else 0.0
    out["count"] = total
    return out
