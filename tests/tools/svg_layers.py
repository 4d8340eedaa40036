#!/usr/bin/env python3
"""Prints, as JSON, what an SVG from `panomap render -o map.svg` holds: its Inkscape layers in
order, and per layer its images, paths, uses and texts, and its objects (its own children: a
stroke is one, a path or a group of rim and core; the vector tests compare them with
--stats). Exits 1 when the file does not parse as XML."""
import json
import sys
import xml.etree.ElementTree as ET

SVG = "{http://www.w3.org/2000/svg}"
INK = "{http://www.inkscape.org/namespaces/inkscape}"

try:
    root = ET.parse(sys.argv[1]).getroot()
except ET.ParseError as e:
    print(f"{sys.argv[1]}: {e}", file=sys.stderr)
    sys.exit(1)
layers = []
for g in root.findall(SVG + "g"):
    if g.get(INK + "groupmode") != "layer":
        continue
    count = lambda tag: sum(1 for _ in g.iter(SVG + tag))
    layers.append({"label": g.get(INK + "label"), "image": count("image"), "path": count("path"),
                   "use": count("use"), "text": count("text"), "objects": len(list(g))})
print(json.dumps({"width": root.get("width"), "height": root.get("height"), "layers": layers}))
