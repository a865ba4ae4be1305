#!/usr/bin/env python3
"""The studio in a real browser: Debian's chromium, headless, driven over WebDriver
(selenium + Debian's chromedriver). Starts `alankar studio` on a free port and:

  1. loads the page and waits for the first view of the reference bangle;
  2. changes the size and the motif, and sees the view, the controls and the design file
     update, timing each change from the control to the new picture (figures printed,
     not asserted as times); a control that does not apply is disabled; undo and redo;
     the default rosette builds; dragging turns, the wheel zooms and the ruler follows;
  3. a negative thickness: the error at its field, the picture greyed until it builds;
  4. a design saved in the browser and reloaded; every design in designs/ opened as a
     file (with its sketches) sets the controls from it and builds; a NURBS net is kept
     when a control is touched; every kind from the kind control builds with no warning;
     the ring and the pendant edited (timings printed); a variation picked;
  5. STL, OBJ and PNG downloaded under the design's name, the solids checked by
     `alankar check`; screenshots at 1400 and 800 px;
  6. sends bad requests (malformed JSON, NaN, a huge count, path tricks, an oversized
     body) and gets 4xx with a message, the server still serving;
  7. runs 8 concurrent clients for 30 s (--load-seconds) and checks it stays responsive.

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
from selenium.common.exceptions import StaleElementReferenceException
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
# The page redraws its controls after each build: an element found a moment before may be
# gone when it is read, so a wait asks again rather than failing.
wait = WebDriverWait(driver, 60, ignored_exceptions=(StaleElementReferenceException,))
times = {}


def updates():
    return driver.execute_script("return window.alankar.updates")


def changed(action, what, piece="bangle"):
    before = updates()
    action()
    wait.until(lambda d: updates() > before)
    ms = driver.execute_script("return window.alankar.lastUpdateMs")
    times.setdefault(piece, []).append(ms)
    check(True, f"{what}: view updated {ms:.0f} ms after the change")


def value(key):
    """The control's value, found again if the page redrew it between finding and reading."""
    for _ in range(20):
        try:
            return driver.find_element(By.CSS_SELECTOR, f'[data-key="{key}"]').get_attribute("value")
        except StaleElementReferenceException:
            time.sleep(0.05)
    return driver.find_element(By.CSS_SELECTOR, f'[data-key="{key}"]').get_attribute("value")


def set_value(key, v):
    box = driver.find_element(By.CSS_SELECTOR, f'[data-key="{key}"]')
    driver.execute_script("arguments[0].value = arguments[1]; arguments[0].dispatchEvent(new Event('change'))", box, str(v))


def design_text():
    return driver.find_element(By.ID, "design").get_attribute("value")


def built_or_failed():
    return driver.execute_script("return window.alankar.builds + window.alankar.failures")


def open_files(*paths):
    before = built_or_failed()
    driver.find_element(By.ID, "open").send_keys("\n".join(os.path.abspath(p) for p in paths))
    wait.until(lambda d: built_or_failed() > before)


def red_pixels(png):
    """How many pixels of a PNG (8-bit RGB or RGBA, as the studio draws) are ruby red."""
    import struct
    import zlib
    at, idat, width, height, channels = 8, b"", 0, 0, 3
    while at < len(png):
        n, kind = struct.unpack(">I4s", png[at:at + 8])
        data = png[at + 8:at + 8 + n]
        if kind == b"IHDR":
            width, height, _, colour = struct.unpack(">IIBB", data[:10])
            channels = 4 if colour == 6 else 3
        elif kind == b"IDAT":
            idat += data
        at += 12 + n
    raw, stride = zlib.decompress(idat), width * channels
    rows, prev, count = [], bytearray(stride), 0
    for y in range(height):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for x in range(stride):
            a = line[x - channels] if x >= channels else 0
            b = prev[x]
            c = prev[x - channels] if x >= channels else 0
            if f == 1:
                line[x] = (line[x] + a) & 255
            elif f == 2:
                line[x] = (line[x] + b) & 255
            elif f == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        for x in range(0, stride, channels):
            r, g, bl = line[x], line[x + 1], line[x + 2]
            count += r > 120 and r > 2 * g and r > 1.6 * bl
        prev = line
    return count


def kind_of(piece):
    if piece["kind"] in ("earring", "jhumka"):
        return "stud" if piece.get("style") == "stud" else "jhumka"
    return "plate" if piece["kind"] == "necklace-segment" else piece["kind"]


try:
    driver.get(base + "/")
    wait.until(lambda d: updates() >= 1)
    check("22k" in driver.find_element(By.ID, "report").text, "the first view and report of the bangle appear")
    first_key = driver.execute_script("return window.alankar.lastKey")
    # The size, several times (for the timing), then a motif.
    keys = []
    for size in ["2-8", "2-4", "2-10", "2-6"]:
        changed(lambda: set_value("piece.size", size), f"size {size}")
        check(f'size = "{size}"' in design_text(), f"the design file says size {size}")
        keys.append(driver.execute_script("return window.alankar.lastKey"))
    # A new solid per change; back at 2-6, the first one's again.
    check(len(set(keys[:3] + [first_key])) == 4 and keys[3] == first_key, "a new solid per change, the same for the same design")
    for unit in ["kamal", "chand", "heart"]:
        changed(lambda: driver.find_element(By.CSS_SELECTOR, f'#units button[data-unit="{unit}"]').click(), f"motif {unit}")
        check(f'name = "{unit}"' in design_text() and value("pattern.0.unit.name") == unit, f"the design file and the unit control name {unit}")
    check(len(driver.find_elements(By.CSS_SELECTOR, "#flat img")) == 1, "the flat pattern is drawn")
    # Controls that do not apply are disabled.
    check(driver.find_element(By.CSS_SELECTOR, '[data-key="pattern.0.spacing_mm"]').get_attribute("disabled") is not None
          and driver.find_element(By.CSS_SELECTOR, '[data-key="pattern.0.around"]').get_attribute("disabled") is None,
          "on a grid, spacing is disabled and around is not")
    changed(lambda: set_value("pattern.0.layout", "bubbles"), "layout bubbles")
    check(driver.find_element(By.CSS_SELECTOR, '[data-key="pattern.0.around"]').get_attribute("disabled") is not None,
          "on bubbles, around is disabled")
    changed(lambda: set_value("pattern.0.operation", "pierce"), "operation pierce")
    check(driver.find_element(By.CSS_SELECTOR, '[data-key="pattern.0.height"]').get_attribute("disabled") is not None
          and "height_mm" not in design_text(), "on pierce, the height is disabled and gone from the file")
    # Undo, twice, brings the grid of embossed hearts back; redo takes one step again.
    driver.find_element(By.ID, "undo").click()
    driver.find_element(By.ID, "undo").click()
    wait.until(lambda d: value("pattern.0.layout") == "grid")
    check(value("pattern.0.operation") == "emboss" and 'layout = "grid"' in design_text() and "height_mm = 0.4" in design_text(),
          "undo twice: the grid of embossed hearts again, in the controls and the file")
    driver.find_element(By.ID, "redo").click()
    wait.until(lambda d: value("pattern.0.layout") == "bubbles")
    check(True, "redo: bubbles again")
    driver.find_element(By.ID, "undo").click()
    wait.until(lambda d: value("pattern.0.layout") == "grid")
    # The default rosette fits the default bangle.
    changed(lambda: driver.find_element(By.ID, "add-rosette").click(), "a rosette as the motif")
    wait.until(lambda d: built_or_failed() and driver.execute_script("return window.alankar.updates") > 0)
    time.sleep(0.5)
    check(driver.find_element(By.ID, "error").text == "" and 'cluster = "rosette"' in design_text(),
          f"the default rosette builds on the default bangle: {driver.find_element(By.ID, 'error').text!r}")
    driver.find_element(By.ID, "undo").click()
    wait.until(lambda d: 'cluster = "rosette"' not in design_text())
    # Stones from the controls: rubies in bezels round the bangle, reported, and drawn in
    # their colour beside the metal (a picture's red pixels: a ruby's, not gold's).
    changed(lambda: set_value("pattern.0.motif", "stone"), "stones as the motif")
    changed(lambda: set_value("pattern.0.stone.material", "ruby"), "rubies")
    report = driver.find_element(By.ID, "report").text
    check('cut = "round"' in design_text() and 'material = "ruby"' in design_text() and 'kind = "bezel"' in design_text()
          and "ruby" in report and not driver.find_element(By.ID, "error").text,
          f"stones from the controls: in the file and the report ({[l for l in report.splitlines() if 'stones' in l]})")
    status, png = request("/api/view/" + driver.execute_script("return window.alankar.lastKey") + "?size=256&az=0&el=60")
    red = red_pixels(png) if status == 200 else -1
    check(red > 50, f"the stones are drawn in their colour: {red} ruby-red pixels of 256 × 256")
    driver.save_screenshot(os.path.join(args.shots, "studio-stones.png"))
    changed(lambda: set_value("pattern.0.stone.cut", "kundan"), "a kundan cut")
    check(value("pattern.0.setting.kind") == "kundan" and 'kind = "kundan"' in design_text()
          and not driver.find_element(By.ID, "error").text,
          "a flat cut takes a kundan's cup in place of the bezel, and builds")
    changed(lambda: driver.find_element(By.CSS_SELECTOR, '#units button[data-unit="jau"]').click(), "a jau tile for the kundans")
    check('name = "jau"' in design_text() and value("pattern.0.stone.unit.name") == "jau" and not driver.find_element(By.ID, "error").text,
          "a unit's tile cuts the kundans to its outline")
    changed(lambda: set_value("pattern.0.motif", "unit"), "back to a unit")
    check("stone" not in design_text() and 'operation = "emboss"' in design_text(), "back to embossed units: no stone left in the file")
    # Turning the view by dragging, zooming by the wheel: new pictures, a ruler.
    src_before = driver.find_element(By.ID, "view").get_attribute("src")
    webdriver.ActionChains(driver).click_and_hold(driver.find_element(By.ID, "view")).move_by_offset(80, 20).release().perform()
    wait.until(lambda d: d.find_element(By.ID, "view").get_attribute("src") != src_before)
    check(True, "dragging the view turns the piece")
    ruler = driver.execute_script("return [window.alankar.rulerMm, window.alankar.rulerPx]")
    driver.execute_script("document.getElementById('viewbox').dispatchEvent(new WheelEvent('wheel', {deltaY: -600, bubbles: true, cancelable: true}))")
    wait.until(lambda d: d.execute_script("return window.alankar.rulerPx") != ruler[1])
    zoomed = driver.execute_script("return [window.alankar.rulerMm, window.alankar.rulerPx]")
    check(zoomed[1] / zoomed[0] > 1.5 * ruler[1] / ruler[0], f"the wheel zooms in: the ruler {ruler[0]} mm = {ruler[1]:.0f} px, then {zoomed[0]} mm = {zoomed[1]:.0f} px")
    driver.execute_script("document.getElementById('viewbox').dispatchEvent(new MouseEvent('dblclick', {bubbles: true}))")
    driver.save_screenshot(os.path.join(args.shots, "studio.png"))
    # A validation error, at its field, the picture greyed.
    changed_before = built_or_failed()
    set_value("piece.thickness_mm", -1)
    wait.until(lambda d: built_or_failed() > changed_before)
    at_field = driver.find_elements(By.CSS_SELECTOR, "#piece .field-error")
    check(len(at_field) == 1 and "thickness" in at_field[0].text and "-1" in at_field[0].text
          and "invalid" in driver.find_element(By.CSS_SELECTOR, '[data-key="piece.thickness_mm"]').get_attribute("class")
          and "stale" in driver.find_element(By.ID, "viewbox").get_attribute("class"),
          f"a negative thickness is shown at its field, the picture greyed: {at_field[0].text if at_field else None!r}")
    driver.save_screenshot(os.path.join(args.shots, "studio-error.png"))
    changed(lambda: set_value("piece.thickness_mm", 1.6), "thickness back to 1.6")
    check("stale" not in driver.find_element(By.ID, "viewbox").get_attribute("class") and not driver.find_elements(By.CSS_SELECTOR, ".field-error"),
          "built again: the picture is no longer greyed, the error gone")
    # Save in the browser, change, open the saved one: the controls come back.
    name = driver.find_element(By.ID, "name")
    name.clear()
    name.send_keys("my-bangle")
    driver.find_element(By.ID, "save").click()
    changed(lambda: set_value("piece.width_mm", 16), "width 16")
    Select(driver.find_element(By.ID, "saved")).select_by_value("my-bangle")
    driver.find_element(By.ID, "load").click()
    wait.until(lambda d: value("piece.width_mm") == "12")
    check("width_mm = 12" in design_text(), "the saved design reloaded: width 12 in the controls and the file")
    # Every bundled design opened as a file: its controls set from it, and it builds.
    import tomllib
    for f in sorted(os.listdir("designs")):
        if not f.endswith(".toml"):
            continue
        path = os.path.join("designs", f)
        want = tomllib.load(open(path, "rb"))
        paths = [path] + [os.path.join("designs", s["file"]) for s in want.get("sketch", [])]
        t = time.time()
        open_files(*paths)
        wait.until(lambda d: driver.execute_script("return window.alankar.updates") and (not d.find_element(By.ID, "error").text or True))
        piece = want["piece"]
        got = {
            "kind": value("piece.kind"),
            "thickness": value("piece.thickness_mm"),
            "patterns": len(driver.find_elements(By.CSS_SELECTOR, "#patterns fieldset")),
            "error": driver.find_element(By.ID, "error").text,
        }
        ok = (got["kind"] == kind_of(piece) and float(got["thickness"]) == float(piece["thickness_mm"])
              and got["patterns"] == len(want.get("pattern", [])) and not got["error"])
        for i, p in enumerate(want.get("pattern", [])):
            ok &= value(f"pattern.{i}.layout") == p["layout"]
            if "stone" in p:
                # Stones take no operation: their cut, material and setting stand in its place.
                ok &= (value(f"pattern.{i}.motif") == "stone" and value(f"pattern.{i}.stone.cut") == p["stone"]["cut"]
                       and value(f"pattern.{i}.setting.kind") == p["setting"]["kind"])
            elif "bead" in p.get("element", {}):
                # Beads take no operation: their diameter and seat stand in its place.
                ok &= value(f"pattern.{i}.motif") == "bead" and float(
                    value(f"pattern.{i}.element.bead.diameter_mm")) == float(p["element"]["bead"]["diameter_mm"])
            elif "wire" in p.get("element", {}):
                # A wire takes no operation: its section and width stand in its place.
                ok &= value(f"pattern.{i}.motif") == "wire" and value(f"pattern.{i}.element.wire.section") == p[
                    "element"]["wire"].get("section", "round")
            elif "operation" in p:
                # (A cluster of beads takes none.)
                ok &= value(f"pattern.{i}.operation") == p["operation"]
            if "unit" in p:
                ok &= value(f"pattern.{i}.unit.name") == p["unit"]["name"]
            if "unit" in p.get("stone", {}):
                ok &= value(f"pattern.{i}.stone.unit.name") == p["stone"]["unit"]["name"]
            if "around" in p:
                ok &= value(f"pattern.{i}.around") == str(p["around"])
        if "size" in piece:
            ok &= value("piece.size") == piece["size"]
        kept = driver.execute_script("return window.alankar.fileMode")
        check(ok, f"opened {f}: kind {got['kind']}, thickness {got['thickness']}, {got['patterns']} patterns, in {time.time() - t:.1f} s"
              + (f"; kept as written: {len(kept)}" if kept else "") + (f"; error {got['error']}" if got["error"] else ""))
    # A NURBS panel keeps its net: a touch of the thickness leaves control_mm in the file.
    open_files("designs/bajuband-nurbs-panel.toml")
    changed(lambda: set_value("piece.thickness_mm", 1.4), "the NURBS panel's thickness")
    check("control_mm" in design_text() and "thickness_mm = 1.4" in design_text()
          and any("control_mm" in k for k in driver.execute_script("return window.alankar.fileMode")),
          "the NURBS net is kept as written when a control is touched")
    # The ring and the pendant: edit to picture (figures printed).
    for f, key, values in [("designs/ring-us7-jau.toml", "piece.width_mm", [5.5, 6, 5]),
                           ("designs/pendant-lotus.toml", "piece.thickness_mm", [1.3, 1.4, 1.2])]:
        open_files(f)
        for v in values:
            changed(lambda: set_value(key, v), f"{os.path.basename(f)}: {key} {v}", piece=os.path.basename(f))
    # Every kind from the kind control builds cleanly, with no warning.
    for kind in ["ring", "kada", "pendant", "tikka", "jhumka", "stud", "plate", "bangle"]:
        before = built_or_failed()
        set_value("piece.kind", kind)
        wait.until(lambda d: built_or_failed() > before and value("piece.kind") == kind)
        report = driver.find_element(By.ID, "report").text
        check(not driver.find_element(By.ID, "error").text and "warning" not in report, f"kind {kind}: builds with no warning")
    # A milgrain border from the controls on every kind: beads along a band's lower edge, or
    # round a pendant's, stud's or plate's outline (no edge there); then undone.
    for kind in ["ring", "pendant", "jhumka", "stud", "plate", "bangle"]:
        for key, v in [("piece.kind", kind), ("pattern.0.motif", "bead"), ("pattern.0.layout", "curve")]:
            before = built_or_failed()
            set_value(key, v)
            wait.until(lambda d: built_or_failed() > before)
        text, err = design_text(), driver.find_element(By.ID, "error").text
        outlined = kind in ("pendant", "stud", "plate")
        check(not err and 'kind = "border"' in text and ("edge =" in text) != outlined and "bead" in text,
              f"kind {kind}: a milgrain border from the controls builds ({err!r})")
        for _ in range(2):
            driver.find_element(By.ID, "undo").click()
        wait.until(lambda d: 'kind = "border"' not in design_text() and "bead" not in design_text())
    # A rope border from the controls on every kind: the wire motif runs round the piece's
    # outline or along a band's lower edge, whole; then undone.
    for kind in ["ring", "kada", "pendant", "tikka", "jhumka", "stud", "plate", "bangle"]:
        for key, v in [("piece.kind", kind), ("pattern.0.motif", "wire")]:
            before = built_or_failed()
            set_value(key, v)
            wait.until(lambda d: built_or_failed() > before)
        text, err = design_text(), driver.find_element(By.ID, "error").text
        outlined = kind in ("pendant", "tikka", "stud", "plate")
        check(not err and 'kind = "border"' in text and ("edge =" in text) != outlined and 'section = "rope"' in text
              and "spacing_mm" not in text.split("[[pattern]]")[1],
              f"kind {kind}: a rope border from the controls builds ({err!r})")
        if kind == "pendant":
            driver.save_screenshot(os.path.join(args.shots, "studio-rope.png"))
        driver.find_element(By.ID, "undo").click()
        wait.until(lambda d: 'section = "rope"' not in design_text())
    # Variations to pick from: six appear, and picking one sets the controls from it.
    driver.find_element(By.ID, "vary").click()
    wait.until(lambda d: len(d.find_elements(By.CSS_SELECTOR, "#gallery figure")) == 6)
    check(True, "six variations appear: " + "; ".join(f.text for f in driver.find_elements(By.CSS_SELECTOR, "#gallery figcaption")))
    picked = driver.find_elements(By.CSS_SELECTOR, "#gallery figure")[2]
    changed(lambda: picked.click(), "picking a variation")
    check(design_text().count("[piece]") == 1 and value("piece.kind") == "bangle", "the picked variation's design is in the editor and the controls")
    # Downloads, named for the design.
    name = driver.find_element(By.ID, "name")
    name.clear()
    name.send_keys("studio-test")
    for fmt in ["stl", "obj", "png"]:
        driver.find_element(By.CSS_SELECTOR, f'button[data-format="{fmt}"]').click()
        got = os.path.join(downloads, f"studio-test.{fmt}")
        deadline = time.time() + 60
        while time.time() < deadline and not (os.path.exists(got) and not os.path.exists(got + ".crdownload")):
            time.sleep(0.2)
        if fmt == "png":
            check(os.path.exists(got) and open(got, "rb").read(8) == b"\x89PNG\r\n\x1a\n", "the PNG downloads as studio-test.png")
            continue
        said = subprocess.run([args.binary, "check", got], capture_output=True, text=True)
        check(said.returncode == 0 and "a valid solid" in said.stdout,
              f"the downloaded {fmt.upper()} studio-test.{fmt} checks: {said.stdout.strip().splitlines()[-1] if said.stdout else said.stderr.strip()}")
    # The page at a narrow width.
    driver.set_window_size(800, 1300)
    time.sleep(1.0)
    driver.save_screenshot(os.path.join(args.shots, "studio-800.png"))
    check(driver.execute_script("return document.documentElement.scrollWidth <= document.documentElement.clientWidth + 1"),
          "at 800 px nothing runs off the side")
    driver.set_window_size(1400, 1000)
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
for piece, ms in times.items():
    print(f"change → view (preview tolerance, {piece}): median {statistics.median(ms):.0f} ms, "
          f"min {min(ms):.0f}, max {max(ms):.0f} over {len(ms)} changes")
server.terminate()
server.wait(timeout=10)
sys.exit(1 if failures else 0)
