"""Discs of a dump frame drawn to scale, coloured by contact number (the paper's Figs. 1b and 2a style).

    discs = DiscArtist(ax, frame)          # one EllipseCollection in data units (mm), periodic images at the
    discs.update(next_frame)               # x edges; update() moves and recolours the same artist
    marker = CoreMarker(ax); marker.update(find_core(frame))
    draw_defects(ax, find_defects(frame))  # every dislocation, point defect and disordered cluster

Colours: bulk particles with 6 contacts yellow, fewer red, more blue; wall particles (types 2, 3; the dump's
coordination of walls is 0 because compute coord/mean reports only its group) grey. Lengths are drawn in mm
(dumps are SI).
"""
import matplotlib.patheffects as pe
import numpy as np
from matplotlib.collections import EllipseCollection
from matplotlib.colors import to_rgba

from ..io.atom_types import BULK_TYPES
from .style import COLOURS, MM

_RGBA = {k: np.array(to_rgba(v)) for k, v in COLOURS.items()}
OFFSCREEN = -1.0e9   # where unused periodic-image slots are parked


def contact_colours(frame, ideal=6):
    """(N, 4) RGBA per particle of the frame: bulk 6 contacts yellow, fewer red, more blue; walls grey."""
    c = frame["columns"]
    bulk = np.isin(c["type"], BULK_TYPES)
    z = np.rint(c["c_coord"]) if "c_coord" in c else np.full(len(c["type"]), float(ideal))
    rgba = np.tile(_RGBA["wall"], (len(z), 1))
    rgba[bulk & (z == ideal)] = _RGBA["six"]
    rgba[bulk & (z < ideal)] = _RGBA["fewer"]
    rgba[bulk & (z > ideal)] = _RGBA["more"]
    return rgba


def contact_counts(frame, ideal=6):
    """{'six', 'fewer', 'more'}: how many bulk particles have 6, fewer, more contacts."""
    c = frame["columns"]
    bulk = np.isin(c["type"], BULK_TYPES)
    z = np.rint(c["c_coord"]) if "c_coord" in c else np.full(len(c["type"]), float(ideal))
    return {"six": int(np.sum(bulk & (z == ideal))), "fewer": int(np.sum(bulk & (z < ideal))),
            "more": int(np.sum(bulk & (z > ideal)))}


def _layout(frame, n_images):
    """Centres (mm), diameters (mm) and colours of the frame's particles followed by n_images slots for the
    periodic images of particles sticking out of the box in x (unused slots parked off screen)."""
    c = frame["columns"]
    (xlo, xhi) = frame["box"][0]
    length = xhi - xlo
    x, y, r = c["x"], c["y"], c["radius"]
    rgba = contact_colours(frame)
    left, right = np.nonzero(x - r < xlo)[0], np.nonzero(x + r > xhi)[0]
    idx = np.concatenate([left, right])
    shift = np.concatenate([np.full(len(left), length), np.full(len(right), -length)])
    if len(idx) > n_images:
        idx, shift = idx[:n_images], shift[:n_images]    # (only if the caller sized the slots too small)
    n = len(x)
    xy = np.full((n + n_images, 2), OFFSCREEN)
    xy[:n, 0], xy[:n, 1] = x * MM, y * MM
    xy[n:n + len(idx), 0] = (x[idx] + shift) * MM
    xy[n:n + len(idx), 1] = y[idx] * MM
    diam = np.full(n + n_images, 2.0 * float(np.max(r)) * MM if n else 0.0)
    diam[:n] = 2.0 * r * MM
    diam[n:n + len(idx)] = 2.0 * r[idx] * MM
    colours = np.zeros((n + n_images, 4))
    colours[:n] = rgba
    colours[n:n + len(idx)] = rgba[idx]
    return xy, diam, colours


def image_slots(frame, margin=1.5):
    """A generous number of periodic-image slots for frames like this one: its own number of images times
    margin plus 16, and at least four per row of particles (rows estimated as box height / mean diameter)."""
    c = frame["columns"]
    (xlo, xhi), (ylo, yhi) = frame["box"][0], frame["box"][1]
    k = int(np.sum(c["x"] - c["radius"] < xlo) + np.sum(c["x"] + c["radius"] > xhi))
    rows = int((yhi - ylo) / (2.0 * float(np.mean(c["radius"])))) + 2 if len(c["radius"]) else 0
    return max(int(margin * k) + 16, 4 * rows)


class DiscArtist:
    """The particles of a frame as one EllipseCollection of true-size discs (mm) on `ax`; update(frame)
    moves and recolours the same artist (for animations: no new artists per frame). Particles are assumed
    to keep their number and order (dumps written with 'sort id')."""

    def __init__(self, ax, frame, n_images=None, edge_width=0.25, edge_colour="k", zorder=1):
        self.ax = ax
        self.n = int(frame["natoms"])
        self.n_images = image_slots(frame) if n_images is None else int(n_images)
        xy, diam, colours = _layout(frame, self.n_images)
        self._diam = diam
        self.collection = EllipseCollection(diam, diam, np.zeros_like(diam), units="xy", offsets=xy,
                                            offset_transform=ax.transData, facecolors=colours,
                                            edgecolors=edge_colour, linewidths=edge_width, zorder=zorder)
        ax.add_collection(self.collection)
        (xlo, xhi), (ylo, yhi) = frame["box"][0], frame["box"][1]
        ax.set_xlim(xlo * MM, xhi * MM)
        ax.set_ylim(ylo * MM, yhi * MM)
        ax.set_aspect("equal")

    def update(self, frame):
        if int(frame["natoms"]) != self.n:
            raise ValueError(f"frame has {frame['natoms']} particles, the artist {self.n}")
        xy, diam, colours = _layout(frame, self.n_images)
        self.collection.set_offsets(xy)
        self.collection.set_facecolor(colours)
        if not np.array_equal(diam, self._diam):
            # image slots changed hands between particles of different sizes (not in this study's crystals)
            self._diam = diam
            if hasattr(self.collection, "set_widths"):
                self.collection.set_widths(diam)
                self.collection.set_heights(diam)
            else:   # matplotlib < 3.8 has no setter: its half-axes arrays
                self.collection._widths = 0.5 * diam
                self.collection._heights = 0.5 * diam


class CoreMarker:
    """The dislocation core drawn as ⊥ (white halo), its foot on the upper interface row above the core's
    (x, y) so that the red particles stay visible; hidden when the core is None."""

    def __init__(self, ax, fontsize=24, colour="k", zorder=5):
        self.text = ax.text(0.0, 0.0, r"$\perp$", fontsize=fontsize, color=colour, ha="center", va="bottom",
                            zorder=zorder, path_effects=[pe.withStroke(linewidth=3, foreground="w")])
        self.text.set_visible(False)

    def update(self, core):
        if core is None:
            self.text.set_visible(False)
        else:
            lift = 0.5 * np.sqrt(3.0) / 2.0 * core.spacing + 0.5 * core.spacing    # row centre + a radius
            self.text.set_position((core.x * MM, (core.y + lift) * MM))
            self.text.set_visible(True)


def draw_defects(ax, defects, fontsize=12, zorder=6):
    """The defects of analysis.measures.defects.find_defects on an axis (mm): ⊥ at each dislocation of the relaxed
    bicrystal's sign (Burgers vector along -x: the upper crystal's extra half-row, paper Fig. 1), upside down
    (⊤) for the opposite sign; a black circle around each point defect; a dashed black rectangle around each
    disordered cluster. Returns the artists."""
    from matplotlib.patches import Circle, Rectangle
    a, h = defects.spacing, np.sqrt(3.0) / 2.0 * defects.spacing
    halo = [pe.withStroke(linewidth=3, foreground="w")]
    artists = []
    for d in defects.defects:
        if d.kind == "dislocation":
            # b along x in lattice units: n1 + n2/2 (a2 has x component a/2)
            symbol = r"$\perp$" if d.burgers[0] + 0.5 * d.burgers[1] <= 0 else r"$\top$"
            artists.append(ax.text(d.x * MM, d.y * MM, symbol, fontsize=fontsize, color="k", ha="center",
                                   va="center", zorder=zorder, path_effects=halo))
        elif d.kind == "point":
            artists.append(ax.add_patch(Circle((d.x * MM, d.y * MM), 1.5 * a * MM, fill=False, ec="k", lw=0.8,
                                               zorder=zorder)))
        else:
            w, hh = (d.extent_x + 2.0) * a * MM, (d.extent_y + 2.0) * h * MM
            artists.append(ax.add_patch(Rectangle((d.x * MM - w / 2, d.y * MM - hh / 2), w, hh, fill=False,
                                                  ec="k", ls="--", lw=0.8, zorder=zorder)))
    return artists
