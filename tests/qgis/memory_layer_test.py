#!/usr/bin/python3
"""The plugin in a standalone PyQGIS session: layers that are not files.

A memory layer of names (no file behind it) is written to a temporary GeoPackage and painted;
a raster layer with no file is refused with a clear error naming it; Cancel stops panomap.

usage: memory_layer_test.py SOURCE_DIR BUILD_DIR
"""
import os
import sys
import tempfile

SRC, BUILD = sys.argv[1], sys.argv[2]
os.environ["QT_QPA_PLATFORM"] = "offscreen"
os.environ.setdefault("XDG_RUNTIME_DIR", tempfile.mkdtemp(prefix="panomap-qgis-run-"))
os.environ["PATH"] = BUILD + os.pathsep + os.environ.get("PATH", "")
sys.path.insert(0, os.path.join(SRC, "qgis"))
sys.path.insert(0, "/usr/share/qgis/python/plugins")

from qgis.core import (  # noqa: E402
    QgsApplication, QgsFeature, QgsField, QgsGeometry, QgsPointXY, QgsProcessingContext,
    QgsProcessingException, QgsProcessingFeedback, QgsRasterLayer, QgsVectorLayer)
from qgis.PyQt.QtCore import QVariant  # noqa: E402

app = QgsApplication([], False)
app.initQgis()

from panomap.provider import PanomapProvider  # noqa: E402

failures = []


def check(ok, what):
    print(("ok: " if ok else "FAIL: ") + what)
    if not ok:
        failures.append(what)


provider = PanomapProvider()
QgsApplication.processingRegistry().addProvider(provider)
paint = QgsApplication.processingRegistry().algorithmById("panomap:paint")
check(paint is not None, "panomap:paint is registered")

dem = QgsRasterLayer(os.path.join(SRC, "data", "test", "zion_srtm.tif"), "zion")
check(dem.isValid(), "the DEM layer loads")
names = QgsVectorLayer("Point?crs=EPSG:4326&field=name:string", "names", "memory")
f = QgsFeature(names.fields())
ext = dem.extent()
f.setGeometry(QgsGeometry.fromPointXY(QgsPointXY(ext.center().x(), ext.center().y())))
f.setAttribute("name", "Middle Peak")
names.dataProvider().addFeatures([f])

out = tempfile.mkdtemp(prefix="panomap-qgis-mem-")


class Feedback(QgsProcessingFeedback):
    def __init__(self, cancel_after=None):
        super().__init__()
        self.info = []
        self.steps = []
        self.cancel_after = cancel_after

    def pushInfo(self, text):  # noqa: N802
        self.info.append(text)

    def setProgress(self, p):  # noqa: N802
        self.steps.append(p)
        if self.cancel_after is not None and p >= self.cancel_after:
            self.cancel()


def run(params, feedback):
    ctx = QgsProcessingContext()
    ok = paint.prepare(params, ctx, feedback)
    if not ok:
        raise QgsProcessingException("prepare failed")
    return paint.runPrepared(params, ctx, feedback)


fb = Feedback()
png = os.path.join(out, "names.png")
stats = os.path.join(out, "names.json")
res = run({"DEM": [dem], "LABELS": [names], "SIZE": "480x300", "OUTPUT": png, "STATS": stats},
          fb)
check(os.path.exists(png), "a memory layer of names is painted")
check(any("is not a plain file: written to" in i for i in fb.info),
      "the memory layer was written to a GeoPackage first")
check(len(fb.steps) >= 5 and max(fb.steps) >= 99, "the progress lines drove the progress bar")
import json  # noqa: E402
s = json.load(open(stats))
check([l["name"] for l in s.get("labels", [])] == ["Middle Peak"],
      "the stats report the memory layer's name")

empty = QgsRasterLayer("/nonexistent/dem.tif", "nothing")
try:
    run({"DEM": [empty], "SIZE": "480x300", "OUTPUT": os.path.join(out, "x.png")}, Feedback())
    check(False, "a raster with no file is refused")
except QgsProcessingException as e:
    check("nothing" in str(e) or "DEM" in str(e), "a raster with no file is refused: %s" % e)

fb = Feedback(cancel_after=10)
try:
    run({"DEM": [dem], "SIZE": "1600x1000", "OUTPUT": os.path.join(out, "canceled.png")}, fb)
    check(False, "Cancel stops panomap")
except QgsProcessingException as e:
    check("canceled" in str(e), "Cancel stops panomap: %s" % e)
check(not os.path.exists(os.path.join(out, "canceled.png")), "and leaves no file")

# PyQGIS crashes at exit when layers outlive the application; the verdict is in already.
sys.stdout.flush()
os._exit(1 if failures else 0)
