#!/usr/bin/env python3
"""The studio probed as an attacker would (issue 22). Starts `alankar studio` on a free
port (twice: without and with --designs) and checks, each by what comes back:

  files      a design naming [[sketch]] file = an absolute path, a relative one, one with
             '..', a FIFO and /dev/zero: refused at once, no line of the file quoted, the
             same words whether the file exists or not, memory not grown; with --designs,
             a sketch inside the folder builds and nothing outside it is read;
  origins    a foreign Host (a name rebound to 127.0.0.1), a foreign Origin, a text/plain
             body and a cross-site fetch: refused 403/415, nothing built;
  headers    the page's Content-Security-Policy, nosniff and frame-ancestors;
  slots      a client that goes away mid-build: its build holds its slot (GET
             /api/status) until its thread ends, and ends early (cancelled);
  sockets    1,100 idle connections (the studio's open files capped at a desktop's
             default 1024), then a real request answered; a request head never
             finished is closed by the server.

usage: studio_security.py [--binary target/release/alankar] [--only files origins …]
"""
import argparse
import http.client
import json
import os
import resource
import socket
import subprocess
import sys
import tempfile
import threading
import time

ap = argparse.ArgumentParser()
ap.add_argument("--binary", default="target/release/alankar")
ap.add_argument("--only", nargs="*", choices=["files", "origins", "headers", "slots", "sockets", "designs", "host"],
                help="run only these groups")
args = ap.parse_args()

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start(*extra, files=None):
    """A studio on a free port; `files` caps its open files, as a desktop's default 1024 does."""
    port = free_port()

    def limit():
        if files:
            resource.setrlimit(resource.RLIMIT_NOFILE, (files, resource.getrlimit(resource.RLIMIT_NOFILE)[1]))

    proc = subprocess.Popen([args.binary, "studio", "--port", str(port), *extra],
                            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, preexec_fn=limit)
    line = proc.stdout.readline()
    if f":{port}/" not in line:
        print(f"the studio did not start: {line!r}")
        sys.exit(1)
    return proc, port


def call(port, method, path, body=None, headers=None, host=None, timeout=60):
    """(status, headers, text) of one request; `host` overrides the Host header."""
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=timeout)
    c.putrequest(method, path, skip_host=True, skip_accept_encoding=True)
    c.putheader("Host", host or f"127.0.0.1:{port}")
    h = {"Content-Type": "application/json"} if body is not None else {}
    h.update(headers or {})
    data = body if isinstance(body, (bytes, type(None))) else json.dumps(body).encode()
    for k, v in h.items():
        c.putheader(k, v)
    if data is not None:
        c.putheader("Content-Length", str(len(data)))
    try:
        c.endheaders(data)
        r = c.getresponse()
        text = r.read().decode(errors="replace")
    except OSError as e:
        return None, {}, f"no answer: {e}"
    finally:
        c.close()
    return r.status, dict(r.getheaders()), text


def running(port):
    """Builds running, as GET /api/status says (-1 where it says nothing)."""
    try:
        return json.loads(call(port, "GET", "/api/status", timeout=10)[2])["builds"]["running"]
    except (KeyError, ValueError, TypeError):
        return -1


def rss_mb(pid):
    for line in open(f"/proc/{pid}/status"):
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return 0.0


reference = open("designs/bangle-hearts.toml").read()


def naming(path):
    """The reference bangle with a sketch unit read from `path` and used."""
    return (f'[[sketch]]\nname = "mine"\nfile = "{path}"\n\n'
            + reference.replace('name = "heart"', 'name = "mine"'))


SECRETS = ["root:", "/bin/bash", "/bin/sh", "daemon:", "nologin", "localhost"]


def leaks(text):
    return [s for s in SECRETS if s in text]



def files(port):
    """A design naming files it may not read."""
    fifo_dir = tempfile.mkdtemp(prefix="alankar-fifo-")
    fifo = os.path.join(fifo_dir, "sketch.toml")
    os.mkfifo(fifo)
    paths = {
        "an absolute path": "/etc/passwd",
        "a relative path": "etc/passwd",
        "a path with ..": "../../../../../../etc/passwd",
        "/etc/hosts": "/etc/hosts",
        "a FIFO": fifo,
        "/dev/zero": "/dev/zero",
        "/dev/stdin": "/dev/stdin",
    }
    before = rss_mb(proc.pid)
    answers = {}
    for what, path in paths.items():
        for endpoint, extra in [("/api/build", {}), ("/api/flat", {}),
                                ("/api/download", {"format": "toml"}), ("/api/gallery", {"count": 1})]:
            t = time.time()
            status, _, text = call(port, "POST", endpoint, {"design": naming(path), **extra}, timeout=20)
            s = time.time() - t
            answers[(what, endpoint)] = text
            check(status == 422 and not leaks(text) and s < 5,
                  f"files: {what} on {endpoint}: {status} in {s:.2f} s, nothing quoted: {text[:150]}")
    grown = rss_mb(proc.pid) - before
    check(grown < 50, f"files: memory grew {grown:.0f} MB over those requests (the server's RSS)")
    missing = answers[("an absolute path", "/api/build")].replace("/etc/passwd", "P")
    absent = call(port, "POST", "/api/build", {"design": naming("/etc/no-such-file")})[2].replace("/etc/no-such-file", "P")
    check(missing == absent, f"files: the same answer for a file that exists and one that does not: {absent[:160]}")
    # Two FIFOs at once used to block both workers: the server still answers.
    t = time.time()
    status, _, _ = call(port, "GET", "/api/meta", timeout=10)
    check(status == 200 and time.time() - t < 2, "files: the server still answers after FIFOs and devices")
    # A sketch sent with the design builds, under the name the design gives it.
    arch = open("designs/sketches/arch-window.toml").read()
    windows = open("designs/bangle-arch-windows.toml").read()
    status, _, text = call(port, "POST", "/api/build", {"design": windows, "sketches": {}})
    check(status == 422 and "send the sketch" in text, f"files: the arch-window bangle without its sketch is refused: {text[:160]}")
    status, _, text = call(port, "POST", "/api/build",
                           {"design": windows, "sketches": {"sketches/arch-window.toml": arch}})
    check(status == 200 and json.loads(text).get("report", {}).get("checks", {}).get("manifold"),
          f"files: the arch-window bangle with its sketch sent builds: {status}")



def origins(port):
    """Requests from other sites."""
    status, _, text = call(port, "POST", "/api/build", {"design": reference}, host=f"evil.example:{port}")
    check(status == 403 and "report" not in text, f"origins: a foreign Host (a rebound name): {status} {text[:100]}")
    status, _, text = call(port, "GET", "/api/meta", host=f"evil.example:{port}")
    check(status == 403 and "units" not in text, f"origins: a foreign Host on a GET: {status}")
    status, _, text = call(port, "POST", "/api/build", {"design": reference}, headers={"Origin": "http://evil.example"})
    check(status == 403 and "report" not in text, f"origins: a foreign Origin: {status} {text[:100]}")
    status, _, text = call(port, "POST", "/api/build", json.dumps({"design": reference}).encode(),
                           headers={"Content-Type": "text/plain"})
    check(status == 415 and "report" not in text, f"origins: a text/plain body (a no-cors POST): {status} {text[:100]}")
    status, _, text = call(port, "GET", "/api/meta", headers={"Sec-Fetch-Site": "cross-site", "Sec-Fetch-Mode": "no-cors"})
    check(status == 403, f"origins: a cross-site fetch: {status}")
    status, _, text = call(port, "POST", "/api/build", {"design": reference},
                           headers={"Origin": f"http://127.0.0.1:{port}", "Sec-Fetch-Site": "same-origin"})
    check(status == 200, f"origins: the page's own request builds: {status}")



def headers(port):
    """The page's headers."""
    status, h, page = call(port, "GET", "/")
    h = {k.lower(): v for k, v in h.items()}
    csp = h.get("content-security-policy", "")
    check(status == 200 and "frame-ancestors 'none'" in csp and "script-src 'self'" in csp
          and "unsafe-inline" not in csp and h.get("x-content-type-options") == "nosniff",
          f"headers: the page's policy: {csp}")
    check("<script>" not in page and 'style="' not in page, "headers: the page has no inline script or style")



def slots(port):
    """A client that goes away mid-build."""
    # A build that takes a while (and is refused at its end: the touching piercings cut the band
    # apart): many hearts pierced through a wide kada at a fine tolerance.
    slow = (reference.replace("width_mm = 12", "width_mm = 40").replace("around = 24", "around = 120")
            .replace("across = 2", "across = 12").replace('operation = "emboss"', 'operation = "pierce"')
            .replace("height_mm = 0.4\n", "") + "\n[build]\ntolerance_mm = 0.003\n")
    t = time.time()
    status, _, text = call(port, "POST", "/api/build", {"design": slow, "preview": False}, timeout=120)
    alone = time.time() - t
    print(f"     the slow build alone: {status} in {alone:.1f} s")
    s = socket.create_connection(("127.0.0.1", port))
    body = json.dumps({"design": slow.replace("around = 120", "around = 119"), "preview": False}).encode()
    s.sendall(f"POST /api/build HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nContent-Type: application/json\r\n"
              f"Content-Length: {len(body)}\r\n\r\n".encode() + body)
    # The build must be seen running before its client goes, or the test proves nothing.
    started = time.time()
    busy = running(port)
    while busy != 1 and time.time() - started < 0.5 * alone:
        time.sleep(0.05)
        busy = running(port)
    check(busy == 1, f"slots: the client's build holds a slot while it runs: {busy} running")
    s.close()
    gone = time.time()
    while time.time() - gone < 120:
        busy = running(port)
        if busy <= 0:
            break
        time.sleep(0.1)
    held = time.time() - gone
    check(busy == 0 and held < max(0.5 * alone, 5), f"slots: the slot came free {held:.1f} s after the client went (the build alone takes {alone:.1f} s): it was stopped")



def sockets(port):
    """Idle and unfinished connections."""
    soft, hard = resource.getrlimit(resource.RLIMIT_NOFILE)
    resource.setrlimit(resource.RLIMIT_NOFILE, (min(hard, max(soft, 4096)), hard))
    idle = []
    for _ in range(1100):
        try:
            idle.append(socket.create_connection(("127.0.0.1", port), timeout=5))
        except OSError:
            break
    check(len(idle) == 1100, f"sockets: {len(idle)} idle connections opened")
    time.sleep(0.5)
    t = time.time()
    try:
        status, _, _ = call(port, "GET", "/api/meta", timeout=10)
    except OSError as e:
        status = str(e)
    check(status == 200 and time.time() - t < 3, f"sockets: then a real request answered in {time.time() - t:.2f} s: {status}")
    status, _, text = call(port, "POST", "/api/build", {"design": reference})
    check(status == 200, f"sockets: and a build: {status}")
    for c in idle:
        c.close()
    # A request head never finished: the server closes the connection.
    s = socket.create_connection(("127.0.0.1", port))
    s.sendall(b"GET /api/meta HTTP/1.1\r\nHost: 127.0.0.1\r\n")
    s.settimeout(30)
    t = time.time()
    try:
        closed = s.recv(100) == b""
    except (ConnectionResetError, socket.timeout):
        closed = time.time() - t < 30
    check(closed and time.time() - t < 20, f"sockets: an unfinished request head is closed after {time.time() - t:.1f} s")


def designs_folder():
    """A studio started with --designs: the folder's sketches, and nothing outside it."""
    folder = tempfile.mkdtemp(prefix="alankar-designs-")
    os.mkdir(os.path.join(folder, "sketches"))
    open(os.path.join(folder, "sketches", "arch-window.toml"), "w").write(open("designs/sketches/arch-window.toml").read())
    os.mkfifo(os.path.join(folder, "sketches", "fifo.toml"))
    os.symlink("/etc/passwd", os.path.join(folder, "sketches", "link.toml"))
    proc, port = start("--designs", folder)
    try:
        windows = open("designs/bangle-arch-windows.toml").read()
        status, _, text = call(port, "POST", "/api/build", {"design": windows})
        check(status == 200, f"designs folder: the arch-window bangle builds from the folder: {status} {text[:100]}")
        for what, path in [("an absolute path", "/etc/passwd"), ("..", "../../../../etc/passwd"),
                           ("a .. inside", "sketches/../../x.toml"), ("a link out", "sketches/link.toml"),
                           ("a FIFO in the folder", "sketches/fifo.toml"), ("not .toml", "sketches/x.txt")]:
            t = time.time()
            status, _, text = call(port, "POST", "/api/build", {"design": naming(path)}, timeout=20)
            check(status == 422 and not leaks(text) and time.time() - t < 5,
                  f"designs folder: {what}: {status} in {time.time() - t:.2f} s: {text[:140]}")
    finally:
        proc.terminate()
        proc.wait(timeout=10)


def every_address():
    """--host 0.0.0.0 says the studio is open to the network, and still answers no name."""
    port = free_port()
    proc = subprocess.Popen([args.binary, "studio", "--host", "0.0.0.0", "--port", str(port)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        said = proc.stdout.readline() + proc.stderr.readline()
        check("warning" in said and "every address" in said, f"host: --host 0.0.0.0 warns: {said.strip()}")
        status = call(port, "GET", "/api/meta")[0]
        check(status == 200, f"host: it answers at 127.0.0.1: {status}")
        status = call(port, "GET", "/api/meta", host=f"studio.example:{port}")[0]
        check(status == 403, f"host: and refuses a name: {status}")
    finally:
        proc.terminate()
        proc.wait(timeout=10)


GROUPS = {"files": files, "origins": origins, "headers": headers, "slots": slots, "sockets": sockets}
for name in args.only or [*GROUPS, "designs", "host"]:
    if name == "designs":
        designs_folder()
        continue
    if name == "host":
        every_address()
        continue
    # Each group on a studio of its own, so one that breaks the server (as a FIFO or
    # /dev/zero did) does not hide the others.
    proc, port = start(files=1024 if name == "sockets" else None)
    try:
        GROUPS[name](port)
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()

print(f"{len(failures)} failed" if failures else "every check passed")
sys.exit(1 if failures else 0)
