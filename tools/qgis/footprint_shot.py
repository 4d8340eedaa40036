"""Standalone PyQGIS, headless: the footprint of a view over the DEM's hillshade, as a PNG.

usage: footprint_shot.py SOURCE_DIR BUILD_DIR OUT.png (scripts/qgis-screenshots runs it)"""
import os
import sys
import tempfile
os.environ["QT_QPA_PLATFORM"] = "offscreen"
SRC, BUILD, OUT = sys.argv[1], sys.argv[2], sys.argv[3]
TMP = tempfile.mkdtemp(prefix="panomap-shot-")
sys.path.insert(0, os.path.join(SRC, "qgis"))
sys.path.insert(0, "/usr/share/qgis/python/plugins")
os.environ["PATH"] = BUILD + ":" + os.environ["PATH"]
from qgis.core import *  # noqa: F401,F403 (a picture script)
from qgis.PyQt.QtCore import QSize, QTimer
from qgis.PyQt.QtGui import QColor, QImage, QPainter
app = QgsApplication([], True)
app.initQgis()
from processing.core.Processing import Processing
Processing.initialize()
from panomap.provider import PanomapProvider
provider = PanomapProvider()
QgsApplication.processingRegistry().addProvider(provider)
import processing
# the footprint on the map
dem = QgsRasterLayer(SRC + "/data/mt_rainier_srtm3.tif", "dem")
res = processing.run("panomap:footprint", {"DEM": [dem], "SIZE": "1920x1080", "HEADING": 200,
                     "CAMERA": TMP + "/camera.gpkg", "FOOTPRINT": TMP + "/footprint.gpkg"})
fp = QgsVectorLayer(TMP + "/footprint.gpkg", "footprint", "ogr")
cam = QgsVectorLayer(TMP + "/camera.gpkg", "camera", "ogr")
hill = QgsHillshadeRenderer(dem.dataProvider(), 1, 315, 45)
hill.setZFactor(1 / 111000.0)  # metres of height over degrees of the plan
dem.setRenderer(hill)
line = QgsVectorLayer("LineString?crs=" + cam.crs().authid(), "sight", "memory")
c = next(cam.getFeatures())
f = QgsFeature()
f.setGeometry(QgsGeometry.fromPolylineXY([c.geometry().asPoint(), QgsPointXY(c["target_x"], c["target_y"])]))
line.dataProvider().addFeatures([f])
line.renderer().setSymbol(QgsLineSymbol.createSimple({"color": "40,40,40", "width": "0.5", "line_style": "dash"}))
sym = QgsFillSymbol.createSimple({"color": "200,60,30,60", "outline_color": "200,60,30", "outline_width": "0.8"})
fp.renderer().setSymbol(sym)
cam.renderer().setSymbol(QgsMarkerSymbol.createSimple({"color": "200,60,30", "size": "4", "outline_color": "white"}))
ms = QgsMapSettings()
ms.setLayers([cam, line, fp, dem])
ms.setDestinationCrs(dem.crs())
ext = dem.extent()
ext.grow(0.35 * ext.width())
ms.setExtent(ext)
ms.setOutputSize(QSize(900, 760))
ms.setBackgroundColor(QColor(255, 255, 255))
job = QgsMapRendererParallelJob(ms)
job.start(); job.waitForFinished()
job.renderedImage().copy(150, 60, 620, 600).save(OUT)
print("ok")
os._exit(0)
