#!/usr/bin/env python3
"""The second hostile-clients campaign's requests against a cbtreq it starts on 127.0.0.1 with
the default limits (loopback only, bounded: each request once, slow readers 40 s at most), and
the service's peak resident memory (VmHWM) after each. Prints one line per request and the
peak; exits 1 when a request is answered 5xx other than an honest 503, or the peak passes
600 MB (issue 31's bound for the compose deployment's 1 GiB).

  hostile_rss.py CBTREQ_BIN
"""
import gzip
import json
import socket
import subprocess
import sys
import time


def post(port, path, body, ctype="application/json", headers=b"", read=True):
    s = socket.create_connection(("127.0.0.1", port))
    s.sendall(b"POST %s HTTP/1.1\r\nHost: t\r\nContent-Type: %s\r\nContent-Length: %d\r\nConnection: close\r\n%s\r\n"
              % (path.encode(), ctype.encode(), len(body), headers) + body)
    if not read:
        return s
    parts = []
    s.settimeout(120)
    while True:
        chunk = s.recv(1 << 16)
        if not chunk:
            break
        parts.append(chunk)
    s.close()
    out = b"".join(parts)
    return int(out.split(b" ", 2)[1]), len(out)


def peak_mb(pid):
    with open("/proc/%d/status" % pid) as f:
        for line in f:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024
    return 0


def campaign():
    nested = ['<root BTCPP_format="4" main_tree_to_execute="Main">']
    nested += ['<BehaviorTree ID="D%d"><Inverter><SubTree ID="D%d"/></Inverter></BehaviorTree>' % (i, i + 1)
               for i in range(900)]
    nested += ['<BehaviorTree ID="D900"><AlwaysSuccess/></BehaviorTree><BehaviorTree ID="Main"><Sequence>']
    nested += ['<SubTree ID="D0"/>'] * 100 + ["</Sequence></BehaviorTree></root>"]
    nested = "".join(nested).encode()
    chain = ('{"tree": ' + '{"type": "sequence", "children": [' * 999 +
             ",".join(['{"type": "condition", "condition": "x"}'] * 5000) + "]}" * 999 + "}").encode()
    name = "n" * 900_000
    runs = ('{"tree": {"type": "sequence", "name": "%s", "children": [' % name +
            ",".join('{"type": "fallback", "children": [{"type": "condition", "condition": "a%d"},'
                     ' {"type": "condition", "condition": "!a%d"}]}' % (i, i) for i in range(8)) +
            ']}, "options": {"semantics": "execution", "max_witnesses": 1000, "explain": true}}').encode()
    include = "<root><!--" + "x" * 1_000_000 + "--></root>"
    includes = json.dumps({"btcpp_xml": '<root main_tree_to_execute="Main">' + '<include path="big.xml"/>' * 64 +
                           '<BehaviorTree ID="Main"><AlwaysSuccess/></BehaviorTree></root>',
                           "btcpp_includes": {"big.xml": include}}).encode()
    leaf = "<Inverter>" * 9 + "<AlwaysSuccess/>" + "</Inverter>" * 9
    wide = ('<root BTCPP_format="4" main_tree_to_execute="Main"><BehaviorTree ID="Leaf">' + leaf +
            '</BehaviorTree><BehaviorTree ID="Block"><Sequence>' + '<SubTree ID="Leaf"/>' * 50 +
            '</Sequence></BehaviorTree><BehaviorTree ID="Main"><Sequence>' + '<SubTree ID="Block"/>' * 100 +
            "</Sequence></BehaviorTree></root>").encode()
    return [
        ("/validate, 80 KB XML of nested subtrees", "/validate", nested, "application/xml", b""),
        ("/validate, the same gzip-compressed", "/validate", gzip.compress(nested), "application/xml",
         b"Content-Encoding: gzip\r\n"),
        ("/requirements?explain, a 250 KB JSON chain", "/requirements?explain=true", chain, "application/json", b""),
        ("/validate, the same chain", "/validate", chain, "application/json", b""),
        ("/requirements, 256 runs naming a 900 KB name", "/requirements", runs, "application/json", b""),
        ("/requirements, one 1 MB include named 64 times", "/requirements", includes, "application/json", b""),
        ("/requirements, a gzip bomb of 50 MB", "/requirements", gzip.compress(b" " * (50 << 20)), "application/json",
         b"Content-Encoding: gzip\r\n"),
        ("/validate, a 16 MB reply (read at once)", "/validate", wide, "application/xml", b""),
    ], wide


def main():
    binary = sys.argv[1]
    server = subprocess.Popen([binary, "serve", "--port", "18181", "--log-level", "warn"])
    try:
        for _ in range(100):
            try:
                socket.create_connection(("127.0.0.1", 18181)).close()
                break
            except OSError:
                time.sleep(0.05)
        failed = False
        requests, wide = campaign()
        for what, path, body, ctype, headers in requests:
            start = time.time()
            status, size = post(18181, path, body, ctype, headers)
            failed |= status >= 500 and status != 503
            print("%-50s %d, %9d bytes, %5.2f s, peak RSS %6.1f MB"
                  % (what, status, size, time.time() - start, peak_mb(server.pid)))
        # 8 slow readers of the 16 MB reply at once: never read, given up at the reply deadline
        start = time.time()
        readers = [post(18181, "/validate", wide, "application/xml", read=False) for _ in range(8)]
        time.sleep(35)
        probe = socket.create_connection(("127.0.0.1", 18181))
        probe.sendall(b"GET /livez HTTP/1.1\r\nHost: t\r\nConnection: close\r\n\r\n")
        live = probe.recv(100).split(b" ")[1].decode()
        for r in readers:
            r.close()
        print("%-50s /livez %s after %4.1f s, peak RSS %6.1f MB"
              % ("8 readers of the 16 MB reply that never read", live, time.time() - start, peak_mb(server.pid)))
        peak = peak_mb(server.pid)
        print("peak RSS of the service: %.1f MB (bound 600 MB)" % peak)
        return 1 if failed or peak > 600 or live != "200" else 0
    finally:
        server.terminate()
        server.wait(timeout=30)


if __name__ == "__main__":
    sys.exit(main())
