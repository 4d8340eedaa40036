#!/usr/bin/python3
"""The QGIS plugin (issue 42) under Debian's headless qgis_process, through scripts/qgis-process.

Each algorithm runs on the test data: the painting's size and its --stats, the preview's size,
and the footprint (in the DEM's CRS, containing the view's target). Bad input gets a clear
error: a wrong value carries the CLI's own line, and a missing panomap says so. A memory layer
(no file) is written to a temporary GeoPackage first (tests/qgis/memory_layer_test.py).

usage: plugin_test.py SOURCE_DIR BUILD_DIR
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

from osgeo import gdal, ogr, osr  # Debian's python3-gdal

gdal.UseExceptions()
ogr.UseExceptions()

SRC, BUILD = sys.argv[1], sys.argv[2]
DEM = os.path.join(SRC, "data", "test", "zion_srtm.tif")
QP = os.path.join(SRC, "scripts", "qgis-process")
failures = []


def check(ok, what):
    print(("ok: " if ok else "FAIL: ") + what)
    if not ok:
        failures.append(what)


def qgis(*args, env=None):
    e = dict(os.environ, PANOMAP_BUILD=BUILD)
    e.update(env or {})
    return subprocess.run([QP, "--json", "run"] + list(args), capture_output=True, text=True,
                          env=e, timeout=600)


def main():
    out = tempfile.mkdtemp(prefix="panomap-qgis-test-")

    listed = subprocess.run([QP, "list"], capture_output=True, text=True,
                            env=dict(os.environ, PANOMAP_BUILD=BUILD), timeout=300).stdout
    for alg in ("panomap:paint", "panomap:preview", "panomap:footprint"):
        check(alg in listed, "qgis_process lists " + alg)

    png, stats = os.path.join(out, "paint.png"), os.path.join(out, "paint.json")
    r = qgis("panomap:paint", "--DEM=" + DEM, "--SIZE=480x300", "--HEADING=200",
             "--STYLE=1", "--OUTPUT=" + png, "--STATS=" + stats)
    check(r.returncode == 0, "panomap:paint runs (%s)" % r.stderr.strip()[-300:])
    if r.returncode == 0:
        ds = gdal.Open(png)
        check((ds.RasterXSize, ds.RasterYSize) == (480, 300), "the painting is 480x300")
        s = json.load(open(stats))
        check(s["image"] == {"width": 480, "height": 300}, "the stats say 480x300")
        check(abs(s["camera"]["heading_deg"] - 200) < 1e-6, "the stats' heading is the one given")
        check(json.loads(r.stdout)["results"]["OUTPUT"] == png, "the OUTPUT result is the file")

    # Imagery of the same ground (issue 45): the palettes lean to its colours.
    img = os.path.join(SRC, "data", "test", "zion_landsat8_rgb_90m.tif")
    png2, stats2 = os.path.join(out, "imagery.png"), os.path.join(out, "imagery.json")
    r = qgis("panomap:paint", "--DEM=" + DEM, "--IMAGERY=" + img, "--SIZE=320x200",
             "--OUTPUT=" + png2, "--STATS=" + stats2)
    check(r.returncode == 0, "panomap:paint with IMAGERY runs (%s)" % r.stderr.strip()[-300:])
    if r.returncode == 0:
        s = json.load(open(stats2))
        check(s["palettes"].get("imagery", {}).get("path", "").endswith(".tif"),
              "the stats name the imagery")

    # A canopy cover of 20 % (issue 40): the forest keeps about a fifth of its trees.
    cover = os.path.join(out, "cover20.tif")
    zion = gdal.Open(DEM)
    c = gdal.GetDriverByName("GTiff").Create(cover, zion.RasterXSize, zion.RasterYSize, 1,
                                             gdal.GDT_Byte)
    c.SetGeoTransform(zion.GetGeoTransform())
    c.SetProjection(zion.GetProjection())
    c.GetRasterBand(1).Fill(20)
    c = None
    png3, stats3 = os.path.join(out, "cover.png"), os.path.join(out, "cover.json")
    r = qgis("panomap:paint", "--DEM=" + DEM, "--TREE_COVER=" + cover, "--SIZE=320x200",
             "--OUTPUT=" + png3, "--STATS=" + stats3)
    check(r.returncode == 0, "panomap:paint with TREE_COVER runs (%s)" % r.stderr.strip()[-300:])
    if r.returncode == 0:
        tc = json.load(open(stats3))["landcover"].get("tree_cover", {})
        check(tc.get("path", "").endswith(".tif") and abs(tc.get("forest_mean_percent", 0) - 20) < 2,
              "the stats name the tree cover, 20 %% over the forest (%s)" % tc)

    prev = os.path.join(out, "preview.png")
    r = qgis("panomap:preview", "--DEM=" + DEM, "--SIZE=320x180", "--OUTPUT=" + prev)
    check(r.returncode == 0, "panomap:preview runs (%s)" % r.stderr.strip()[-300:])
    if r.returncode == 0:
        ds = gdal.Open(prev)
        check((ds.RasterXSize, ds.RasterYSize) == (320, 180), "the preview is 320x180")

    cam, fp = os.path.join(out, "camera.gpkg"), os.path.join(out, "footprint.gpkg")
    r = qgis("panomap:footprint", "--DEM=" + DEM, "--SIZE=960x540", "--HEADING=0",
             "--CAMERA=" + cam, "--FOOTPRINT=" + fp)
    check(r.returncode == 0, "panomap:footprint runs (%s)" % r.stderr.strip()[-300:])
    if r.returncode == 0:
        cam_ds, fp_ds = ogr.Open(cam), ogr.Open(fp)  # kept open: their layers need them
        c, f = cam_ds.GetLayer(0), fp_ds.GetLayer(0)
        dem_srs = osr.SpatialReference(wkt=gdal.Open(DEM).GetProjection())
        same = ["IGNORE_DATA_AXIS_TO_SRS_AXIS_MAPPING=YES", "CRITERION=EQUIVALENT"]
        check(c.GetSpatialRef().IsSame(dem_srs, same) == 1, "the camera is in the DEM's CRS")
        check(f.GetSpatialRef().IsSame(dem_srs, same) == 1, "the footprint is in the DEM's CRS")
        camera = c.GetNextFeature()
        footprint = f.GetNextFeature()  # kept: its geometry is its own
        poly = footprint.GetGeometryRef()
        target = ogr.Geometry(ogr.wkbPoint)
        target.AddPoint_2D(camera.GetField("target_x"), camera.GetField("target_y"))
        check(poly.Contains(target), "the footprint contains the view's target")
        eye = camera.GetGeometryRef()
        check(eye.GetY() < target.GetY(), "looking north, the camera stands south of its target")
        check(not poly.Contains(eye), "the camera stands outside what it sees")

    bad = qgis("panomap:paint", "--DEM=" + DEM, "--SIZE=10x10", "--OUTPUT=" + os.path.join(
        out, "bad.png"))
    check(bad.returncode != 0 and "--size 10x10: expected WIDTHxHEIGHT" in bad.stdout + bad.stderr,
          "a wrong size fails with the CLI's line")
    check(not os.path.exists(os.path.join(out, "bad.png")), "and writes nothing")

    nowhere = qgis("panomap:paint", "--DEM=" + DEM, "--OUTPUT=" + os.path.join(out, "x.png"),
                   env={"PANOMAP_BUILD": "/nonexistent", "PATH": "/usr/bin:/bin"})
    text = nowhere.stdout + nowhere.stderr
    installed = os.path.exists("/usr/bin/panomap")
    check(installed or (nowhere.returncode != 0 and "panomap is not installed, or not on PATH"
                        in text), "a missing panomap gets one clear message")

    r = subprocess.run(["/usr/bin/python3", os.path.join(SRC, "tests", "qgis",
                                                         "memory_layer_test.py"), SRC, BUILD],
                       capture_output=True, text=True, timeout=600)
    print(r.stdout, end="")
    check(r.returncode == 0, "memory layers and a layer with no file (%s)" % r.stderr[-500:])

    z = subprocess.run([os.path.join(SRC, "scripts", "qgis-plugin-zip")], capture_output=True,
                       text=True, timeout=60)
    import zipfile
    names = zipfile.ZipFile(z.stdout.strip()).namelist() if z.returncode == 0 else []
    check("panomap/metadata.txt" in names and "panomap/__init__.py" in names
          and not any("__pycache__" in n for n in names),
          "scripts/qgis-plugin-zip packs the plugin folder for the plugin manager")

    if failures:
        print("the outputs are kept in " + out)
        sys.exit(1)
    shutil.rmtree(out, ignore_errors=True)


if __name__ == "__main__":
    main()
