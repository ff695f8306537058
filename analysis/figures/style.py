"""The one set-up of matplotlib for every figure of the package: the file-only Agg backend (figures are
written as files, on machines without a display), the contact-number colours and the drawing unit.

    from .style import COLOURS, MM, plt

Every figure module imports pyplot from here, so the backend is chosen once, before pyplot loads.
"""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend)

MM = 1.0e3   # figures are drawn in mm (the dumps are SI)
# bulk particles with 6 contacts, fewer, more; wall particles (the paper's Figs. 1b and 2a)
COLOURS = {"six": "#f5d000", "fewer": "#d62728", "more": "#1f5fd6", "wall": "#9a9a9a"}

__all__ = ["COLOURS", "MM", "plt"]
