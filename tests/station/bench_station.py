#!/usr/bin/env python3
"""Ground-station measurements (a measurement, not a test): the numbers in the README's station
section and in the station note.

    tests/station/bench_station.py build/bin/peral [--reps 3] [--only rates,record,timing]

The robot is config/sim_lab.yaml (lab, sphere, fixed excitation, figure-8, cloud_preview) plus
timing_probe, paced to real time (--set host.pace=1), in its own process.

rates   `peral topics` in another process counts every topic for --window s, over shared memory
        (the defaults) and over UDP on loopback (--set host.dds.shared_memory=false), --reps
        times each; the robot's --profile gives what it published (per simulated second). With
        --netns the robot runs in a network namespace A and a third subscriber in namespace B
        gets the topics over UDP through a veth pair (MTU 1500, like a LAN; both made and
        removed here, default DDS settings inside them).
record  `peral record` of every topic for --record-for s from the same robot: file size, MB per
        minute, per-topic rates (`peral play --info`), the recorder's CPU.
timing  the robot alone / with a live `peral station` / with the station killed -9 at
        --split s / with the station stopped (SIGSTOP) at --split s, --run s each, --reps times:
        control-loop period (drive/wheels, 100 Hz) and lidar/raw -> cloud/registered latency
        from timing_probe before and after the split, and the robot's CPU in each phase. The
        robot here is config/soak/robot.yaml (+ cloud_preview): the composed process as on the
        sphere, system clock, one thread per component, MID360 packets over UDP, serial_drive
        on an emulated board (in lockstep, --timing-robot sim, frame latency means nothing: the
        probe's mailbox is drained after odometry's).

Every process runs under nice 10 with PERAL_LOCALHOST_ONLY=1: nothing leaves this machine.
Medians over the repetitions are printed; everything is also in OUT/results.json.
"""
import argparse
import json
import os
import re
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

LARGE = ["lidar/raw", "lidar/points", "cloud/registered", "cloud/preview", "map/octomap"]
SMALL = ["odom", "imu", "drive/wheels", "map/stats", "targets"]
REPO = Path(__file__).resolve().parents[2]
ENV = dict(os.environ, PERAL_LOCALHOST_ONLY="1")


def med(xs):
    xs = [x for x in xs if x is not None]
    return statistics.median(xs) if xs else None


def spawn(args, log):
    return subprocess.Popen(args, stdout=open(log, "w"), stderr=subprocess.STDOUT, env=ENV,
                            preexec_fn=lambda: os.nice(10))


def alive(p):
    """Running (not a zombie); unlike Popen.poll() this does not reap it (wait4 does, below)."""
    try:
        return Path(f"/proc/{p.pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except (OSError, IndexError):
        return False


def finish(p, sig=signal.SIGINT, timeout=60):
    """Stop `p` (if still running) and return its CPU seconds (user + sys) from wait4."""
    if alive(p):
        try:
            os.kill(p.pid, sig)
        except ProcessLookupError:
            pass
    deadline = time.monotonic() + timeout
    while True:
        pid, status, ru = os.wait4(p.pid, os.WNOHANG)
        if pid == p.pid:
            p.returncode = os.waitstatus_to_exitcode(status)
            return ru.ru_utime + ru.ru_stime
        if time.monotonic() > deadline:
            os.kill(p.pid, signal.SIGKILL)
            deadline += 10
        time.sleep(0.05)


def cpu_of(pid):
    """[s] user + sys CPU of a running process so far (/proc/PID/stat)."""
    try:
        f = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
        return (int(f[11]) + int(f[12])) / os.sysconf("SC_CLK_TCK")
    except (OSError, IndexError):
        return None


def wait_for(path, pattern, timeout):
    """Poll a log until `pattern` appears; the time it was seen, or None."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        try:
            if re.search(pattern, Path(path).read_text(errors="replace")):
                return time.monotonic()
        except OSError:
            pass
        time.sleep(0.05)
    return None


class Netns:
    """Namespaces A and B joined by a veth pair with multicast, as tests/interop/netns_test.sh."""

    def __init__(self):
        n = os.getpid()
        self.a, self.b, va, vb = f"peral_ba_{n}", f"peral_bb_{n}", f"pba{n}", f"pbb{n}"
        net = f"10.214.{n % 250 + 1}"
        cmds = [["ip", "netns", "add", self.a], ["ip", "netns", "add", self.b],
                ["ip", "link", "add", va, "type", "veth", "peer", "name", vb],
                ["ip", "link", "set", va, "netns", self.a], ["ip", "link", "set", vb, "netns", self.b],
                ["ip", "-n", self.a, "addr", "add", f"{net}.1/24", "dev", va],
                ["ip", "-n", self.b, "addr", "add", f"{net}.2/24", "dev", vb]]
        for ns, v in ((self.a, va), (self.b, vb)):
            cmds += [["ip", "-n", ns, "link", "set", "lo", "up"],
                     ["ip", "-n", ns, "link", "set", v, "up", "multicast", "on"],
                     ["ip", "-n", ns, "route", "add", "224.0.0.0/4", "dev", v]]
        for c in cmds:
            subprocess.run(c, check=True)

    def run_in(self, ns):
        return ["ip", "netns", "exec", ns, "env", "-u", "PERAL_LOCALHOST_ONLY", "-u",
                "ROS_LOCALHOST_ONLY"]

    def remove(self):
        for ns in (self.a, self.b):
            subprocess.run(["ip", "netns", "del", ns], stderr=subprocess.DEVNULL)


def robot_config(out, domain, probe_out, split):
    text = (REPO / "config/sim_lab.yaml").read_text().rstrip("\n") + "\n"
    text += (f"  - {{name: probe, type: timing_probe, params: {{out: {probe_out}, warmup: 5, "
             f"split_at: {split}}}}}\n")
    path = Path(out) / "robot.yaml"
    path.write_text(text)
    return [str(path), "--set", "host.pace=1", "--set", f"host.domain_id={domain}",
            "--set", "host.name=robot", "--set", "planner.laps=100"]  # keeps driving


def soak_robot(out, domain, probe_out, split):
    """config/soak/robot.yaml: the composed robot as on the sphere (system clock, one thread per
    component, MID360 packets over UDP from livox_replay, serial_drive to a drive board emulated
    on a pty) + cloud_preview + timing_probe; and the board's host config."""
    text = (REPO / "config/soak/robot.yaml").read_text()
    text = text.replace("domain_id: 42", f"domain_id: {domain}").replace("/tmp/peral_soak",
                                                                        str(out))
    text = text.rstrip("\n") + "\n  - {name: preview, type: cloud_preview}\n"
    text += (f"  - {{name: probe, type: timing_probe, params: {{out: {probe_out}, warmup: 5, "
             f"split_at: {split}}}}}\n")
    (Path(out) / "robot.yaml").write_text(text)
    (Path(out) / "board.yaml").write_text(
        f"host: {{name: bench, domain_id: {domain}, clock: system, dds: {{localhost_only: true}}}}\n"
        f"components:\n  - {{name: board, type: drive_board_emulator, params: {{link: "
        f"{out}/ttyDRIVE}}}}\n")
    return [str(Path(out) / "robot.yaml")], [str(Path(out) / "board.yaml")]


def parse_topics(text):
    rates = {}
    for line in text.splitlines()[1:]:
        f = line.split()
        if len(f) == 5 and f[2].isdigit():
            rates[f[0]] = None if f[4] == "-" else float(f[4])
    return rates


def profile_rates(path, sim_s):
    prof = json.loads(Path(path).read_text())
    return {t["topic"]: t["published"] / sim_s for t in prof["topics"]}, prof


def sim_seconds(log):
    m = re.search(r"after ([0-9.]+) s sim time, ([0-9.]+) s wall", Path(log).read_text())
    return (float(m.group(1)), float(m.group(2))) if m else (None, None)


def rates_and_record(a, out, res, ns=None):
    domain = 150 + os.getpid() % 80
    probe = Path(out) / "probe_rates.txt"
    cfg = robot_config(out, domain, probe, 0)
    modes = ["shm", "udp"] + (["veth"] if ns else [])
    in_a = ns.run_in(ns.a) if ns else []
    where = {"shm": in_a, "udp": in_a, "veth": ns.run_in(ns.b) if ns else []}
    runs = a.reps * len(modes) * (2 * a.window + 8) + (a.record_for + 20 if "record" in a.only
                                                       else 0)
    robot = spawn([*in_a, a.peral, "run", *cfg, "--for", str(runs + 30), "--profile",
                   str(Path(out) / "profile_rates.json")], Path(out) / "robot_rates.log")
    echo = subprocess.run([*in_a, a.peral, "echo", "odom", "--domain", str(domain), "--count",
                           "1", "--timeout", "120"], env=ENV, capture_output=True, text=True,
                          preexec_fn=lambda: os.nice(10))
    if echo.returncode != 0:
        finish(robot)
        sys.exit("robot did not start:\n" + Path(out, "robot_rates.log").read_text())
    got = {m: [] for m in modes}
    if "rates" in a.only:
        for rep in range(a.reps):
            for mode in modes:
                extra = [] if mode == "shm" else ["--set", "host.dds.shared_memory=false"]
                r = subprocess.run([*where[mode], a.peral, "topics", "--domain", str(domain),
                                    "--wait", str(a.window), *extra], env=ENV,
                                   capture_output=True, text=True, preexec_fn=lambda: os.nice(10))
                got[mode].append(parse_topics(r.stdout))
                print(f"  rates rep {rep + 1} {mode}: " + ", ".join(
                    f"{t} {got[mode][-1].get(t)}" for t in LARGE), flush=True)
    rec = {}
    if "record" in a.only:
        mcap = Path(out) / "all.mcap"
        p = spawn([*in_a, a.peral, "record", "--out", str(mcap), "--domain", str(domain),
                   "--for", str(a.record_for)], Path(out) / "record.log")
        wait_for(Path(out) / "record.log", r"stopped \(", a.record_for + 60)
        cpu = finish(p)
        info = subprocess.run([a.peral, "play", str(mcap), "--info"], capture_output=True,
                              text=True).stdout
        m = re.search(r"([0-9.]+) MB, (\d+) messages over ([0-9.]+) s \(([0-9.]+) MB per minute",
                      info)
        rec = {"info": info, "recorder_cpu_s": cpu, "seconds": a.record_for}
        if m:
            rec.update(MB=float(m.group(1)), messages=int(m.group(2)), span_s=float(m.group(3)),
                       MB_per_min=float(m.group(4)))
            rec["MB_per_s"] = rec["MB"] / rec["span_s"]
        print(info, flush=True)
    finish(robot)
    sim_s, wall_s = sim_seconds(Path(out) / "robot_rates.log")
    produced, prof = profile_rates(Path(out) / "profile_rates.json", sim_s)
    res["rates"] = {
        "produced_per_sim_s": produced, "robot_sim_s": sim_s, "robot_wall_s": wall_s,
        "delivered": {m: {t: med([g.get(t) for g in got[m]]) for t in LARGE + SMALL}
                      for m in modes},
        "raw": got,
    }
    res["record"] = rec


def timing(a, out, res):
    scenarios = ["none", "live", "killed", "stopped"]
    rows = {s: [] for s in scenarios}
    for rep in range(a.reps):
        for sc in scenarios:
            d = Path(out) / f"timing_{sc}_{rep}"
            d.mkdir(exist_ok=True)
            domain = 150 + (os.getpid() + 7 * rep + scenarios.index(sc)) % 80
            probe = d / "probe.txt"
            board = None
            if a.timing_robot == "soak":
                cfg, board_cfg = soak_robot(d, domain, probe, a.split)
                board = spawn([a.peral, "run", *board_cfg], d / "board.log")
            else:
                cfg = robot_config(d, domain, probe, a.split)
            station = None
            if sc != "none":
                station = spawn([a.peral, "station", "--domain", str(domain), "--port", "0",
                                 "--map-out", str(d / "station.bt"), "--for", str(a.run + 120)],
                                d / "station.log")
                wait_for(d / "station.log", r"station view on", 30)
            robot = spawn([a.peral, "run", *cfg, "--for", str(a.run), "--profile",
                           str(d / "profile.json")], d / "robot.log")
            t0 = wait_for(d / "robot.log", r"timing probe started", 120)
            if t0 is None:
                finish(robot)
                if board:
                    finish(board)
                if station:
                    finish(station, signal.SIGKILL)
                sys.exit("robot did not start:\n" + (d / "robot.log").read_text())
            marks = {}
            for at in (5, a.split, a.run - 5):
                while time.monotonic() < t0 + at and alive(robot):
                    time.sleep(0.02)
                marks[at] = cpu_of(robot.pid)
                if at == a.split and sc == "killed":
                    os.kill(station.pid, signal.SIGKILL)
                if at == a.split and sc == "stopped":
                    os.kill(station.pid, signal.SIGSTOP)
            cpu_total = finish(robot, signal.SIGINT, timeout=a.run + 60)
            if board:
                finish(board)
            if station:
                if sc == "stopped":
                    os.kill(station.pid, signal.SIGKILL)
                    os.kill(station.pid, signal.SIGCONT)
                finish(station, signal.SIGINT if sc == "live" else signal.SIGKILL)
            p = {}
            for line in probe.read_text().splitlines() if probe.exists() else []:
                k, v = line.split()
                p[k] = float(v)
            c5, cs, ce = marks[5], marks[a.split], marks[a.run - 5]
            row = {
                "probe": p,
                "cpu_before_pct": 100 * (cs - c5) / (a.split - 5) if None not in (cs, c5) else None,
                "cpu_after_pct": (100 * (ce - cs) / (a.run - 5 - a.split)
                                  if None not in (ce, cs) else None),
                "cpu_total_s": cpu_total,
            }
            prof = d / "profile.json"
            if prof.exists():
                cbs = [c for c in json.loads(prof.read_text())["callbacks"]
                       if c["component"] == "controller"]
                if cbs:
                    loop = max(cbs, key=lambda c: c["calls"])  # the 100 Hz control timer
                    row["controller_delay_p50_us"] = loop["delay"]["p50_us"]
                    row["controller_delay_p99_us"] = loop["delay"]["p99_us"]
                    row["controller_run_p99_us"] = loop["run"]["p99_us"]
            rows[sc].append(row)
            print(f"  timing rep {rep + 1} {sc}: loop p99 before/after "
                  f"{p.get('loop_period_p99_ms_before')}/{p.get('loop_period_p99_ms_after')} ms, "
                  f"frame p50 {p.get('frame_latency_p50_ms_before')}/"
                  f"{p.get('frame_latency_p50_ms_after')} ms, cpu {row['cpu_before_pct']}/"
                  f"{row['cpu_after_pct']} %", flush=True)
    res["timing"] = rows


def report(res):
    if "rates" in res:
        r = res["rates"]
        print(f"\nDelivered rate [Hz], medians of the reps; robot produced per simulated second "
              f"(it ran {r['robot_sim_s']} s sim in {r['robot_wall_s']} s wall):")
        names = {"shm": "SHM", "udp": "UDP lo", "veth": "UDP veth"}
        print(f"{'topic':20} {'produced':>9}" + "".join(f"{names[m]:>10}" for m in r["delivered"]))
        for t in LARGE + SMALL:
            prod = r["produced_per_sim_s"].get(t)
            fmt = lambda v: "-" if v is None else f"{v:.2f}"
            print(f"{t:20} {fmt(prod):>9}" +
                  "".join(f"{fmt(d.get(t)):>10}" for d in r["delivered"].values()))
    if res.get("record"):
        r = res["record"]
        print(f"\nrecord: {r.get('MB')} MB in {r.get('span_s')} s = {r.get('MB_per_s', 0):.2f} MB/s,"
              f" {r.get('MB_per_min')} MB per minute; recorder CPU {r['recorder_cpu_s']:.1f} s")
    if "timing" in res:
        print("\nRobot timing, medians of the reps (before | after the split):")
        keys = [("loop_period_p50_ms", "loop p50 [ms]"), ("loop_period_p99_ms", "loop p99 [ms]"),
                ("loop_period_max_ms", "loop max [ms]"),
                ("frame_latency_p50_ms", "frame p50 [ms]"),
                ("frame_latency_p99_ms", "frame p99 [ms]")]
        print(f"{'station':9}" + "".join(f"{h:>22}" for _, h in keys) + f"{'cpu [%]':>16}"
              + f"{'ctl delay p99 [us]':>20}")
        for sc, rows in res["timing"].items():
            line = f"{sc:9}"
            for k, _ in keys:
                b = med([x["probe"].get(k + "_before") for x in rows])
                a_ = med([x["probe"].get(k + "_after") for x in rows])
                line += f"{'-' if b is None else f'{b:.2f}':>13} | {'-' if a_ is None else f'{a_:.2f}':>6}"
            cb = med([x["cpu_before_pct"] for x in rows])
            ca = med([x["cpu_after_pct"] for x in rows])
            line += f"{'-' if cb is None else f'{cb:.0f}':>9} | {'-' if ca is None else f'{ca:.0f}':>4}"
            d = med([x.get("controller_delay_p99_us") for x in rows])
            line += f"{'-' if d is None else f'{d:.0f}':>20}"
            print(line)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("peral")
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--only", default="rates,record,timing")
    ap.add_argument("--window", type=float, default=12, help="[s] topics discovery + count time")
    ap.add_argument("--record-for", type=float, default=60)
    ap.add_argument("--run", type=float, default=50, help="[s] robot run per timing scenario")
    ap.add_argument("--split", type=float, default=25, help="[s] when the station dies")
    ap.add_argument("--out", default=None)
    ap.add_argument("--netns", action="store_true", help="also measure UDP over a veth pair")
    ap.add_argument("--timing-robot", choices=["soak", "sim"], default="soak",
                    help="soak: config/soak/robot.yaml (system clock, threads, MID360 over UDP); "
                         "sim: sim_lab.yaml in lockstep at pace 1")
    a = ap.parse_args()
    a.peral = str(Path(a.peral).resolve())
    a.only = a.only.split(",")
    out = a.out or tempfile.mkdtemp(prefix="peral_bench_station_")
    Path(out).mkdir(parents=True, exist_ok=True)
    print(f"bench_station: results in {out}; load average {os.getloadavg()}", flush=True)
    res = {"load_before": os.getloadavg()}
    if "rates" in a.only or "record" in a.only:
        ns = Netns() if a.netns else None
        try:
            rates_and_record(a, out, res, ns)
        finally:
            if ns:
                ns.remove()
    if "timing" in a.only:
        timing(a, out, res)
    res["load_after"] = os.getloadavg()
    Path(out, "results.json").write_text(json.dumps(res, indent=1, default=str))
    report(res)
    print(f"\nload average before {res['load_before']}, after {res['load_after']}")


if __name__ == "__main__":
    main()
