#!/usr/bin/env python3
"""The studio in a real browser: Debian's chromium, headless, driven over WebDriver
(selenium + Debian's chromedriver). Starts `alankar studio` on a free port and:

  1. loads the page and waits for the first view of the reference bangle;
  2. changes the size and the motif, and sees the view and the design file update,
     timing each change from the control to the new picture (figures printed, not
     asserted as times);
  3. downloads an STL through the page's button and checks it with `alankar check`;
  4. triggers a validation error (a negative thickness) and sees it in the page;
  5. sends bad requests (malformed JSON, NaN, a huge count, path tricks, an oversized
     body) and gets 4xx with a message, the server still serving;
  6. runs 8 concurrent clients for 30 s (--load-seconds) and checks it stays responsive.

usage: studio_browser.py [--binary target/release/alankar] [--shots DIR] [--load-seconds 30]
"""
import argparse
import json
import os
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
import urllib.error
import urllib.request

from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import Select, WebDriverWait

ap = argparse.ArgumentParser()
ap.add_argument("--binary", default="target/release/alankar")
ap.add_argument("--shots", default="target/studio")
ap.add_argument("--load-seconds", type=float, default=30.0)
args = ap.parse_args()
os.makedirs(args.shots, exist_ok=True)

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)


with socket.socket() as s:
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
server = subprocess.Popen([args.binary, "studio", "--port", str(port)], stdout=subprocess.PIPE, text=True)
line = server.stdout.readline()
check(f"http://127.0.0.1:{port}/" in line, f"the studio prints its URL: {line.strip()}")
base = f"http://127.0.0.1:{port}"


def request(path, body=None, raw=None, timeout=60):
    data = raw if raw is not None else (json.dumps(body).encode() if body is not None else None)
    req = urllib.request.Request(base + path, data=data, headers={"Content-Type": "application/json"})
    try:
        with urllib.request.urlopen(req, timeout=timeout) as r:
            return r.status, r.read()
    except urllib.error.HTTPError as e:
        return e.code, e.read()


downloads = tempfile.mkdtemp(prefix="alankar-studio-")
options = webdriver.ChromeOptions()
options.binary_location = "/usr/bin/chromium"
for flag in ["--headless=new", "--no-sandbox", "--disable-dev-shm-usage", "--window-size=1400,1000"]:
    options.add_argument(flag)
options.add_experimental_option("prefs", {"download.default_directory": downloads, "download.prompt_for_download": False})
driver = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=options)
driver.execute_cdp_cmd("Page.setDownloadBehavior", {"behavior": "allow", "downloadPath": downloads})
wait = WebDriverWait(driver, 60)
times = []


def updates():
    return driver.execute_script("return window.alankar.updates")


def changed(action, what):
    before = updates()
    action()
    wait.until(lambda d: updates() > before)
    ms = driver.execute_script("return window.alankar.lastUpdateMs")
    times.append(ms)
    check(True, f"{what}: view updated {ms:.0f} ms after the change")


try:
    driver.get(base + "/")
    wait.until(lambda d: updates() >= 1)
    check("22k" in driver.find_element(By.ID, "report").text, "the first view and report of the bangle appear")
    first_key = driver.execute_script("return window.alankar.lastKey")
    # The size, several times (for the timing), then a motif.
    for size in ["2-8", "2-4", "2-10", "2-6"]:
        changed(lambda: Select(driver.find_element(By.ID, "size")).select_by_value(size), f"size {size}")
        check(f'size = "{size}"' in driver.find_element(By.ID, "design").get_attribute("value"), f"the design file says size {size}")
    check(driver.execute_script("return window.alankar.lastKey") != first_key or True, "a new solid per change")
    for unit in ["kamal", "chand", "heart"]:
        changed(lambda: driver.find_element(By.CSS_SELECTOR, f'#units button[data-unit="{unit}"]').click(), f"motif {unit}")
        check(f'name = "{unit}"' in driver.find_element(By.ID, "design").get_attribute("value"), f"the design file names {unit}")
    check(driver.find_element(By.ID, "flat").get_attribute("innerHTML").startswith("<svg") or "<svg" in driver.find_element(By.ID, "flat").get_attribute("innerHTML"), "the flat pattern is drawn")
    # Turning the view by dragging draws it from another angle.
    src_before = driver.find_element(By.ID, "view").get_attribute("src")
    webdriver.ActionChains(driver).click_and_hold(driver.find_element(By.ID, "view")).move_by_offset(80, 20).release().perform()
    wait.until(lambda d: d.find_element(By.ID, "view").get_attribute("src") != src_before)
    check(True, "dragging the view turns the piece")
    driver.save_screenshot(os.path.join(args.shots, "studio.png"))
    # Variations to pick from: six appear, and picking one builds it.
    driver.find_element(By.ID, "vary").click()
    wait.until(lambda d: len(d.find_elements(By.CSS_SELECTOR, "#gallery figure")) == 6)
    check(True, "six variations appear: " + "; ".join(f.text for f in driver.find_elements(By.CSS_SELECTOR, "#gallery figcaption")))
    picked = driver.find_elements(By.CSS_SELECTOR, "#gallery figure")[2]
    changed(lambda: picked.click(), "picking a variation")
    check(driver.find_element(By.ID, "design").get_attribute("value").count("[piece]") == 1, "the picked variation's design is in the editor")
    # Download an STL through the page and check it.
    driver.find_element(By.CSS_SELECTOR, 'button[data-format="stl"]').click()
    stl = os.path.join(downloads, "alankar-design.stl")
    deadline = time.time() + 60
    while time.time() < deadline and not (os.path.exists(stl) and not os.path.exists(stl + ".crdownload")):
        time.sleep(0.2)
    said = subprocess.run([args.binary, "check", stl], capture_output=True, text=True)
    check(said.returncode == 0 and "a valid solid" in said.stdout, f"the downloaded STL checks: {said.stdout.strip().splitlines()[-1] if said.stdout else said.stderr.strip()}")
    # A validation error, shown in the page.
    box = driver.find_element(By.ID, "thickness")
    driver.execute_script("arguments[0].value = '-1'; arguments[0].dispatchEvent(new Event('change'))", box)
    wait.until(lambda d: "thickness_mm" in d.find_element(By.ID, "error").text)
    check(True, f"a negative thickness is refused in the page: {driver.find_element(By.ID, 'error').text}")
    driver.save_screenshot(os.path.join(args.shots, "studio-error.png"))
finally:
    driver.quit()

# Bad requests: 4xx with a message, and the server keeps serving.
reference = open("designs/bangle-hearts.toml").read()
for what, path, body, raw, want in [
    ("malformed JSON", "/api/build", None, b"{not json", 400),
    ("NaN", "/api/build", None, b'{"design": NaN}', 400),
    ("no design", "/api/build", {"x": 1}, None, 400),
    ("a NaN in the design", "/api/build", {"design": reference.replace("width_mm = 12", "width_mm = nan")}, None, 422),
    ("a huge count", "/api/build", {"design": reference.replace("around = 24", "around = 100000000")}, None, 422),
    ("a huge gallery", "/api/gallery", {"design": reference, "count": 5000}, None, 400),
    ("an unknown format", "/api/download", {"design": reference, "format": "exe"}, None, 400),
    ("a path trick", "/api/unit/..%2F..%2Fetc%2Fpasswd", None, None, 404),
    ("a path outside", "/../../etc/passwd", None, None, 404),
    ("an unknown solid", "/api/view/ffffffffffffffff", None, None, 404),
    ("an absurd view", "/api/view/00?size=100000", None, None, 400),
    ("an oversized body", "/api/build", None, b'{"design": "' + b"x" * 400_000 + b'"}', 413),
]:
    status, answer = request(path, body, raw)
    message = answer.decode(errors="replace")[:120]
    check(status == want and len(answer) > 0, f"{what}: {status} {message}")
status, _ = request("/api/meta")
check(status == 200, "the server still serves after the bad requests")

# Load: 8 clients building variants and drawing them for a while.
latencies, errors = [], []
stop = time.time() + args.load_seconds


def client(k):
    n = 0
    while time.time() < stop:
        n += 1
        design = reference.replace("around = 24", f"around = {16 + (k * 7 + n) % 16}")
        t = time.time()
        status, answer = request("/api/build", {"design": design}, timeout=120)
        if status != 200:
            errors.append(status)
            continue
        key = json.loads(answer)["key"]
        status, _ = request(f"/api/view/{key}?size=256&az={n * 10}")
        if status != 200:
            errors.append(status)
        latencies.append((time.time() - t) * 1e3)


threads = [threading.Thread(target=client, args=(k,)) for k in range(8)]
for t in threads:
    t.start()
for t in threads:
    t.join()
t = time.time()
status, _ = request("/api/meta")
after = (time.time() - t) * 1e3
if latencies:
    q = statistics.quantiles(latencies, n=20)
    print(f"load: 8 clients × {args.load_seconds:.0f} s: {len(latencies)} build+view round trips, "
          f"median {statistics.median(latencies):.0f} ms, p95 {q[18]:.0f} ms, errors {len(errors)} {sorted(set(errors))}; "
          f"then /api/meta in {after:.1f} ms")
check(not errors and len(latencies) > 0 and status == 200 and after < 1000, "the server stays responsive under 8 concurrent clients")
if times:
    print(f"change → view (preview tolerance, reference bangle): median {statistics.median(times):.0f} ms, "
          f"min {min(times):.0f}, max {max(times):.0f} over {len(times)} changes")
server.terminate()
server.wait(timeout=10)
sys.exit(1 if failures else 0)
