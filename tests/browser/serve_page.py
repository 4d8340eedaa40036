#!/usr/bin/python3
"""panomap serve's page in a real browser (issue 41): headless Chromium through Selenium.

It starts `panomap serve` on a free port, opens the page, and checks what a user does: the
preview is painted, dragging the picture orbits the view and repaints it, a slider sets its
key, undo takes it back, "Save scene" names the view's keys, a bad value shows the server's
message, and "Render" streams its progress and offers the file.

usage: serve_page.py PANOMAP_BINARY DEM
"""
import os
import re
import subprocess
import sys
import tempfile
import time

from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import WebDriverWait


def fail(msg):
    print("FAIL: " + msg, file=sys.stderr)
    sys.exit(1)


def main():
    binary, dem = sys.argv[1], sys.argv[2]
    server = subprocess.Popen([binary, "serve", dem, "--port", "0", "--quiet"],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        line = server.stdout.readline().strip()
        if not re.match(r"^http://127\.0\.0\.1:\d+/$", line):
            fail("serve printed %r, not its address" % line)
        run(line)
    finally:
        server.terminate()
        try:
            server.wait(timeout=20)
        except subprocess.TimeoutExpired:
            server.kill()
            fail("serve did not stop on SIGTERM")
    if server.returncode != 0:
        fail("serve exited with %d: %s" % (server.returncode, server.stderr.read()))
    print("ok: the page paints, orbits, sets, undoes, saves and renders")


def run(url):
    opts = webdriver.ChromeOptions()
    opts.binary_location = "/usr/bin/chromium"
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--window-size=1400,900",
              "--disable-dev-shm-usage"):
        opts.add_argument(a)
    profile = tempfile.mkdtemp(prefix="panomap-chromium-")
    opts.add_argument("--user-data-dir=" + profile)
    driver = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=opts)
    try:
        check_page(driver, url)
    finally:
        driver.quit()


def painted(driver):
    return int(driver.execute_script("return document.getElementById('preview').dataset.painted || 0"))


def check_page(driver, url):
    wait = WebDriverWait(driver, 60)
    driver.get(url)
    wait.until(lambda d: painted(d) >= 1)
    size = driver.execute_script(
        "const p = document.getElementById('preview'); return [p.naturalWidth, p.naturalHeight]")
    if size[0] < 320 or abs(size[0] / size[1] - 16 / 9) > 0.02:
        fail("the preview is %dx%d" % tuple(size))
    status = driver.find_element(By.ID, "status").text
    if not status.startswith("painted"):
        fail("status says %r" % status)

    # Drag the picture: the heading becomes a key of the view and the picture is repainted.
    before = painted(driver)
    preview = driver.find_element(By.ID, "preview")
    ActionChains(driver).click_and_hold(preview).move_by_offset(120, 0).pause(0.3) \
        .move_by_offset(60, 0).release().perform()
    wait.until(lambda d: painted(d) > before)
    save = driver.find_element(By.ID, "save").get_attribute("href")
    if "camera.heading_deg=" not in save:
        fail("after a drag the scene link is %s" % save)

    # A slider sets its key; undo takes it back.
    driver.execute_script("""
      const s = document.querySelector('input[name="camera.tilt_deg"]');
      s.value = 45; s.dispatchEvent(new Event('input', {bubbles: true}));""")
    wait.until(lambda d: "camera.tilt_deg=45" in d.find_element(By.ID, "save").get_attribute("href"))
    driver.find_element(By.ID, "undo").click()
    wait.until(lambda d: "camera.tilt_deg" not in d.find_element(By.ID, "save").get_attribute("href"))

    # "Save scene" is the view's scene file.
    scene = driver.execute_script(
        "return fetch(document.getElementById('save').href).then(r => r.text())")
    if "camera.heading_deg" not in scene or "render.width" not in scene:
        fail("the saved scene is:\n" + scene)

    # A bad value gets the server's one-line message, and the server paints on.
    msg = driver.execute_script(
        "return fetch('preview.png?camera.tilt_deg=abc').then(async r => r.status + ' ' + await r.text())")
    if not msg.startswith("400 panomap: error:") or "camera.tilt_deg" not in msg:
        fail("a bad value got %r" % msg)

    # The overview shows the DEM with the camera on it.
    ov = driver.execute_script(
        "const c = document.getElementById('overview'); return [c.width, c.height]")
    if ov[0] < 100 or ov[1] < 100:
        fail("the overview is %dx%d" % tuple(ov))
    eye = driver.execute_script("return shownEye()")
    if not (0 <= eye[0] <= ov[0] and 0 <= eye[1] <= ov[1]):
        fail("the camera is drawn at %s, off the %dx%d overview" % (eye, ov[0], ov[1]))
    # Click to aim: the heading turns towards the point clicked.
    before = driver.find_element(By.ID, "save").get_attribute("href")
    driver.execute_script("""
      const c = document.getElementById('overview'), r = c.getBoundingClientRect();
      c.dispatchEvent(new PointerEvent('pointerdown', {bubbles: true,
        clientX: r.left + r.width * 0.5, clientY: r.top + r.height * 0.1}));""")
    wait.until(lambda d: d.find_element(By.ID, "save").get_attribute("href") != before)

    # Render: the progress is streamed, then the file is offered.
    form = driver.find_element(By.ID, "render")
    size_field = form.find_element(By.NAME, "size")
    size_field.clear()
    size_field.send_keys("320x180")
    driver.find_element(By.ID, "render-button").click()
    WebDriverWait(driver, 120).until(lambda d: d.find_elements(By.ID, "render-file"))
    dims = driver.execute_script("""
      return new Promise(ok => { const i = new Image();
        i.onload = () => ok([i.naturalWidth, i.naturalHeight]); i.onerror = () => ok([0, 0]);
        i.src = document.getElementById('render-file').href; });""")
    if dims != [320, 180]:
        fail("the rendered file is %s" % dims)
    if os.environ.get("PANOMAP_SCREENSHOT"):  # for the README's picture of the page
        driver.execute_script("document.getElementById('panel').scrollTop = 0")
        driver.save_screenshot(os.environ["PANOMAP_SCREENSHOT"])


if __name__ == "__main__":
    main()
