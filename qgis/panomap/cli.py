"""Running the panomap program: finding it, its keys, its progress lines and its error line.

The plugin is a client of the CLI and repeats nothing of it: the keys' names, ranges, defaults
and meanings come from `panomap keys --json`.
"""
import json
import os
import shutil
import subprocess
import threading

from qgis.core import QgsProcessingException

MISSING = ("panomap is not installed, or not on PATH: install the panomap package "
           "(sudo apt install ./panomap_*.deb), or run QGIS through scripts/qgis-process "
           "from a build")


def binary():
    """The panomap program: $PANOMAP_BINARY, else the first on PATH."""
    path = os.environ.get("PANOMAP_BINARY") or shutil.which("panomap")
    if not path or not os.access(path, os.X_OK):
        raise QgsProcessingException(MISSING)
    return path


_keys = {}


def keys():
    """Every scene key (`panomap keys --json`), by name; read once per program."""
    exe = binary()
    if exe not in _keys:
        try:
            out = subprocess.run([exe, "keys", "--json"], check=True, capture_output=True,
                                 text=True, timeout=60).stdout
        except (OSError, subprocess.SubprocessError) as e:
            raise QgsProcessingException("%s keys --json failed: %s" % (exe, e))
        _keys[exe] = {k["key"]: k for k in json.loads(out)}
    return _keys[exe]


def error_line(lines):
    """The CLI's one-line error ("panomap: error: ..."), else its last line."""
    for line in reversed(lines):
        if line.startswith("panomap: error:"):
            return line[len("panomap: "):]
    return lines[-1] if lines else "panomap failed with no message"


def run(args, feedback):
    """Runs panomap ARGS with --progress: its progress lines drive the feedback's bar, Cancel
    stops the process, and a failure raises the CLI's own error line."""
    cmd = [binary()] + args + ["--progress"]
    feedback.pushCommandInfo(" ".join(cmd))
    lines = []
    with subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                          text=True) as proc:
        stop = threading.Event()

        def watch():
            while not stop.wait(0.2):
                if feedback.isCanceled():
                    proc.terminate()
                    return

        watcher = threading.Thread(target=watch, daemon=True)
        watcher.start()
        for raw in proc.stderr:
            line = raw.rstrip("\n")
            parts = line.split()
            if len(parts) >= 3 and parts[0] == "panomap:" and parts[1] == "progress":
                try:
                    feedback.setProgress(100.0 * float(parts[2]))
                except ValueError:
                    pass
                continue
            lines.append(line)
            feedback.pushInfo(line)
        proc.wait()
        stop.set()
        watcher.join()
    if feedback.isCanceled():
        raise QgsProcessingException("canceled: panomap was stopped")
    if proc.returncode != 0:
        raise QgsProcessingException(error_line(lines))
