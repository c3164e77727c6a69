#!/usr/bin/env python3
"""GET /health with a new connection each, over plain HTTP and over TLS, back to back.

Starts two servers of the given binary on 127.0.0.1 (one plain, one with --cert/--key: a
P-256 self-signed certificate made with the openssl command in a temporary folder), then
runs --rounds rounds of --requests requests to each, alternating, and prints per round
the medians of connect (TCP, plus the handshake for TLS), first reply byte after the
request, and the whole exchange, in ms. python3 standard library only, plus openssl.

  python3 bench/tls_latency.py --cli build/release/auvplan
"""

import argparse
import os
import signal
import socket
import ssl
import statistics
import subprocess
import tempfile
import time


def start(cli, folder, name, extra):
    proc = subprocess.Popen([cli, "serve", "--db", os.path.join(folder, name + ".db"),
                             "--port", "0"] + extra, stdout=subprocess.PIPE, text=True)
    line = proc.stdout.readline()  # "auvplan serve: listening on http(s)://HOST:PORT (db ...)"
    return proc, int(line.rsplit(":", 1)[1].split()[0])


def one(port, context):
    t0 = time.perf_counter()
    s = socket.create_connection(("127.0.0.1", port))
    s.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
    if context is not None:
        s = context.wrap_socket(s, server_hostname="localhost")
    t1 = time.perf_counter()
    s.sendall(b"GET /health HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n")
    data = s.recv(4096)
    t2 = time.perf_counter()
    if not data.startswith(b"HTTP/1.1 200"):
        raise SystemExit("unexpected reply: %r" % data[:80])
    while data:
        data = s.recv(4096)
    s.close()
    t3 = time.perf_counter()
    return (t1 - t0) * 1e3, (t2 - t1) * 1e3, (t3 - t0) * 1e3


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cli", required=True)
    ap.add_argument("--requests", type=int, default=20)
    ap.add_argument("--rounds", type=int, default=5)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        cert, key = os.path.join(folder, "cert.pem"), os.path.join(folder, "key.pem")
        old = os.umask(0o077)
        subprocess.run(["openssl", "req", "-x509", "-newkey", "ec", "-pkeyopt",
                        "ec_paramgen_curve:P-256", "-nodes", "-days", "1", "-subj", "/CN=localhost",
                        "-keyout", key, "-out", cert], check=True, capture_output=True)
        os.umask(old)
        plain, plain_port = start(args.cli, folder, "plain", [])
        tls, tls_port = start(args.cli, folder, "tls", ["--cert", cert, "--key", key])
        context = ssl.create_default_context(cafile=cert)
        context.check_hostname = False  # the same certificate, verified as a trust anchor
        try:
            for r in range(args.rounds):
                runs = {"plain": [], "tls": []}
                for _ in range(args.requests):
                    runs["plain"].append(one(plain_port, None))
                    runs["tls"].append(one(tls_port, context))
                for name, got in runs.items():
                    print("round %d %-5s connect %.2f  first byte %.2f  total %.2f ms" % (
                        r + 1, name, *(statistics.median(x[i] for x in got) for i in range(3))))
        finally:
            for proc in (plain, tls):
                proc.send_signal(signal.SIGTERM)
                proc.wait(timeout=10)


if __name__ == "__main__":
    main()
