#!/usr/bin/env python3
"""Browser tests of the live view (issue #14), in Debian's headless chromium, driven over the
DevTools protocol (a small WebSocket client below: only the Python standard library).

  view_test.py --bin BUILD/bin --launch LAUNCH_DIR --work DIR --case inprocess|multiprocess|realtime|replay

inprocess / multiprocess / realtime: starts the small plant with `hpp_launch --view 0` (realtime: 20 s
with --realtime), opens the printed URL,
samples the page while the run goes on and checks that the frequency trace and the asset table
change, that the page's frequency minimum is the summary's nadir, that its asset table at the end
holds the record's values, that the verdicts appear and that the console has no error; saves
screenshots into the run folder (view_live.png, view_end.png). The latency panel must end with the
summary's latency_ms table (classes and sample counts; in real time also the transport p99) and,
over DDS, be renewed while the run goes on.
replay: runs the small plant in process, opens `hpp_view RUN --port 0` and moves the time slider:
the asset table and the frequency readout show the record's values at the slider's time.

Exits 77 (ctest: skipped) with a message when chromium is not installed.
"""
import argparse
import base64
import csv
import gzip
import json
import os
import shutil
import socket
import struct
import subprocess
import sys
import tempfile
import time
import urllib.request

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from record_tools import expect  # noqa: E402

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


# ---- a minimal WebSocket client (RFC 6455, client side, text frames) -----------------------------

class WebSocket:
    def __init__(self, url, timeout=30.0):
        assert url.startswith("ws://")
        hostport, path = url[5:].split("/", 1)
        host, port = hostport.split(":")
        self.sock = socket.create_connection((host, int(port)), timeout=timeout)
        key = base64.b64encode(os.urandom(16)).decode()
        req = (f"GET /{path} HTTP/1.1\r\nHost: {hostport}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
               f"Sec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n")
        self.sock.sendall(req.encode())
        head = b""
        while b"\r\n\r\n" not in head:
            chunk = self.sock.recv(4096)
            if not chunk:
                raise ConnectionError("websocket handshake: connection closed")
            head += chunk
        status, self.buf = head.split(b"\r\n\r\n", 1)
        if b" 101 " not in status.split(b"\r\n")[0]:
            raise ConnectionError(f"websocket handshake failed: {status[:200]!r}")

    def send(self, text):
        data = text.encode()
        header = bytearray([0x81])
        n = len(data)
        if n < 126:
            header.append(0x80 | n)
        elif n < 65536:
            header.append(0x80 | 126)
            header += struct.pack(">H", n)
        else:
            header.append(0x80 | 127)
            header += struct.pack(">Q", n)
        mask = os.urandom(4)
        header += mask
        self.sock.sendall(bytes(header) + bytes(b ^ mask[i % 4] for i, b in enumerate(data)))

    def _read(self, n):
        while len(self.buf) < n:
            chunk = self.sock.recv(1 << 16)
            if not chunk:
                raise ConnectionError("websocket closed")
            self.buf += chunk
        out, self.buf = self.buf[:n], self.buf[n:]
        return out

    def recv(self):
        message = b""
        while True:
            b0, b1 = self._read(2)
            n = b1 & 0x7F
            if n == 126:
                n = struct.unpack(">H", self._read(2))[0]
            elif n == 127:
                n = struct.unpack(">Q", self._read(8))[0]
            payload = self._read(n)
            opcode = b0 & 0x0F
            if opcode == 0x8:
                raise ConnectionError("websocket closed by the browser")
            if opcode in (0x9, 0xA):  # ping / pong: nothing to do for this client
                continue
            message += payload
            if b0 & 0x80:
                return message.decode()


class Browser:
    """Headless chromium with one page, driven over the DevTools protocol."""

    def __init__(self, work):
        self.profile = tempfile.mkdtemp(prefix="hpp_view_chromium_", dir=work)
        self.proc = subprocess.Popen(
            [CHROMIUM, "--headless=new", "--no-sandbox", "--disable-gpu", "--no-first-run",
             "--disable-extensions", "--disable-background-networking", "--disable-sync",
             "--remote-debugging-port=0", "--remote-debugging-address=127.0.0.1",
             f"--user-data-dir={self.profile}", "--window-size=1600,1500", "about:blank"],
            stdout=subprocess.DEVNULL, stderr=open(os.path.join(work, "chromium.log"), "w"))
        port_file = os.path.join(self.profile, "DevToolsActivePort")
        deadline = time.time() + 30
        while not (os.path.exists(port_file) and open(port_file).read().count("\n") >= 1):
            if time.time() > deadline or self.proc.poll() is not None:
                raise AssertionError(f"chromium did not start its DevTools server (see {work}/chromium.log)")
            time.sleep(0.1)
        port = int(open(port_file).read().split()[0])
        targets = json.load(urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=10))
        page = next(t for t in targets if t.get("type") == "page")
        self.ws = WebSocket(page["webSocketDebuggerUrl"])
        self.next_id = 0
        self.errors = []   # console errors, exceptions, failed loads
        for method in ("Page.enable", "Runtime.enable", "Log.enable"):
            self.call(method)

    def _note(self, event):
        m, p = event.get("method"), event.get("params", {})
        if m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
            self.errors.append("console: " + " ".join(str(a.get("value", a.get("description", ""))) for a in p.get("args", [])))
        elif m == "Runtime.exceptionThrown":
            d = p.get("exceptionDetails", {})
            self.errors.append("exception: " + d.get("exception", {}).get("description", d.get("text", "")))
        elif m == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
            self.errors.append("log: " + p["entry"].get("text", "") + " " + p["entry"].get("url", ""))

    def call(self, method, **params):
        self.next_id += 1
        my_id = self.next_id
        self.ws.send(json.dumps({"id": my_id, "method": method, "params": params}))
        while True:
            msg = json.loads(self.ws.recv())
            if msg.get("id") == my_id:
                if "error" in msg:
                    raise AssertionError(f"{method}: {msg['error']}")
                return msg.get("result", {})
            self._note(msg)

    def evaluate(self, expression):
        r = self.call("Runtime.evaluate", expression=expression, returnByValue=True, awaitPromise=True)
        if "exceptionDetails" in r:
            raise AssertionError(f"page script failed: {r['exceptionDetails']}")
        return r["result"].get("value")

    def navigate(self, url):
        self.call("Page.navigate", url=url)

    def screenshot(self, path):
        r = self.call("Page.captureScreenshot", format="png", captureBeyondViewport=True)
        with open(path, "wb") as f:
            f.write(base64.b64decode(r["data"]))

    def close(self):
        try:
            self.call("Browser.close")
        except Exception:  # noqa: BLE001 - the browser may already be gone
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
        shutil.rmtree(self.profile, ignore_errors=True)


# ---- helpers ------------------------------------------------------------------------------------

# What the test reads from the page: the readouts, the trace and the asset table.
PAGE_STATE = """(() => {
  const v = window.hppView || {};
  // Until the whole document is parsed, later elements (verdicts) may not exist yet.
  if (document.readyState === 'loading' || !document.getElementById('f-now')) return {ready: false};
  const f = (v.series || {}).f || {t: [], v: []};
  const cells = Array.from(document.querySelectorAll('#asset-tables td[data-col="p"]'));
  return {ready: !!v.meta, f_now: document.getElementById('f-now').textContent,
          f_points: f.t.length, f_min: f.v.length ? Math.min(...f.v) : null, sim_t: v.simT || 0,
          updates: v.updates || 0, finished: !!v.finished, conn: document.getElementById('conn').textContent,
          assets: Object.fromEntries(cells.map(c => [c.id.split('-')[1], c.textContent])),
          verdicts: document.getElementById('verdicts').textContent,
          links: Object.fromEntries(Array.from(document.querySelectorAll('#links tr[data-link]')).map(
              r => [r.dataset.link, {n: Number(r.children[1].textContent), p99: r.children[3].textContent}]))};
})()"""


def read_rows(run, topic):
    path = os.path.join(run, "record", topic + ".csv.gz")
    opener = gzip.open if os.path.exists(path) else open
    path = path if os.path.exists(path) else path[:-3]
    with opener(path, "rt", newline="") as f:
        return list(csv.DictReader(f))


def asset_p_at(run, t_s, step_s=0.1):
    """Per asset: the p_mw the page shows at sim time t_s, i.e. the first measurement of the display
    step that holds the last measurement at or before t_s."""
    rows = read_rows(run, "asset_measurement")
    by_id = {}
    for r in rows:
        by_id.setdefault(r["id"], []).append((int(r["stamp_ns"]), float(r["p_mw"])))
    out = {}
    step_ns = int(round(step_s * 1e9))
    for aid, samples in by_id.items():
        at = [s for s in samples if s[0] <= t_s * 1e9 + 0.5]
        if not at:
            continue
        step = at[-1][0] // step_ns
        out[aid] = next(p for ns, p in samples if ns // step_ns == step)
    return out


def start_and_read_url(cmd, log_path, timeout=60):
    log = open(log_path, "w")
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=log, text=True, bufsize=1)
    deadline = time.time() + timeout
    while time.time() < deadline:
        line = proc.stdout.readline()
        if not line:
            break
        log.write(line)
        for word in line.split():
            if word.startswith("http://127.0.0.1:"):
                return proc, word
    proc.kill()
    raise AssertionError(f"{' '.join(cmd)}: no URL printed (see {log_path})")


def drain(proc, log_path, timeout):
    out, _ = proc.communicate(timeout=timeout)
    with open(log_path, "a") as f:
        f.write(out or "")
    return proc.returncode


def close_to(page_text, value, tol):
    try:
        return abs(float(page_text) - value) <= tol
    except ValueError:
        return False


# ---- cases --------------------------------------------------------------------------------------

def live_case(args, browser, multiprocess, realtime=False):
    name = "view_realtime" if realtime else "view_multiprocess" if multiprocess else "view_inprocess"
    out = os.path.join(args.work, name)
    cmd = [os.path.join(args.bin, "hpp_launch"), os.path.join(args.launch, "benchmark_wpp_ess_small.yaml"),
           "--out", out, "--overwrite", "--no-plots", "--view", "0"]
    if realtime:
        # 20 s of wall clock, the load step at 8 s.
        cmd += ["--realtime", "--set", "duration_s=20", "--set", "events=[{at_s: 8, kind: load_step, pu: 0.05}]",
                "--domain", "172"]
    elif multiprocess:
        # 150 s with the load step at 20 s: long enough to watch (and for the nodes' link stats,
        # renewed once a wall second, to change several times on the page), short enough for
        # the label. At 60 s the ticks took under 3 s of wall clock and, on a loaded machine,
        # the panel could be read only once before the end.
        cmd += ["--set", "duration_s=150", "--set", "events=[{at_s: 20, kind: load_step, pu: 0.05}]", "--domain", "171"]
    else:
        cmd += ["--inprocess"]
    log_path = os.path.join(args.work, name + ".log")
    proc, url = start_and_read_url(cmd, log_path)
    try:
        browser.navigate(url)
        samples = []
        shot_taken = False
        ended_at = None
        deadline = time.time() + 300
        while time.time() < deadline:
            s = browser.evaluate(PAGE_STATE)
            if s and s["ready"]:
                samples.append(s)
                if not shot_taken and s["f_points"] > 0 and proc.poll() is None:
                    os.makedirs(out, exist_ok=True)
                    browser.screenshot(os.path.join(out, "view_live.png"))
                    shot_taken = True
                if s["finished"]:
                    break
            if proc.poll() is not None:  # ended: the page has had its last update within a few seconds
                ended_at = ended_at or time.time()
                if time.time() - ended_at > 5:
                    break
            time.sleep(0.15)
    finally:
        if proc.poll() is None and sys.exc_info()[0] is not None:
            proc.kill()
    rc = drain(proc, log_path, timeout=120)
    expect(rc == 0, f"hpp_launch --view exited with {rc} (see {log_path})")
    expect(samples and samples[-1]["finished"], f"the page received the end of the run ({len(samples)} samples)")
    browser.screenshot(os.path.join(out, "view_end.png"))
    during = [s for s in samples if not s["finished"]]
    f_values = {s["f_now"] for s in during if s["f_now"] != "-"}
    point_counts = [s["f_points"] for s in during]
    tables = {json.dumps(s["assets"], sort_keys=True) for s in during if any(v != "-" for v in s["assets"].values())}
    print(f"{name}: {len(samples)} page samples during the run, {len(f_values)} distinct f readouts, "
          f"{len(tables)} distinct asset tables, f points {point_counts[:1]} .. {point_counts[-1:]}")
    expect(len(f_values) >= 3, f"the frequency readout changed while the run went on ({sorted(f_values)[:6]})")
    expect(len(point_counts) >= 3 and point_counts[-1] > point_counts[0], "the frequency trace grew while the run went on")
    expect(len(tables) >= 3, "the asset table changed while the run went on")
    summary = json.load(open(os.path.join(out, "summary.json")))
    last = samples[-1]
    # The trace is the grid frequency at 10 Hz: its minimum is the nadir to within the dip's
    # change over one display step.
    expect(last["f_min"] is not None and abs(last["f_min"] - summary["nadir_hz"]) < 0.01,
           f"the page's frequency minimum {last['f_min']} is the run's nadir {summary['nadir_hz']:.4f} Hz")
    expect(last["f_min"] < 50.0 - 0.1, "the page's trace shows the dip below the FCR deadband")
    # The table at the end holds the record's values.
    t_end = summary["sim_time_reached_s"]
    want = asset_p_at(out, t_end)
    wrong = [(a, last["assets"].get(a), p) for a, p in want.items() if not close_to(last["assets"].get(a, ""), p, 6e-4)]
    expect(want and not wrong, f"asset P on the page at the end = the record's ({len(want)} assets; wrong: {wrong[:4]})")
    expect("Nordic checks" in last["verdicts"] and "record complete" in last["verdicts"], "the verdicts are shown at the end")
    expect(os.path.getsize(os.path.join(out, "view_live.png")) > 10_000, "a screenshot of the live page was saved")
    # The latency panel: over DDS it shows the nodes' figures while the run goes on (renewed
    # about every second), in process from the summary at the end; the final table is the
    # summary's latency_ms.
    classes = {k for k, v in summary["latency_ms"].items() if v["count"] > 0}
    expect(set(last["links"]) == classes and all(last["links"][k]["n"] == summary["latency_ms"][k]["count"] for k in classes),
           f"the latency panel at the end is the summary's ({sorted(last['links'].items())[:3]} vs {sorted(classes)})")
    live_counts = [s["links"].get("grid->asset", {}).get("n", 0) for s in during if s["links"]]
    print(f"{name}: latency panel during the run: {len(live_counts)} samples, grid->asset n {live_counts[:1]} .. {live_counts[-1:]}")
    if multiprocess:
        expect(len(set(live_counts)) >= 2 and live_counts[-1] > live_counts[0],
               "the latency panel was renewed while the run went on")
    if realtime:
        expect(all(last["links"][k]["p99"] == f"{summary['latency_ms'][k]['transport_p99']:.{2 if summary['latency_ms'][k]['transport_p99'] < 10 else 1}f}"
                   for k in classes), "the panel's transport p99 are the summary's")
    return out


def replay_case(args, browser):
    out = os.path.join(args.work, "view_replay_run")
    run = subprocess.run([os.path.join(args.bin, "hpp_launch"), os.path.join(args.launch, "benchmark_wpp_ess_small.yaml"),
                          "--out", out, "--overwrite", "--no-plots", "--inprocess"], capture_output=True, text=True, timeout=600)
    expect(run.returncode == 0, f"the run for the replay: exit {run.returncode}\n{run.stderr[-2000:]}")
    log_path = os.path.join(args.work, "view_replay.log")
    proc, url = start_and_read_url([os.path.join(args.bin, "hpp_view"), out, "--port", "0"], log_path)
    try:
        browser.navigate(url)
        deadline = time.time() + 60
        while time.time() < deadline:
            s = browser.evaluate(PAGE_STATE)
            if s and s["ready"] and s["f_points"] > 0 and s["finished"]:
                break
            time.sleep(0.2)
        expect(s["finished"] and "Nordic checks" in s["verdicts"], "the replay page shows the verdicts")
        summary = json.load(open(os.path.join(out, "summary.json")))
        expect(abs(s["f_min"] - summary["nadir_hz"]) < 0.01, f"replay trace minimum {s['f_min']} = nadir {summary['nadir_hz']}")
        freq = {int(r["stamp_ns"]): float(r["f_hz"]) for r in read_rows(out, "grid_frequency") if r["id"] == "0"}
        tables = []
        for t in (100.0, 152.0, 500.0):
            browser.evaluate(f"(() => {{ const s = document.getElementById('slider'); s.value = '{t}';"
                             f" s.dispatchEvent(new Event('input')); }})()")
            time.sleep(0.8)
            st = browser.evaluate(PAGE_STATE)
            want = asset_p_at(out, t)
            wrong = [(a, st["assets"].get(a), p) for a, p in want.items() if not close_to(st["assets"].get(a, ""), p, 6e-4)]
            expect(not wrong, f"at {t} s the asset table holds the record's P ({len(want)} assets; wrong: {wrong[:4]})")
            stamp = max(ns for ns in freq if ns <= t * 1e9 + 0.5 and ns % 100_000_000 == 0)
            expect(close_to(st["f_now"], freq[stamp], 1e-4), f"at {t} s the frequency readout {st['f_now']} = record {freq[stamp]:.4f}")
            tables.append(json.dumps(st["assets"], sort_keys=True))
        expect(len(set(tables)) == 3, "the asset table differs between the three slider positions")
        browser.screenshot(os.path.join(out, "view_replay.png"))
    finally:
        proc.terminate()
        drain(proc, log_path, timeout=20)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--launch", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--case", required=True, choices=["inprocess", "multiprocess", "realtime", "replay"])
    args = ap.parse_args()
    if CHROMIUM is None:
        print("SKIP: chromium is not installed (scripts/setup.sh installs Debian's chromium)")
        return 77
    os.makedirs(args.work, exist_ok=True)
    browser = Browser(args.work)
    try:
        if args.case == "replay":
            replay_case(args, browser)
        else:
            live_case(args, browser, args.case in ("multiprocess", "realtime"), realtime=args.case == "realtime")
        expect(not browser.errors, f"no console errors on the page: {browser.errors[:5]}")
    finally:
        browser.close()
    print(f"view_test {args.case}: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
