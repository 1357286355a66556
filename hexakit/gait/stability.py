"""Static stability: the support polygon and the stability margin (re-exported).

The functions live in :mod:`hexakit.kinematics.support`, beside the ground contact that
uses them (:mod:`hexakit.kinematics.contact`); this module keeps the old import path.
"""

from hexakit.kinematics.support import stability_margin, support_polygon

__all__ = ["stability_margin", "support_polygon"]
