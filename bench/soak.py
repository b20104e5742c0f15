#!/usr/bin/env python3
"""Soak and mixed-load runs against a cbtreq it starts itself on 127.0.0.1 (loopback only,
bounded in time). Prints one summary line per check and exits 1 when a check fails.

  soak.py CBTREQ_BIN soak   [--minutes M]   valid solves of both engines checked against the
        examples' expected answers, malformed bodies, slow (slowloris) and idle clients, all
        at once; checks: every valid request answered correctly, no 5xx but honest 504s, RSS
        bounded and back near idle after the load, /livez answering every second.
  soak.py CBTREQ_BIN qe-mix [--minutes M]   the mixed load of the hostile-clients issue: 4
        clients post the paper example with engine qe and a 5 s budget, 4 clients post a
        heavier allsat document (a chain of 12 fallbacks, 4,096 cubes: the issue's load used
        one that needed Z3 enumeration, which no document within the default limits reaches
        any more), on 8 solver threads; counts qe requests not answered 200, and compares
        allsat latency alone with allsat latency beside the qe load. On a machine with fewer
        cores than busy clients, allsat beside any load is slower by the CPU it shares; what qe
        must not add is anything beyond that (the forked children's page-table copies and lock
        waits did: 33-118 s). So the server runs on CPU 0 and each qe child is moved to CPU 1
        as soon as it appears (checked every 2 ms): allsat has CPU 0 to itself in both phases,
        and the check is allsat's median beside qe within 10% of alone. Needs 2 CPUs.
"""
import argparse
import http.client
import json
import os
import random
import socket
import subprocess
import sys
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def rss_mb(pid):
    with open("/proc/%d/status" % pid) as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return 0.0


class Server:
    def __init__(self, binary, threads, cpus=None):
        self.port = free_port()
        self.log = open("/tmp/cbtreq-soak-%d.log" % self.port, "w")
        pin = (lambda: os.sched_setaffinity(0, cpus)) if cpus else None
        self.proc = subprocess.Popen([binary, "serve", "--port", str(self.port), "--threads", str(threads),
                                      "--queue", "64", "--log-level", "warn"], stdout=self.log, stderr=self.log,
                                     preexec_fn=pin)
        for _ in range(100):
            if self.get("/livez", timeout=1)[0] == 200:
                return
            time.sleep(0.1)
        raise SystemExit("cbtreq did not come up")

    def request(self, method, path, body=None, timeout=30, headers=None):
        try:
            c = http.client.HTTPConnection("127.0.0.1", self.port, timeout=timeout)
            h = {"Content-Type": "application/json"}
            h.update(headers or {})
            c.request(method, path, body=body, headers=h)
            r = c.getresponse()
            data = r.read()
            c.close()
            return r.status, data
        except (OSError, http.client.HTTPException) as e:
            return -1, str(e).encode()

    def get(self, path, timeout=5):
        return self.request("GET", path, timeout=timeout)

    def post(self, path, body, timeout=30):
        return self.request("POST", path, body, timeout)

    def stop(self):
        self.proc.terminate()
        code = self.proc.wait(timeout=60)
        self.log.close()
        return code


def examples():
    out = []
    for name in sorted(os.listdir(os.path.join(ROOT, "examples"))):
        if not name.endswith(".json") or name.endswith(".expected.json"):
            continue
        expected = os.path.join(ROOT, "examples", name[:-5] + ".expected.json")
        if os.path.exists(expected):
            out.append((open(os.path.join(ROOT, "examples", name), "rb").read(),
                        json.load(open(expected))["requirements"]))
    return out


def chain(k, timeout_ms, engine="allsat"):
    children = [{"type": "fallback", "children": [{"type": "condition", "condition": "a%d" % i},
                                                  {"type": "condition", "condition": "b%d" % i}]} for i in range(k)]
    return json.dumps({"tree": {"type": "sequence", "children": children},
                       "options": {"engine": engine, "timeout_ms": timeout_ms, "max_cubes": 100000}}).encode()


def with_engine(body, engine, timeout_ms):
    doc = json.loads(body)
    doc.setdefault("options", {}).update({"engine": engine, "timeout_ms": timeout_ms})
    return json.dumps(doc).encode()


class Tally:
    def __init__(self):
        self.lock = threading.Lock()
        self.counts = {}
        self.failures = []
        self.latencies = {}

    def add(self, kind, status, seconds=None, failure=None):
        with self.lock:
            self.counts[(kind, status)] = self.counts.get((kind, status), 0) + 1
            if seconds is not None:
                self.latencies.setdefault(kind, []).append(seconds)
            if failure and len(self.failures) < 20:
                self.failures.append(failure)


def run_for(seconds, workers):
    stop = time.monotonic() + seconds
    threads = [threading.Thread(target=w, args=(stop,)) for w in workers]
    for t in threads:
        t.start()
    for t in threads:
        t.join()


def soak(args):
    srv = Server(args.binary, 2)
    idle_rss = rss_mb(srv.proc.pid)
    tally = Tally()
    docs = examples()
    malformed = [b"{", b'{"tree": 1}', b"\xff\xfe{\x00}\x00", b'{"tree": {"type": "condition", "condition": "x"}}\x00zz',
                 b'{"options": {"timeout_ms": 1e400}, "tree": {"type": "condition", "condition": "x"}}']
    peak = [idle_rss]
    livez_misses = [0]

    def valid(stop):
        rnd = random.Random(threading.get_ident())
        while time.monotonic() < stop:
            body, want = rnd.choice(docs)
            engine = rnd.choice(["allsat", "allsat", "qe"])
            status, data = srv.post("/requirements", with_engine(body, engine, 10000))
            ok = status == 200 and json.loads(data)["requirements"] == want
            tally.add("valid-" + engine, status, failure=None if ok else "valid %s: %d %s" % (engine, status, data[:200]))
            if not ok:
                tally.add("wrong", status)

    def slow_solves(stop):
        while time.monotonic() < stop:
            status, data = srv.post("/requirements", chain(15, 300))
            tally.add("budget", status, failure=None if status in (200, 504) else "budget: %d %s" % (status, data[:200]))

    def bad(stop):
        rnd = random.Random(7)
        while time.monotonic() < stop:
            status, data = srv.post(rnd.choice(["/requirements", "/validate", "/encode"]), rnd.choice(malformed))
            tally.add("malformed", status, failure=None if status == 400 else "malformed: %d %s" % (status, data[:200]))

    def slowloris(stop):
        while time.monotonic() < stop:
            try:
                s = socket.create_connection(("127.0.0.1", srv.port), timeout=10)
                for ch in b"GET /livez HTTP/1.1\r\nHost: t\r\nX-Slow: aaaaaaaaaaaaaaaaaaaa":
                    if time.monotonic() >= stop:
                        break
                    s.sendall(bytes([ch]))
                    time.sleep(1)
                s.close()
                tally.add("slowloris", 0)
            except OSError:
                tally.add("slowloris", -1)

    def idle(stop):
        while time.monotonic() < stop:
            socks = []
            for _ in range(20):
                try:
                    socks.append(socket.create_connection(("127.0.0.1", srv.port), timeout=5))
                except OSError:
                    pass
            time.sleep(3)
            for s in socks:
                s.close()
            tally.add("idle", 0)

    def watch(stop):
        while time.monotonic() < stop:
            status, _ = srv.get("/livez", timeout=2)
            if status != 200:
                livez_misses[0] += 1
            peak[0] = max(peak[0], rss_mb(srv.proc.pid))
            time.sleep(1)

    workers = [valid] * 4 + [slow_solves, bad] + [slowloris] * 8 + [idle] * 2 + [watch]
    run_for(args.minutes * 60, workers)
    time.sleep(10)
    after_rss = rss_mb(srv.proc.pid)
    code = srv.stop()
    five = sum(n for (kind, status), n in tally.counts.items() if status >= 500 and status != 504)
    print("soak: %.0f min; counts %s" % (args.minutes, json.dumps({"%s %d" % k: n for k, n in sorted(tally.counts.items())})))
    print("soak: RSS idle %.0f MB, peak %.0f MB, 10 s after the load %.0f MB" % (idle_rss, peak[0], after_rss))
    checks = [("every valid request answered correctly", tally.counts.get(("wrong", 200), 0) == 0 and
               not any(k[0] == "wrong" for k in tally.counts)),
              ("no 5xx but honest 504s", five == 0),
              ("/livez answered every second", livez_misses[0] == 0),
              ("RSS back within 100 MB of idle", after_rss - idle_rss < 100),
              ("exit 0 on SIGTERM", code == 0)]
    for name, ok in checks:
        print(("soak: ok   " if ok else "soak: FAIL ") + name)
    for f in tally.failures:
        print("  " + f)
    return all(ok for _, ok in checks)


def move_children(pid, cpus, stop):
    """Moves every child of process `pid` to `cpus` as soon as it shows up, until stop is set."""
    moved = set()
    while not stop.is_set():
        try:
            tasks = os.listdir("/proc/%d/task" % pid)
        except OSError:
            return
        for t in tasks:
            try:
                with open("/proc/%d/task/%s/children" % (pid, t)) as f:
                    children = [int(c) for c in f.read().split()]
            except OSError:
                continue
            for c in children:
                if c not in moved:
                    try:
                        os.sched_setaffinity(c, cpus)
                        moved.add(c)
                    except OSError:
                        pass
        time.sleep(0.002)


def qe_mix(args):
    if len(os.sched_getaffinity(0)) < 2:
        print("qe-mix: needs 2 CPUs")
        return False
    srv = Server(args.binary, 8, cpus={0})
    paper = open(os.path.join(ROOT, "examples", "paper.json"), "rb").read()
    qe_body = with_engine(paper, "qe", 5000)
    allsat_body = chain(12, 20000)
    stop_moving = threading.Event()
    mover = threading.Thread(target=move_children, args=(srv.proc.pid, {1}, stop_moving))
    mover.start()

    def client(tally, kind, body):
        def work(stop):
            while time.monotonic() < stop:
                t = time.monotonic()
                status, _ = srv.post("/requirements", body, timeout=120)
                tally.add(kind, status, time.monotonic() - t)
        return work

    alone = Tally()
    run_for(min(120, args.minutes * 60 / 4), [client(alone, "allsat", allsat_body)] * 4)
    mixed = Tally()
    run_for(args.minutes * 60, [client(mixed, "allsat", allsat_body)] * 4 + [client(mixed, "qe", qe_body)] * 4)
    stop_moving.set()
    mover.join()
    code = srv.stop()

    def p(lat, q):
        lat = sorted(lat)
        return lat[min(len(lat) - 1, int(q * len(lat)))] if lat else float("nan")

    qe_total = sum(n for (k, s), n in mixed.counts.items() if k == "qe")
    qe_bad = sum(n for (k, s), n in mixed.counts.items() if k == "qe" and s != 200)
    print("qe-mix: %.0f min: qe %d requests, %d not 200 (%s)" % (
        args.minutes, qe_total, qe_bad, {s: n for (k, s), n in mixed.counts.items() if k == "qe"}))
    for name, t in [("alone", alone), ("beside qe", mixed)]:
        lat = t.latencies.get("allsat", [])
        print("qe-mix: allsat %s: %d requests, median %.3f s, p95 %.3f s" % (name, len(lat), p(lat, 0.5), p(lat, 0.95)))
    a_alone, a_mixed = alone.latencies.get("allsat", []), mixed.latencies.get("allsat", [])
    ok = qe_bad == 0 and code == 0 and p(a_mixed, 0.5) <= 1.10 * p(a_alone, 0.5)
    print("qe-mix: " + ("ok" if ok else "FAIL") +
          " (0 qe requests not answered; allsat median beside qe within 10% of alone, CPU 0 to itself)")
    return ok


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("mode", choices=["soak", "qe-mix"])
    ap.add_argument("--minutes", type=float, default=10)
    args = ap.parse_args()
    ok = soak(args) if args.mode == "soak" else qe_mix(args)
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
