#!/usr/bin/env python3
"""End-to-end tests of DDS Security (issue #15): `hpp_security init` and `hpp_launch --secure`.

Cases:
  keystore   the keystore of the small plant: files, grants in the permissions, refusals
             (existing keystore, keystore of another scenario, --secure with --inprocess)
  outsider   a secured real-time run with three outside participants (build/bin/dds_outsider):
             without a certificate it receives nothing and its forged es01 references never
             reach es01; with es01's valid identity it may not create a writer of es01's
             reference (only the ESS plant may); the monitor identity reads. The same run
             without --secure is the control: there the stranger reads and its forged
             samples are delivered to es01 (so the checks above can fail).
  foreign    without --secure (issue #15: nothing from outside may hang a run): a stranger forges
             es01's references during a lockstep run, with NaN values, a key nobody produces and
             stamps past the run end; the run completes on time and the rejections are counted
  identical  the lockstep record of the small plant with --secure equals the unsecured one
             (wall_ columns aside)
Only the Python standard library is used.
"""
import json
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import record_tools as rt  # noqa: E402
from record_tools import expect  # noqa: E402

SMALL = "benchmark_wpp_ess_small.yaml"


def init_keystore(args, name="keys", extra=()):
    ks = os.path.join(args.work, name)
    p = subprocess.run([os.path.join(args.bin, "hpp_security"), "init", ks, "--scenario",
                        os.path.join(args.launch, SMALL)] + list(extra), capture_output=True, text=True, timeout=300)
    expect(p.returncode == 0, f"hpp_security init {' '.join(extra)} exits 0 ({p.stdout.strip()} {p.stderr.strip()[-300:]})")
    return ks


def launch(args, out, extra, timeout=900):
    cmd = [os.path.join(args.bin, "hpp_launch"), os.path.join(args.launch, SMALL), "--out", out, "--no-plots",
           "--overwrite"] + list(extra)
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)


def case_keystore(args):
    ks = init_keystore(args)
    for f in ("ca.cert.pem", "governance.p7s"):
        expect(os.path.isfile(os.path.join(ks, f)), f"keystore has {f}")
    ids = sorted(os.listdir(os.path.join(ks, "identities")))
    expect(ids == sorted(["grid", "hppc", "WPP", "SPP", "ESS", "wt01", "wt02", "wt03", "pv01", "pv02", "es01", "es02",
                          "monitor"]), f"one identity per node and the monitor: {ids}")
    missing = [f"{i}/{f}" for i in ids for f in ("cert.pem", "key.pem", "permissions.p7s")
               if not os.path.isfile(os.path.join(ks, "identities", i, f))]
    expect(missing == [], f"every identity has its certificate, key and signed permissions (missing {missing})")
    with open(os.path.join(ks, "identities", "es01", "permissions.xml")) as f:
        es01 = f.read()
    expect("<subject_name>CN=es01,O=hpp</subject_name>" in es01, "es01's permissions name its certificate's subject")
    expect("hpp/asset_reference/3001" in es01 and "hpp/asset_reference/3002" not in es01,
           "es01 may read its own reference and no other asset's")
    with open(os.path.join(ks, "identities", "ESS", "permissions.xml")) as f:
        ess = f.read()
    pub = ess[ess.index("<publish>"):ess.index("</publish>")]
    expect("hpp/asset_reference/3001" in pub and "hpp/asset_reference/3002" in pub and "hpp/asset_reference/1001" not in pub,
           "the ESS plant may write its assets' references only")
    # The signature is what Fast DDS checks: openssl verifies it against the CA.
    p = subprocess.run(["openssl", "smime", "-verify", "-in", os.path.join(ks, "identities", "ESS", "permissions.p7s"),
                        "-CAfile", os.path.join(ks, "ca.cert.pem"), "-out", os.devnull], capture_output=True, text=True)
    expect(p.returncode == 0, f"permissions signed by the CA ({p.stderr.strip()})")
    p = subprocess.run([os.path.join(args.bin, "hpp_security"), "init", ks, "--scenario", os.path.join(args.launch, SMALL)],
                       capture_output=True, text=True)
    expect(p.returncode == 3 and "--overwrite" in p.stderr, f"an existing keystore is kept: {p.stderr.strip()}")
    other = init_keystore(args, "keys_two_wt", ["--set", "plants.wpp.count=2"])
    p = launch(args, os.path.join(args.work, "wrong"), ["--secure", other])
    expect(p.returncode == 2 and "not a keystore of this scenario" in p.stderr and "wt03" in p.stderr,
           f"a keystore of another scenario is refused: {p.stderr.strip()}")
    p = launch(args, os.path.join(args.work, "inproc"), ["--secure", ks, "--inprocess"])
    expect(p.returncode == 2 and "--inprocess" in p.stderr, f"--secure with --inprocess refused: {p.stderr.strip()}")


def outsider(args, domain, listen_s, extra):
    cmd = [os.path.join(args.bin, "dds_outsider"), "--domain", str(domain), "--partition", "hpp-run-*",
           "--listen-s", str(listen_s), "--realtime"] + extra
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def report(proc):
    out, err = proc.communicate(timeout=120)
    lines = [l for l in out.splitlines() if l.startswith("{")]
    if not lines:
        raise AssertionError(f"dds_outsider printed no report: {out} {err[-500:]}")
    return json.loads(lines[-1])


def asset_references(run):
    """(asset references the plants wrote, asset references the asset processes received): each
    is read by its one asset, so without strangers the two are equal."""
    written = len(rt.read_topic(run, "asset_reference"))
    received = rt.summary(run)["deliveries"]["by_topic"].get("hpp/asset_reference", 0)
    return written, received


def secured_or_plain_run(args, name, domain, secure_args, ks):
    """A 20 s real-time run with the outsiders; returns (run folder, launcher exit, reports)."""
    listen = 40
    strangers = {"anonymous": outsider(args, domain, listen, ["--forge-asset-reference", "3001", "--forge-p-mw", "-1.0"])}
    if ks:
        strangers["es01"] = outsider(args, domain, listen, ["--secure", ks, "--identity", "es01",
                                                            "--forge-asset-reference", "3001"])
        strangers["monitor"] = outsider(args, domain, listen, ["--secure", ks, "--identity", "monitor", "--wait-for-grid"])
    for proc in strangers.values():
        rt.wait_for_line(proc, "ready", 60)  # its endpoints exist before the run starts
    out = os.path.join(args.work, name)
    p = launch(args, out, ["--realtime", "--set", "duration_s=20", "--set", "events=[{at_s: 5, kind: load_step, pu: 0.05}]",
                        "--domain", str(domain)] + secure_args)
    return out, p, {k: report(v) for k, v in strangers.items()}


def case_outsider(args):
    ks = init_keystore(args)
    out, p, rep = secured_or_plain_run(args, "secure_rt", 201, ["--secure", ks], ks)
    expect(p.returncode == 0, f"secured real-time run exits 0 ({p.returncode}: {p.stderr.strip()[-400:]})")
    anon = rep["anonymous"]
    expect(anon["participant"] and sum(anon["received"].values()) == 0,
           f"(a) a participant without a certificate receives nothing: {anon}")
    written, received = asset_references(out)
    expect(written > 1000 and received <= written,
           f"(a) no forged reference reached es01 (the plants wrote {written}, the assets received {received})")
    es01 = rep["es01"]
    expect(es01["participant"] and es01["writer"] == "refused",
           f"(b) es01's valid identity may not create a writer of es01's reference: {es01}")
    mon = rep["monitor"]
    expect(mon["received"].get("hpp/grid_frequency", 0) > 100 and mon["received"].get("hpp/asset_reference/3001", 0) > 10,
           f"the monitor identity reads the plant (so the transport works under security): {mon}")
    # Control: the same without --secure lets the stranger in.
    out, p, rep = secured_or_plain_run(args, "plain_rt", 202, [], None)
    anon = rep["anonymous"]
    expect(anon["received"].get("hpp/grid_frequency", 0) > 100,
           f"control: without --secure the stranger reads the grid frequency: {anon['received']}")
    written, received = asset_references(out)
    expect(received > written + 50,
           f"control: without --secure the forged references reach es01 (the plants wrote {written}, the assets "
           f"received {received})")


def case_foreign(args):
    stranger = subprocess.Popen([os.path.join(args.bin, "dds_outsider"), "--domain", "203", "--partition", "hpp-run-*",
                                 "--listen-s", "60", "--forge-asset-reference", "3001", "--forge-p-mw", "-1.0", "--junk"],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    rt.wait_for_line(stranger, "ready", 60)
    out = os.path.join(args.work, "foreign")
    t0 = time.monotonic()
    p = launch(args, out, ["--set", "duration_s=60", "--set", "events=[{at_s: 10, kind: load_step, pu: 0.05}]",
                           "--domain", "203"], timeout=300)
    wall = time.monotonic() - t0
    rep = report(stranger)
    expect(os.path.isfile(os.path.join(out, "summary.json")), f"the run wrote its summary ({p.stderr.strip()[-300:]})")
    s = rt.summary(out)
    expect(rep["written"] > 0, f"the stranger wrote {rep['written']} samples")
    expect(p.returncode == 0 and s["complete"], f"the run completes despite the stranger ({p.returncode}: {p.stderr.strip()[-300:]})")
    expect(wall < 120, f"and on time: {wall:.1f} s wall for 60 s of lockstep (a clean run takes about 10 s here)")
    rejected = s["rejected_samples"].get("hpp/asset_reference", 0)
    expect(rejected > 0, f"the stranger's NaN, unknown-key and past-the-end samples are rejected and counted ({rejected})")
    with open(os.path.join(out, "logs", "es01.log")) as f:
        log = f.read()
    expect("a key no expected producer has" in log, "and logged by es01 (the unknown key at least; NaN and stale stamps "
           "are rejected as non-finite or as replays, whichever check comes first)")


def case_identical(args):
    ks = init_keystore(args)
    extra = ["--set", "duration_s=40", "--set", "events=[{at_s: 10, kind: load_step, pu: 0.05}]"]
    runs = []
    for name, more in (("plain", []), ("secure", ["--secure", ks])):
        out = os.path.join(args.work, name)
        p = launch(args, out, extra + more)
        expect(p.returncode == 0 and rt.summary(out)["complete"],
               f"{name}: lockstep run complete ({p.returncode}: {p.stderr.strip()[-400:]})")
        runs.append(out)
    expect(rt.summary(runs[1]).get("secure") is True, "the secured run says so in summary.json")
    scheds = [rt.summary(r).get("scheduler") for r in runs]
    expect(scheds == ["SCHED_BATCH", "SCHED_OTHER"], f"plain lockstep on SCHED_BATCH, secured on the normal scheduler: {scheds}")
    diffs = rt.compare_records(runs[0], runs[1])
    expect(diffs == [], f"secured and plain lockstep records identical (wall_ aside): {diffs[:3]}")


if __name__ == "__main__":
    rt.run_case(globals(), "security_")
