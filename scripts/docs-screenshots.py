"""Redraw the editor screenshots of docs/model-format.md (Types, Predicates, Problems) in headless Chromium."""
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from PIL import Image
from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By

root = Path(__file__).resolve().parents[1]
work = Path(tempfile.mkdtemp())
shutil.copy(root / "scenarios/rehabilitation/model.xml", work / "model.xml")
for c in (root / "catalogues/rehabilitation").glob("*.yaml"):
    shutil.copy(c, work / c.name)
p = subprocess.Popen([sys.executable, "-u", "-m", "pelea_py.cli", "edit", "model.xml", "--no-browser"], cwd=work,
                     stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
url = None
while not url:
    m = re.search(r"open (\S+token=\S+)", p.stdout.readline())
    url = m and m.group(1)
o = webdriver.ChromeOptions()
o.binary_location = "/usr/bin/chromium"
for a in "--headless=new --no-sandbox --disable-gpu --disable-background-networking --window-size=1600,1000".split():
    o.add_argument(a)
d = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=o)
try:
    d.get(url)
    time.sleep(2)
    for panel, name in (("types", "editor-types"), ("predicates", "editor-predicates"), ("problems", "editor-problems")):
        d.find_element(By.CSS_SELECTOR, f'[data-panel="{panel}"]').click()
        time.sleep(0.5)
        shot = work / "shot.png"
        d.save_screenshot(str(shot))
        side = d.find_element(By.ID, "side").rect
        img = Image.open(shot)
        box = (int(side["x"]), int(side["y"]), int(side["x"] + side["width"]), int(side["y"] + min(side["height"], 620)))
        img.crop(box).save(root / "docs/images" / f"{name}.png", optimize=True)
finally:
    d.quit()
    p.send_signal(2)
    p.wait(30)
