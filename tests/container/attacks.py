#!/usr/bin/env python3
"""Replays the framing attacks of the hostile-clients issue (part 4) against a cbtreq address,
normally the proxy of the compose deployment, and checks the answer to each. Loopback only.

usage: attacks.py HOST PORT     exit 0 when every check passed, 1 otherwise
"""
import re
import socket
import sys
import time

HOST, PORT = sys.argv[1], int(sys.argv[2])
HIDDEN = b"GET /version HTTP/1.1\r\nHost: t\r\n\r\n"
LIVEZ = b"GET /livez HTTP/1.1\r\nHost: t\r\n\r\n"
failures = []


def talk(data, quiet=2.0, chunks=None, gap=0.0):
    """Sends data (or the chunks, gap seconds apart), returns (bytes received, seconds taken)."""
    s = socket.create_connection((HOST, PORT), timeout=5)
    started = time.monotonic()
    try:
        for part in chunks or [data]:
            s.sendall(part)
            if gap:
                time.sleep(gap)
    except OSError:
        pass
    s.settimeout(quiet)
    out = b""
    try:
        while True:
            b = s.recv(65536)
            if not b:
                break
            out += b
    except (socket.timeout, ConnectionResetError):
        pass
    s.close()
    return out, time.monotonic() - started


def statuses(out):
    return [int(m) for m in re.findall(rb"HTTP/1\.1 (\d{3}) ", out)]


def check(name, ok, detail):
    print(("ok   " if ok else "FAIL ") + name + ("" if ok else ": " + detail))
    if not ok:
        failures.append(name)


def post(path, body, extra=b""):
    return (b"POST " + path + b" HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\nContent-Length: "
            + str(len(body)).encode() + b"\r\n" + extra + b"\r\n" + body)


out, _ = talk(b"POST /requirements HTTP/1.1\r\nHost: t\r\nContent-Type: text/plain\r\nContent-Length: "
              + str(len(HIDDEN)).encode() + b"\r\n\r\n" + HIDDEN)
check("415 body is not a request", statuses(out) == [415], repr(statuses(out)))

big = HIDDEN + b" " * (2 << 20)
out, _ = talk(b"POST /requirements HTTP/1.1\r\nHost: t\r\nContent-Length: " + str(len(big)).encode()
              + b"\r\n\r\n" + HIDDEN)
check("413 body is not a request", statuses(out) == [413], repr(statuses(out)))

out, _ = talk(b"POST /validate HTTP/1.1\r\nHost: t\r\nContent-Length: 5\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n" + HIDDEN)
check("Content-Length with Transfer-Encoding refused", statuses(out) == [400], repr(statuses(out)))

out, _ = talk(b"POST /validate HTTP/1.1\r\nHost: t\r\nContent-Length: 2\r\nContent-Length: 40\r\n\r\n{}" + HIDDEN)
check("two Content-Lengths refused", statuses(out) == [400], repr(statuses(out)))

out, _ = talk(LIVEZ * 5 + HIDDEN, quiet=1.0)
check("6 pipelined requests, 6 replies", statuses(out) == [200] * 6, repr(statuses(out)))

flood = b"GET /livez HTTP/1.1\r\nHost: t\r\n" + b"".join(b"X-Pad-%d: " % i + b"a" * 8000 + b"\r\n" for i in range(200)) + b"\r\n"
out, _ = talk(flood)
check("1.6 MB of headers refused", len(statuses(out)) == 1 and statuses(out)[0] in (400, 431, 494), repr(statuses(out)))

ranges = b"bytes=" + b",".join(b"0-" for _ in range(1199))
out, _ = talk(b"GET /openapi.json HTTP/1.1\r\nHost: t\r\nRange: " + ranges + b"\r\nConnection: close\r\n\r\n")
check("many ranges do not multiply the reply", statuses(out) == [200] and b"multipart/byteranges" not in out
      and len(out) < 200000, "%r, %d bytes" % (statuses(out), len(out)))

head = b"GET /livez HTTP/1.1\r\nHost: t\r\nX-Slow: " + b"a" * 40
out, took = talk(None, quiet=15, chunks=[head[i:i + 1] for i in range(len(head))], gap=0.5)
check("slowloris headers cut off", b"HTTP/1.1 200" not in out and took < 25, "%r after %.1f s" % (statuses(out), took))

body = open(sys.argv[3], "rb").read() if len(sys.argv) > 3 else b'{"tree": {"type": "condition", "condition": "x"}}'
out, _ = talk(post(b"/requirements", body))
check("a valid document still answered", statuses(out) == [200], repr(statuses(out)))

sys.exit(1 if failures else 0)
