"""panomap for QGIS (issue 42): a Processing provider that runs the panomap program."""


def classFactory(iface):  # noqa: N802 (QGIS's name)
    from .plugin import PanomapPlugin
    return PanomapPlugin(iface)
