"""Run inside QGIS (`qgis --code`, under Xvfb): the Paint panorama dialog as a PNG.

scripts/qgis-screenshots runs it; PANOMAP_SHOT names the PNG, PANOMAP_QGIS_DIR the plugin's
parent folder."""
import os
import sys

sys.path.insert(0, os.environ["PANOMAP_QGIS_DIR"])
from qgis.core import QgsApplication  # noqa: E402
from qgis.PyQt.QtCore import QTimer  # noqa: E402

from panomap.provider import PanomapProvider  # noqa: E402

provider = PanomapProvider()  # kept: PyQGIS would free a temporary
QgsApplication.processingRegistry().addProvider(provider)
import processing  # noqa: E402

dlg = processing.createAlgorithmDialog("panomap:paint")
dlg.resize(980, 820)
dlg.show()


def shoot():
    dlg.grab().save(os.environ["PANOMAP_SHOT"])
    os._exit(0)


QTimer.singleShot(4000, shoot)
