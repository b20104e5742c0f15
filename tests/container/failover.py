#!/usr/bin/env python3
"""A bounded load through the proxy of a deployment with several cbtreq replicas, one of them
killed in the middle: no request may be lost. Loopback only.

usage: failover.py HOST PORT KILL_COMMAND DOC...

Each DOC (a request document) is answered once before the load, its answer the reference; an
examples/X.json with an X.expected.json beside it must also give the expected requirements.
Each DOC also comes with "engine": "qe" (a solve in a child process, tens of milliseconds,
so that requests are in flight when the replica dies), which must give the same answer.
THREADS clients post the documents in turn; once MIN_BEFORE are answered, KILL_COMMAND runs
(a shell command: `docker kill` of one replica), and the load goes on for AFTER_S seconds
after it returned (past the proxy's 5 s fail_timeout, so the dead replica is tried again),
MAX_REQUESTS at most. Every response must be a 200 with the reference requirements. Exit 0
when all were, 1 otherwise; one summary line.
"""
import http.client
import json
import os
import subprocess
import sys
import threading
import time

HOST, PORT, KILL = sys.argv[1], int(sys.argv[2]), sys.argv[3]
DOCS = sys.argv[4:]
THREADS, MIN_BEFORE, AFTER_S, MAX_REQUESTS = 8, 160, 6.0, 20000


def post(conn, body):
    conn.request("POST", "/requirements", body=body, headers={"Content-Type": "application/json"})
    r = conn.getresponse()
    return r.status, r.read()


def requirements_of(raw):
    return json.loads(raw)["requirements"]


def answer(body, what):
    conn = http.client.HTTPConnection(HOST, PORT, timeout=30)
    status, raw = post(conn, body)
    conn.close()
    if status != 200:
        sys.exit("failover: %s answered %d before the load: %s" % (what, status, raw[:300]))
    return requirements_of(raw)


names, bodies, reference = [], [], []
for path in DOCS:
    body = open(path, "rb").read()
    got = answer(body, path)
    expected = path[:-len(".json")] + ".expected.json"
    if os.path.exists(expected) and json.load(open(expected))["requirements"] != got:
        sys.exit("failover: %s is not answered as %s says" % (path, expected))
    doc = json.loads(body)
    doc.setdefault("options", {})["engine"] = "qe"
    qe = json.dumps(doc).encode()
    if doc["options"].get("semantics") != "compare":  # compare runs both semantics' own engines
        if answer(qe, path + " with qe") != got:
            sys.exit("failover: %s with qe is not answered as without" % path)
        names.append(path + " (qe)")
        bodies.append(qe)
        reference.append(got)
    names.append(path)
    bodies.append(body)
    reference.append(got)

lock = threading.Lock()
state = {"next": 0, "done": 0, "killed_at": None, "stop_at": None, "failures": []}


def client():
    conn = http.client.HTTPConnection(HOST, PORT, timeout=30)
    while True:
        with lock:
            k = state["next"]
            over = state["stop_at"] is not None and time.monotonic() >= state["stop_at"]
            if over or k >= MAX_REQUESTS:
                break
            state["next"] += 1
            kill = state["done"] >= MIN_BEFORE and state["killed_at"] is None
            if kill:
                state["killed_at"] = state["done"]
        if kill:
            subprocess.run(KILL, shell=True, check=True, stdout=subprocess.DEVNULL, timeout=30)
            with lock:
                state["stop_at"] = time.monotonic() + AFTER_S
        i = k % len(bodies)
        try:
            status, raw = post(conn, bodies[i])
            ok = status == 200 and requirements_of(raw) == reference[i]
            problem = "" if ok else "request %d (%s): %d %s" % (k, names[i], status, raw[:200])
        except (OSError, http.client.HTTPException, ValueError) as e:
            conn.close()
            conn = http.client.HTTPConnection(HOST, PORT, timeout=30)
            problem = "request %d (%s): %s" % (k, names[i], e)
        with lock:
            state["done"] += 1
            if problem:
                state["failures"].append(problem)
    conn.close()


started = time.monotonic()
workers = [threading.Thread(target=client) for _ in range(THREADS)]
for w in workers:
    w.start()
for w in workers:
    w.join()
took = time.monotonic() - started
print("failover: %d requests of %d documents from %d clients in %.1f s, a replica killed after %s answers, "
      "%d failed" % (state["done"], len(bodies), THREADS, took, state["killed_at"], len(state["failures"])))
for f in state["failures"][:10]:
    print("  " + f)
sys.exit(1 if state["failures"] or state["stop_at"] is None else 0)
