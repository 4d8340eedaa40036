"""The "panomap" Processing provider and its algorithms."""
from qgis.core import QgsProcessingProvider

from .algorithms import FootprintAlgorithm, PaintAlgorithm, PreviewAlgorithm


class PanomapProvider(QgsProcessingProvider):
    def id(self):
        return "panomap"

    def name(self):
        return "panomap"

    def longName(self):  # noqa: N802
        return "panomap: panorama maps painted from GIS data"

    def loadAlgorithms(self):  # noqa: N802
        for alg in (PaintAlgorithm(), PreviewAlgorithm(), FootprintAlgorithm()):
            self.addAlgorithm(alg)
