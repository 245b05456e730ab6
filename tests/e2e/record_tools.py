"""Helpers shared by the end-to-end tests: read a run's record, compare two records, check and
report, and the common command line (--bin --launch --work --case) of the test scripts."""
import argparse
import csv
import gzip
import json
import os
import select
import shutil
import time


def record_file(run_dir, topic):
    """Path of a topic's record file: record/<topic>.csv.gz (the default) or record/<topic>.csv."""
    base = os.path.join(run_dir, "record", topic + ".csv")
    return base + ".gz" if os.path.exists(base + ".gz") else base


def open_text(path):
    """A record file opened as text, decoded when it is gzip-compressed."""
    if path.endswith(".gz"):
        return gzip.open(path, "rt", newline="")
    return open(path, newline="")


def read_topic(run_dir, topic):
    """Rows of record/<topic>.csv[.gz] as a list of dicts with float values (id, seq as int)."""
    out = []
    with open_text(record_file(run_dir, topic)) as f:
        for row in csv.DictReader(f):
            r = {}
            for k, v in row.items():
                if k in ("id", "seq", "stamp_ns"):
                    r[k] = int(v)
                else:
                    try:
                        r[k] = float(v)
                    except ValueError:
                        r[k] = v
            out.append(r)
    return out


def summary(run_dir):
    with open(os.path.join(run_dir, "summary.json")) as f:
        return json.load(f)


def stripped_lines(path):
    """Lines of a CSV (plain or .gz) with every column whose name starts with wall_ removed."""
    with open_text(path) as f:
        rows = list(csv.reader(f))
    keep = [i for i, name in enumerate(rows[0]) if not name.startswith("wall_")]
    return [",".join(row[i] for i in keep) for row in rows]


def _record_files(record_dir):
    """{topic: file name} of a record folder (.csv or .csv.gz)."""
    out = {}
    for name in os.listdir(record_dir):
        for ext in (".csv.gz", ".csv"):
            if name.endswith(ext):
                out[name[: -len(ext)]] = name
                break
    return out


def compare_records(run_a, run_b):
    """Returns a list of differences (empty when the decoded records are identical apart from
    wall_ columns; a compressed and a plain record of the same rows are identical)."""
    diffs = []
    dir_a, dir_b = os.path.join(run_a, "record"), os.path.join(run_b, "record")
    files_a, files_b = _record_files(dir_a), _record_files(dir_b)
    for topic in sorted(set(files_a) | set(files_b)):
        if topic not in files_a or topic not in files_b:
            diffs.append(f"{topic}: only in one run")
            continue
        name = files_a[topic]
        la = stripped_lines(os.path.join(dir_a, files_a[topic]))
        lb = stripped_lines(os.path.join(dir_b, files_b[topic]))
        if la == lb:
            continue
        if len(la) != len(lb):
            diffs.append(f"{name}: {len(la)} vs {len(lb)} lines")
            continue
        first = next(i for i in range(len(la)) if la[i] != lb[i])
        diffs.append(f"{name}: first difference at line {first + 1}: {la[first][:120]} | {lb[first][:120]}")
    return diffs


def expect(cond, what):
    """Fails the case with `what` unless cond; prints it otherwise."""
    if not cond:
        raise AssertionError(what)
    print("ok:", what)


def wait_until(ready, timeout_s, what, every_s=0.2):
    """Calls ready() every `every_s` until it returns something true, and returns that; fails
    naming `what` once timeout_s has passed."""
    end = time.monotonic() + timeout_s
    while True:
        value = ready()
        if value:
            return value
        if time.monotonic() >= end:
            raise AssertionError(f"{what} within {timeout_s} s")
        time.sleep(every_s)


def wait_for_line(proc, text, timeout_s):
    """Reads proc's stdout pipe until a line contains `text` (a ready line instead of a fixed
    sleep); returns the lines read. Reads the pipe's descriptor directly, so nothing is held in a
    Python buffer that select cannot see; the rest of the output stays in the pipe for
    communicate(). Fails naming what it saw if the process ends or timeout_s passes first."""
    fd = proc.stdout.fileno()
    data = b""
    end = time.monotonic() + timeout_s
    while True:
        lines = data.decode(errors="replace").splitlines()
        if any(text in line for line in lines):
            return lines
        left = end - time.monotonic()
        if left <= 0:
            raise AssertionError(f"no line with {text!r} within {timeout_s} s: {lines[-5:]}")
        ready, _, _ = select.select([fd], [], [], left)
        if ready:
            chunk = os.read(fd, 65536)
            if not chunk:
                raise AssertionError(f"the process ended (exit {proc.wait()}) before a line with {text!r}: {lines[-5:]}")
            data += chunk


def run_case(cases, work_prefix=""):
    """Command line of the e2e scripts: runs cases["case_" + --case] with args whose bin, launch
    and work (a fresh folder work/<prefix><case>) are absolute paths."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--launch", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--case", required=True)
    args = ap.parse_args()
    args.work = os.path.join(os.path.abspath(args.work), work_prefix + args.case)
    args.bin, args.launch = os.path.abspath(args.bin), os.path.abspath(args.launch)
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    cases["case_" + args.case](args)
