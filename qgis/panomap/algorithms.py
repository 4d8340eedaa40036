"""panomap:paint, panomap:preview and panomap:footprint.

Layers are passed to the CLI as their files; a layer that is not file-based (a memory layer, a
database table, a layer with a subset or one layer of several in a file) is first written to a
temporary GeoPackage or GeoTIFF.
"""
import os
import tempfile

from qgis.core import (
    QgsFeatureSink,
    QgsProcessing,
    QgsProcessingAlgorithm,
    QgsProcessingException,
    QgsProcessingParameterBoolean,
    QgsProcessingParameterEnum,
    QgsProcessingParameterFeatureSink,
    QgsProcessingParameterFile,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterMultipleLayers,
    QgsProcessingParameterNumber,
    QgsProcessingParameterRasterLayer,
    QgsProcessingParameterString,
    QgsRasterFileWriter,
    QgsRasterLayer,
    QgsRasterPipe,
    QgsVectorFileWriter,
    QgsVectorLayer,
)

from . import cli

STYLES = ["berann", "niehues"]
# The camera and light keys the algorithms offer, each automatic unless given.
VIEW_KEYS = [
    ("HEADING", "camera.heading_deg", "Heading (compass direction the view looks toward)"),
    ("TILT", "camera.tilt_deg", "Tilt below the horizontal"),
    ("DISTANCE", "camera.distance_m", "Distance from the eye to the terrain's centre (m)"),
    ("FOV", "camera.fov_deg", "Horizontal field of view"),
    ("EXAGGERATION_LOW", "terrain.exaggeration_low", "Vertical exaggeration, lowest terrain"),
    ("EXAGGERATION_HIGH", "terrain.exaggeration_high", "Vertical exaggeration, highest terrain"),
    ("LIGHT_AZIMUTH", "light.azimuth_deg", "Light azimuth (where the light comes from)"),
    ("LIGHT_ALTITUDE", "light.altitude_deg", "Light altitude above the horizon"),
]


def _file_of(source):
    """The file behind a layer source, or None when it is more than a plain file."""
    if "|" in source or "?" in source:
        return None
    return source if os.path.isfile(source) else None


def layer_file(layer, workdir, feedback, index):
    """The layer's own file, or a temporary copy of what it holds."""
    if not layer.isValid():
        raise QgsProcessingException("%s: the layer cannot be read (its source is %s)"
                                     % (layer.name(), layer.source()))
    provider = layer.dataProvider().name() if layer.dataProvider() else ""
    own = _file_of(layer.source()) if provider in ("gdal", "ogr") else None
    if own:
        return own
    if isinstance(layer, QgsRasterLayer):
        path = os.path.join(workdir, "layer_%d.tif" % index)
        writer = QgsRasterFileWriter(path)
        pipe = QgsRasterPipe()
        if not pipe.set(layer.dataProvider().clone()):
            raise QgsProcessingException("%s: cannot read this raster layer" % layer.name())
        err = writer.writeRaster(pipe, layer.width(), layer.height(), layer.extent(), layer.crs())
        if err != QgsRasterFileWriter.NoError:
            raise QgsProcessingException("%s: could not write it to a GeoTIFF for panomap"
                                         % layer.name())
    elif isinstance(layer, QgsVectorLayer):
        path = os.path.join(workdir, "layer_%d.gpkg" % index)
        options = QgsVectorFileWriter.SaveVectorOptions()
        options.driverName = "GPKG"
        err = QgsVectorFileWriter.writeAsVectorFormatV3(layer, path, layer.transformContext(),
                                                        options)
        if err[0] != QgsVectorFileWriter.NoError:
            raise QgsProcessingException("%s: could not write it to a GeoPackage for panomap (%s)"
                                         % (layer.name(), err[1]))
    else:
        raise QgsProcessingException("%s: neither a raster nor a vector layer" % layer.name())
    feedback.pushInfo("%s is not a plain file: written to %s" % (layer.name(), path))
    return path


class _Base(QgsProcessingAlgorithm):
    """What every panomap algorithm takes: the layers, the style, the size, the view's keys."""

    default_size = "1920x1080"

    def createInstance(self):  # noqa: N802
        return type(self)()

    def group(self):
        return "panomap"

    def groupId(self):  # noqa: N802
        return "panomap"

    def add_inputs(self, layers=True):
        self.addParameter(QgsProcessingParameterMultipleLayers(
            "DEM", "DEM (one raster, or tiles to mosaic)", QgsProcessing.TypeRaster))
        if layers:
            self.addParameter(QgsProcessingParameterMultipleLayers(
                "LANDCOVER", "Land cover: rasters or polygons, in order (later ones override)",
                QgsProcessing.TypeMapLayer, optional=True))
            self.addParameter(QgsProcessingParameterRasterLayer(
                "TREE_COVER", "Tree canopy cover in percent: thins the forest's trees",
                optional=True))
            self.addParameter(QgsProcessingParameterRasterLayer(
                "IMAGERY", "Imagery of the same ground (satellite or aerial RGB): the "
                "palettes lean to its colours", optional=True))
            self.addParameter(QgsProcessingParameterMultipleLayers(
                "LABELS", "Names to paint (points with a name field)",
                QgsProcessing.TypeVectorAnyGeometry, optional=True))
            self.addParameter(QgsProcessingParameterBoolean(
                "AUTO_SUMMITS", "Name the DEM's prominent summits", defaultValue=False))
        self.addParameter(QgsProcessingParameterEnum("STYLE", "Style", options=STYLES,
                                                     defaultValue=0))
        self.addParameter(QgsProcessingParameterString(
            "SIZE", "Size WIDTHxHEIGHT in pixels", defaultValue=self.default_size,
            optional=True))
        try:
            keys = cli.keys()
        except QgsProcessingException:
            keys = {}  # no panomap here: the algorithm says so when it runs
        for name, key, title in VIEW_KEYS:
            k = keys.get(key, {})
            default = k.get("default", "auto")
            empty = "automatic" if default == "auto" else "the style's, %s" % default
            p = QgsProcessingParameterNumber(name, "%s (empty: %s)" % (title, empty),
                                             QgsProcessingParameterNumber.Double,
                                             optional=True)
            if "min" in k:
                p.setMinimum(k["min"])
            if "max" in k:
                p.setMaximum(k["max"])
            p.setHelp(k.get("meaning", ""))
            self.addParameter(p)
        self.addParameter(QgsProcessingParameterFile(
            "SCENE", "Scene file (.toml)", extension="toml", optional=True))

    def common_args(self, parameters, context, feedback, workdir, layers=True):
        dems = self.parameterAsLayerList(parameters, "DEM", context)
        if not dems:
            raise QgsProcessingException("DEM: give at least one raster layer")
        args = [layer_file(l, workdir, feedback, i) for i, l in enumerate(dems)]
        if layers:
            for i, l in enumerate(self.parameterAsLayerList(parameters, "LANDCOVER", context)):
                args += ["--landcover", layer_file(l, workdir, feedback, 100 + i)]
            cover = self.parameterAsRasterLayer(parameters, "TREE_COVER", context)
            if cover is not None:
                args += ["--tree-cover", layer_file(cover, workdir, feedback, 400)]
            imagery = self.parameterAsRasterLayer(parameters, "IMAGERY", context)
            if imagery is not None:
                args += ["--imagery", layer_file(imagery, workdir, feedback, 300)]
            for i, l in enumerate(self.parameterAsLayerList(parameters, "LABELS", context)):
                args += ["--labels", layer_file(l, workdir, feedback, 200 + i)]
            if self.parameterAsBoolean(parameters, "AUTO_SUMMITS", context):
                args += ["--labels", "auto"]
        args += ["--style", STYLES[self.parameterAsEnum(parameters, "STYLE", context)]]
        size = self.parameterAsString(parameters, "SIZE", context).strip()
        if size:
            args += ["--size", size]
        for name, key, _ in VIEW_KEYS:
            if parameters.get(name) not in (None, ""):
                value = self.parameterAsDouble(parameters, name, context)
                args += ["--set", "%s=%r" % (key, value)]
        scene = self.parameterAsFile(parameters, "SCENE", context)
        if scene:
            args += ["--scene", scene]
        return args


class PaintAlgorithm(_Base):
    def name(self):
        return "paint"

    def displayName(self):  # noqa: N802
        return "Paint panorama"

    def shortHelpString(self):  # noqa: N802
        return ("Paints a panorama map of the DEM with the land cover and names given, "
                "as PNG, TIFF (16-bit), SVG or PDF, and writes panomap's --stats report.")

    def initAlgorithm(self, config=None):  # noqa: N802
        self.add_inputs()
        self.addParameter(QgsProcessingParameterString(
            "PRINT", "Or a print size WIDTHxHEIGHT with cm, mm or in (e.g. 50x35cm)",
            optional=True))
        self.addParameter(QgsProcessingParameterNumber(
            "DPI", "Print resolution (dpi)", QgsProcessingParameterNumber.Double,
            optional=True, minValue=1, maxValue=10000))
        self.addParameter(QgsProcessingParameterFileDestination(
            "OUTPUT", "Painting", "PNG (*.png);;TIFF (*.tif);;SVG (*.svg);;PDF (*.pdf)"))
        self.addParameter(QgsProcessingParameterFileDestination(
            "STATS", "Report (--stats JSON)", "JSON (*.json)", optional=True,
            createByDefault=True))

    def processAlgorithm(self, parameters, context, feedback):  # noqa: N802
        with tempfile.TemporaryDirectory(prefix="panomap-qgis-") as workdir:
            args = ["render"] + self.common_args(parameters, context, feedback, workdir)
            prn = self.parameterAsString(parameters, "PRINT", context).strip()
            if prn:
                i = args.index("--size") if "--size" in args else -1
                if i >= 0:
                    del args[i:i + 2]
                args += ["--print", prn]
            if parameters.get("DPI") not in (None, ""):
                args += ["--dpi", "%r" % self.parameterAsDouble(parameters, "DPI", context)]
            out = self.parameterAsFileOutput(parameters, "OUTPUT", context)
            stats = self.parameterAsFileOutput(parameters, "STATS", context)
            args += ["-o", out, "--quiet"]
            if stats:
                args += ["--stats", stats]
            self.extra_args(args)
            cli.run(args, feedback)
        return {"OUTPUT": out, "STATS": stats}

    def extra_args(self, args):
        pass


class PreviewAlgorithm(PaintAlgorithm):
    default_size = "1280x720"

    def name(self):
        return "preview"

    def displayName(self):  # noqa: N802
        return "Preview"

    def shortHelpString(self):  # noqa: N802
        return ("The same painting quickly, at the preview size (1280x720 unless given), on a "
                "DEM read at about the picture's resolution (panomap render --preview).")

    def extra_args(self, args):
        args.append("--preview")


class FootprintAlgorithm(_Base):
    def name(self):
        return "footprint"

    def displayName(self):  # noqa: N802
        return "View footprint"

    def shortHelpString(self):  # noqa: N802
        return ("Where the camera of the view stands (a point, with its heading, tilt, distance "
                "and field of view) and the ground the panorama sees (a polygon), in the DEM's "
                "CRS, so you can see on the map what the panorama will show.")

    def initAlgorithm(self, config=None):  # noqa: N802
        self.add_inputs(layers=False)
        self.addParameter(QgsProcessingParameterFeatureSink(
            "CAMERA", "Camera", QgsProcessing.TypeVectorPoint))
        self.addParameter(QgsProcessingParameterFeatureSink(
            "FOOTPRINT", "Footprint", QgsProcessing.TypeVectorPolygon))

    def processAlgorithm(self, parameters, context, feedback):  # noqa: N802
        with tempfile.TemporaryDirectory(prefix="panomap-qgis-") as workdir:
            view = os.path.join(workdir, "view.gpkg")
            args = ["footprint"] + self.common_args(parameters, context, feedback, workdir,
                                                    layers=False)
            cli.run(args + ["-o", view, "--quiet"], feedback)
            result = {}
            for name, layer_name in (("CAMERA", "camera"), ("FOOTPRINT", "footprint")):
                src = QgsVectorLayer("%s|layername=%s" % (view, layer_name), layer_name, "ogr")
                if not src.isValid():
                    raise QgsProcessingException("panomap wrote no %s layer" % layer_name)
                sink, dest = self.parameterAsSink(parameters, name, context, src.fields(),
                                                  src.wkbType(), src.crs())
                if sink is None:
                    raise QgsProcessingException(self.invalidSinkError(parameters, name))
                for f in src.getFeatures():
                    sink.addFeature(f, QgsFeatureSink.FastInsert)
                result[name] = dest
                del src
        return result
