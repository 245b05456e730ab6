"""Two Linux network namespaces joined by a veth pair, for split runs without a second machine
(issue #15). Needs root and `ip`; no traffic leaves the machine (the pair is joined to nothing
else, private addresses 10.211.0.1/24 and 10.211.0.2/24, a multicast route for DDS discovery).

    with NetnsPair() as pair:          # raises NetnsUnavailable when namespaces cannot be made
        subprocess.run(pair.wrap("a", ["hpp_launch", ...]))

Namespaces are named hpp15-<pid>-a/-b and removed on exit (also after an exception); leftovers
of a process that no longer runs are removed when a new pair is made."""
import os
import re
import shutil
import subprocess

ADDRESSES = {"a": "10.211.0.1", "b": "10.211.0.2"}


class NetnsUnavailable(Exception):
    pass


def _ip(*args, check=True):
    return subprocess.run(["ip"] + list(args), capture_output=True, text=True, check=check)


def _remove_stale():
    """Namespaces hpp15-<pid>-* of processes that are gone (a killed test)."""
    out = _ip("netns", "list", check=False).stdout
    for name in re.findall(r"^(hpp15-(\d+)-[ab])\b", out, re.M):
        if not os.path.exists(f"/proc/{name[1]}"):
            _ip("netns", "del", name[0], check=False)


class NetnsPair:
    def __init__(self):
        self.tag = str(os.getpid())
        self.ns = {s: f"hpp15-{self.tag}-{s}" for s in "ab"}
        self.dev = {s: f"h15{s}{int(self.tag) % 100000}" for s in "ab"}  # <= 15 characters
        self.made = []

    def __enter__(self):
        if os.geteuid() != 0:
            raise NetnsUnavailable("network namespaces need root (running as uid %d)" % os.geteuid())
        if shutil.which("ip") is None:
            raise NetnsUnavailable("the `ip` command (iproute2) is missing")
        _remove_stale()
        try:
            for s in "ab":
                r = _ip("netns", "add", self.ns[s], check=False)
                if r.returncode != 0:
                    raise NetnsUnavailable(f"ip netns add {self.ns[s]} failed: {r.stderr.strip()}")
                self.made.append(self.ns[s])
            r = _ip("link", "add", self.dev["a"], "type", "veth", "peer", "name", self.dev["b"], check=False)
            if r.returncode != 0:
                raise NetnsUnavailable(f"ip link add ... type veth failed: {r.stderr.strip()}")
            for s in "ab":
                ns, dev = self.ns[s], self.dev[s]
                _ip("link", "set", dev, "netns", ns)
                _ip("-n", ns, "addr", "add", ADDRESSES[s] + "/24", "dev", dev)
                _ip("-n", ns, "link", "set", "lo", "up")
                _ip("-n", ns, "link", "set", dev, "multicast", "on", "up")
                # DDS discovery multicasts to 239.255.0.1: route it over the pair.
                _ip("-n", ns, "route", "add", "224.0.0.0/4", "dev", dev)
            # The pair is up once each side reaches the other.
            r = subprocess.run(self.wrap("a", ["ping", "-c", "1", "-W", "2", ADDRESSES["b"]]), capture_output=True,
                               text=True) if shutil.which("ping") else None
            if r is not None and r.returncode != 0:
                raise NetnsUnavailable(f"10.211.0.1 cannot reach 10.211.0.2 over the veth pair: {r.stdout}{r.stderr}")
        except BaseException:
            self.close()
            raise
        return self

    def wrap(self, side, cmd):
        return ["ip", "netns", "exec", self.ns[side]] + list(cmd)

    def rx_bytes(self, side):
        """Bytes received so far by this side's end of the pair (its kernel counter)."""
        r = _ip("-n", self.ns[side], "-s", "-j", "link", "show", "dev", self.dev[side])
        import json
        return json.loads(r.stdout)[0]["stats64"]["rx"]["bytes"]

    def close(self):
        for ns in self.made:
            _ip("netns", "del", ns, check=False)  # removes the veth end inside it, and so the pair
        self.made = []

    def __exit__(self, *exc):
        self.close()
        return False
