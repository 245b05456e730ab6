#!/usr/bin/env python3
"""A run split over hosts (issue #15, "Across hosts"), on the small plant:

  split_test.py --bin BUILD/bin --launch LAUNCH_DIR --work DIR --case NAME

Cases:
  bad_input       refused combinations of --run-id / --nodes / --transport / --discovery-server
                  end with exit 2 and say why (no node is started)
  transport       one host, lockstep: --transport udp and --transport shm give the in-process
                  record; the udp run's grid maps no shared-memory segment, the shm run's grid
                  has no UDP socket
  netns_lockstep  two network namespaces joined by a veth pair, UDP only: grid, HPPC, ESS and
                  its batteries in one, WPP, SPP and their assets in the other, two launchers
                  with one --run-id; hpp_merge of the two run folders gives the in-process
                  record (wall_ columns aside)
  netns_restart   the same with a scenario kill and restart of wt02, a node of the namespace
                  without the grid (its launcher follows the run's time through its own nodes)
  netns_realtime  real time across the namespaces with a discovery server given by address
                  (started in the first namespace): the merged record is complete, and the
                  summary's transport latency of the links that cross the pair is printed
The netns cases exit 77 (skipped) with a message where namespaces cannot be created.
"""
import os
import re
import signal
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import record_tools as rt  # noqa: E402
from record_tools import expect  # noqa: E402
import netns_tools  # noqa: E402

SCENARIO = "benchmark_wpp_ess_small.yaml"
STEP = "{at_s: 10, kind: load_step, pu: 0.05}"
HOST_A = "grid,hppc,ESS,es*"
HOST_B = "WPP,wt*,SPP,pv*"


def launch_cmd(args, out, extra, events=()):
    ev = "events=[" + ", ".join((STEP,) + tuple(events)) + "]"
    return [os.path.join(args.bin, "hpp_launch"), os.path.join(args.launch, SCENARIO), "--out", out, "--no-plots",
            "--overwrite", "--set", "duration_s=40", "--set", ev] + list(extra)


def run(cmd, expect_rc=0, timeout=600):
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    if p.returncode != expect_rc:
        raise AssertionError(f"{' '.join(cmd)} ended with {p.returncode} (expected {expect_rc}):\n{p.stdout}\n{p.stderr}")
    return p


def reference(args, events=()):
    out = os.path.join(args.work, "inprocess")
    run(launch_cmd(args, out, ["--inprocess"], events))
    return out


def case_bad_input(args):
    out = os.path.join(args.work, "bad")
    cases = [
        (["--run-id", "t", "--nodes", "grid,wt9*"], "'wt9*' matches no node"),
        (["--run-id", "t", "--nodes", ""], "empty selection"),
        (["--run-id", "t", "--nodes", "grid,,hppc"], "empty item"),
        (["--run-id", "t", "--nodes", "grid,recorder"], "no recorder process"),
        (["--nodes", "grid"], "--nodes needs --run-id"),
        (["--inprocess", "--run-id", "t", "--nodes", "grid"], "--inprocess runs every node in this process"),
        (["--inprocess", "--transport", "udp"], "--inprocess runs every node in this process"),
        (["--run-id", "a b"], "only letters, digits"),
        (["--run-id", "t", "--domain", "233"], "0..232"),
        (["--run-id", "t", "--nodes", "grid", "--transport", "shm"], "shared memory does not cross hosts"),
        (["--run-id", "t", "--nodes", "grid", "--discovery-server", "on"], "serves no other host"),
        (["--discovery-server", "10.211.0.1"], "IPV4:PORT"),
        (["--transport", "shm", "--discovery-server", "127.0.0.1:11811"], "the discovery server speaks UDP"),
        (["--transport", "tcp"], "--transport"),
        (["--run-id", "t", "--nodes", "grid", "--view", "0"], "--view needs every node"),
    ]
    for extra, message in cases:
        p = run(launch_cmd(args, out, extra), expect_rc=2, timeout=60)
        expect(message in p.stderr, f"{' '.join(extra)}: exit 2, '{message}' ({p.stderr.strip()[:140]})")
        expect(not os.path.exists(os.path.join(out, "logs", "grid.log")), "no node was started")


def node_pid(pattern, timeout_s=60):
    def pid():
        p = subprocess.run(["pgrep", "-f", pattern], capture_output=True, text=True)
        return int(p.stdout.split()[0]) if p.stdout.strip() else None
    return rt.wait_until(pid, timeout_s, f"no process matching {pattern}")


def wait_for_log(path, text, timeout_s=120):
    def logged():
        if not os.path.exists(path):
            return False
        with open(path, errors="replace") as f:
            return text in f.read()
    rt.wait_until(logged, timeout_s, f"no '{text}' in {path}")


def shm_maps(pid):
    with open(f"/proc/{pid}/maps") as f:
        return sum(1 for line in f if "/dev/shm/" in line)


def udp_sockets(pid):
    p = subprocess.run(["ss", "-uanp"], capture_output=True, text=True)
    return sum(1 for line in p.stdout.splitlines() if f"pid={pid}," in line)


def case_transport(args):
    ref = reference(args)
    for transport, domain in (("udp", 223), ("shm", 224)):
        out = os.path.join(args.work, transport)
        # A slower run (time.speed in lockstep is no pacing; use real time for the look, then
        # compare lockstep records): first a short real-time run to inspect the grid process.
        probe = subprocess.Popen(launch_cmd(args, out + "_probe", ["--transport", transport, "--domain", str(domain),
                                                                   "--realtime", "--set", "duration_s=12"]),
                                 stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        pid = node_pid(f"grid_node.*--domain {domain} ")
        wait_for_log(os.path.join(out + "_probe", "logs", "grid.log"), "grid: started")  # matched, ticking
        maps, socks = shm_maps(pid), udp_sockets(pid)
        probe.communicate(timeout=300)
        if transport == "udp":
            expect(maps == 0 and socks > 0, f"udp: the grid maps {maps} shared-memory segments, has {socks} UDP sockets")
        else:
            expect(maps > 0 and socks == 0, f"shm: the grid maps {maps} shared-memory segments, has {socks} UDP sockets")
        run(launch_cmd(args, out, ["--transport", transport, "--domain", str(domain)]))
        s = rt.summary(out)
        expect(s["complete"] and s["transport"] == transport, f"{transport}: complete, summary transport {s['transport']}")
        diffs = rt.compare_records(out, ref)
        expect(diffs == [], f"{transport}: record equal to the in-process one ({diffs[:3]})")


def split_run(args, pair, name, domain, extra=(), events=(), realtime=False):
    """Launchers in both namespaces, one run id; returns (run folder a, run folder b). In real
    time a launcher may end with 4 when samples never reached a consumer (UDP on a loaded
    machine): the record of what was sent is still complete, and the count is printed."""
    outs = {s: os.path.join(args.work, f"{name}_{s}") for s in "ab"}
    sel = {"a": HOST_A, "b": HOST_B}
    procs = {}
    rx0 = {s: pair.rx_bytes(s) for s in "ab"}
    for s in "ab":
        cmd = launch_cmd(args, outs[s], ["--run-id", f"{name}-{os.getpid()}", "--nodes", sel[s], "--transport", "udp",
                                         "--domain", str(domain)] + list(extra), events)
        procs[s] = subprocess.Popen(pair.wrap(s, cmd), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    logs = {}
    for s in "ab":
        try:
            logs[s] = procs[s].communicate(timeout=600)[0]
        except subprocess.TimeoutExpired:
            for p in procs.values():
                p.kill()
            raise AssertionError(f"{name}: launcher {s} did not end within 600 s")
    for s in "ab":
        rc = procs[s].returncode
        missed_only = realtime and rc == 4 and "never reached a consumer" in logs[s] and "incomplete" not in logs[s]
        if missed_only:
            print(f"note: {name}: launcher {s}: {rt.summary(outs[s])['missed_in_transport']['total']} sample(s) "
                  f"missed in transport (real time, load average {os.getloadavg()[0]:.1f})")
        expect(rc == 0 or missed_only, f"{name}: launcher in namespace {s} exit 0 (or 4 for samples missed in real time; got {rc}; "
                                       f"{logs[s][-600:] if rc and not missed_only else 'ok'})")
        expect("split run" in logs[s], f"{name}: launcher {s} says where the record is merged")
        rx = pair.rx_bytes(s) - rx0[s]
        expect(rx > 1_000_000, f"{name}: namespace {s} received {rx / 1e6:.1f} MB over the veth pair")
    return outs["a"], outs["b"]


def merge(args, a, b):
    s = rt.summary(a)
    expect(s["split"]["nodes_here"][0] == "grid" and len(s["shards_elsewhere"]) == 7,
           f"before the merge the grid's summary lists the 7 nodes whose shards are elsewhere ({s['shards_elsewhere']})")
    expect(not s["complete"], "before the merge the grid host's record is not complete")
    p = subprocess.run([os.path.join(args.bin, "hpp_merge"), "--no-plots", a, b], capture_output=True, text=True, timeout=300)
    expect(p.returncode == 0, f"hpp_merge exit 0 (got {p.returncode}: {p.stderr[-400:]})")
    print(p.stdout.strip())
    s = rt.summary(a)
    expect(s["complete"] and s["lost_samples"] == 0 and s["shards_elsewhere"] == [],
           "after hpp_merge: complete, 0 lost, every shard found")
    expect(s.get("stats_missing", []) == [], f"after hpp_merge: every node's statistics ({s.get('stats_missing')})")
    return s


def with_pair(f):
    try:
        with netns_tools.NetnsPair() as pair:
            f(pair)
    except netns_tools.NetnsUnavailable as e:
        print(f"SKIP: network namespaces cannot be created here: {e}")
        sys.exit(77)


def case_netns_lockstep(args):
    def body(pair):
        ref = reference(args)
        a, b = split_run(args, pair, "lockstep", 225)
        merge(args, a, b)
        diffs = rt.compare_records(a, ref)
        expect(diffs == [], f"split over two namespaces (UDP): record equal to the in-process one ({diffs[:3]})")
    with_pair(body)


def case_netns_restart(args):
    events = ("{at_s: 12, kind: kill, node: wt02}", "{at_s: 25, kind: restart, node: wt02}")
    def body(pair):
        ref = reference(args, events)
        a, b = split_run(args, pair, "restart", 226, events=events)
        sb = rt.summary(b)
        kinds = [(f["kind"], f["node"]) for f in sb["process_faults_executed"]]
        expect(kinds == [("kill", "wt02"), ("restart", "wt02")], f"the namespace without the grid killed and "
                                                                  f"restarted its wt02 ({kinds})")
        merge(args, a, b)
        diffs = rt.compare_records(a, ref)
        expect(diffs == [], f"split, wt02 killed and restarted: record equal to the in-process one ({diffs[:3]})")
    with_pair(body)


def case_netns_realtime(args):
    def body(pair):
        port = 11811 + 7
        server = subprocess.Popen(pair.wrap("a", ["/usr/bin/fast-discovery-server", "-i", "0", "-l",
                                                  netns_tools.ADDRESSES["a"], "-p", str(port)]),
                                  stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        try:
            rt.wait_for_line(server, "Server Addresses", 30)  # printed once it listens
            a, b = split_run(args, pair, "realtime", 227,
                             extra=["--realtime", "--set", "duration_s=30", "--discovery-server",
                                    f"{netns_tools.ADDRESSES['a']}:{port}"], realtime=True)
        finally:
            # SIGINT: the server shuts its participant down and removes its shared-memory files
            # (domain 0, port 7411); on SIGTERM it dies and leaves them in /dev/shm.
            server.send_signal(signal.SIGINT)
            server.communicate(timeout=20)
        s = merge(args, a, b)
        lat = s["latency_ms"]
        crossing = ["grid->asset", "asset->grid", "hppc->plant", "plant->hppc", "plant->asset", "asset->plant"]
        for cls in sorted(lat):
            v = lat[cls]
            print(f"latency {cls}: count {v['count']}, transport p50 {v['transport_p50']:.3f} ms, "
                  f"p99 {v['transport_p99']:.3f} ms, max {v['transport_max']:.3f} ms")
        expect(all(c in lat and lat[c]["count"] > 0 for c in crossing[:4]),
               f"latency statistics for the link classes that cross the pair ({sorted(lat)})")
    with_pair(body)


if __name__ == "__main__":
    rt.run_case(globals())
