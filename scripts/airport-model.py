#!/usr/bin/env python3
"""Generate the airport case study's geometry (fixtures/airport/*.rad) for annual-glare.

A model in the spirit of the seed paper's airport (Jakubiec & Reinhart 2014; the original
DOT model is not public). Every dimension is an assumption written in
fixtures/airport/README.md. Coordinates: metres, x east, y north, z up; the origin is the
centre of the parking structure's footprint at ground level.

Run from the repository root: python3 scripts/airport-model.py (it rewrites the .rad files;
they are committed, so the study and CI need no Python).
"""
import math
import os

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "fixtures", "airport")

# --- the parking structure and its PV array -------------------------------------------
DECK_X = (-40.0, 40.0)      # east-west extent of the structure (m)
DECK_Y = (-110.0, 110.0)    # north-south extent (m)
STOREY = 3.0                # five storeys
ROOF_Z = 5 * STOREY
PANEL_W = 1.0               # along the row (east-west), m
PANEL_L = 1.65              # up the slope, m
PANEL_GAP = 0.05            # between neighbours in a row
TILT = 15.0                 # degrees, facing south (design)
MOUNT = 0.5                 # lower edge above the roof, m
ROWS = ["A1", "A2", "A3", "B1", "B2", "B3", "C1", "C2", "C3"]  # south to north
SUBROWS = 5                 # lines of panels in each named row
PER_LINE = 55               # panels in a line; three rows get one more (2,478 in all)
EXTRA = {"A1", "B1", "C1"}


def poly(mod, name, pts):
    coords = "  ".join("%.4f %.4f %.4f" % p for p in pts)
    return "%s polygon %s 0 0 %d  %s\n" % (mod, name, 3 * len(pts), coords)


def box(mod, name, x0, x1, y0, y1, z0, z1):
    """A closed box of six outward-facing polygons (genbox's faces)."""
    c = lambda i, j, k: ((x0, x1)[i], (y0, y1)[j], (z0, z1)[k])
    faces = {
        "bot": [c(0, 0, 0), c(0, 1, 0), c(1, 1, 0), c(1, 0, 0)],
        "top": [c(0, 0, 1), c(1, 0, 1), c(1, 1, 1), c(0, 1, 1)],
        "s": [c(0, 0, 0), c(1, 0, 0), c(1, 0, 1), c(0, 0, 1)],
        "n": [c(1, 1, 0), c(0, 1, 0), c(0, 1, 1), c(1, 1, 1)],
        "w": [c(0, 1, 0), c(0, 0, 0), c(0, 0, 1), c(0, 1, 1)],
        "e": [c(1, 0, 0), c(1, 1, 0), c(1, 1, 1), c(1, 0, 1)],
    }
    return "".join(poly(mod, "%s.%s" % (name, f), p) for f, p in faces.items())


def panel(cx, cy, facing):
    """The four corners of a panel centred at (cx, cy) in plan, tilted TILT degrees toward
    `facing` ('S' or 'E'), counter-clockwise seen from the front (normal up and out)."""
    t = math.radians(TILT)
    h = PANEL_L * math.cos(t)   # plan depth
    dz = PANEL_L * math.sin(t)
    z0, z1 = ROOF_Z + MOUNT, ROOF_Z + MOUNT + dz
    w = PANEL_W / 2
    if facing == "S":
        # low edge on the south
        return [(cx - w, cy - h / 2, z0), (cx + w, cy - h / 2, z0),
                (cx + w, cy + h / 2, z1), (cx - w, cy + h / 2, z1)]
    # facing east: low edge on the east; the panel's long side runs north-south
    return [(cx + h / 2, cy - w, z0), (cx + h / 2, cy + w, z0),
            (cx - h / 2, cy + w, z1), (cx - h / 2, cy - w, z1)]


def array(facing):
    """The 2,478 panels. Facing south: each named row is a north-south band of SUBROWS
    east-west lines. Facing east (the remediation): the same bands, the lines turned to run
    north-south (23 panels each), every panel tilted toward the east."""
    out = []
    band = (DECK_Y[1] - DECK_Y[0]) / len(ROWS)
    pitch = band / SUBROWS
    n = 0
    for r, row in enumerate(ROWS):
        count = SUBROWS * PER_LINE + (1 if row in EXTRA else 0)
        y0 = DECK_Y[0] + r * band
        if facing == "S":
            centres = []
            for s in range(SUBROWS):
                line = PER_LINE + (1 if (row in EXTRA and s == 0) else 0)
                span = line * (PANEL_W + PANEL_GAP)
                cy = y0 + (s + 0.5) * pitch
                centres += [(-span / 2 + (i + 0.5) * (PANEL_W + PANEL_GAP), cy)
                            for i in range(line)]
        else:
            per = 23
            lines = (count + per - 1) // per
            xp = 5.0
            centres = []
            for i in range(count):
                ln, j = divmod(i, per)
                cx = (ln - (lines - 1) / 2) * xp
                cy = y0 + band / 2 + (j - (per - 1) / 2) * (PANEL_W + PANEL_GAP)
                centres.append((cx, cy))
        for k, (cx, cy) in enumerate(centres):
            n += 1
            out.append(poly("pv_glass", "%s.panel%03d" % (row, k + 1), panel(cx, cy, facing)))
    assert n == 2478, n
    return out


def write(name, header, lines):
    with open(os.path.join(OUT, name), "w") as f:
        f.write(header)
        f.writelines(lines)


def runway(mod, name, x0, y0, heading_deg, length, width, z=0.02):
    """A runway strip from (x0, y0) along a heading (degrees from north, clockwise)."""
    a = math.radians(heading_deg)
    d = (math.sin(a), math.cos(a))
    p = (d[1], -d[0])
    hw = width / 2
    x1, y1 = x0 + d[0] * length, y0 + d[1] * length
    pts = [(x0 - p[0] * hw, y0 - p[1] * hw, z), (x0 + p[0] * hw, y0 + p[1] * hw, z),
           (x1 + p[0] * hw, y1 + p[1] * hw, z), (x1 - p[0] * hw, y1 - p[1] * hw, z)]
    # counter-clockwise seen from above
    cross = (pts[1][0] - pts[0][0]) * (pts[2][1] - pts[0][1]) - \
        (pts[1][1] - pts[0][1]) * (pts[2][0] - pts[0][0])
    if cross < 0:
        pts.reverse()
    return poly(mod, name, pts)


def main():
    os.makedirs(OUT, exist_ok=True)
    head = "# generated by scripts/airport-model.py (see fixtures/airport/README.md)\n"
    write("pv_array.rad", head + "# 2,478 panels facing south, tilted %g deg; identifiers "
          "ROW.panelNNN carry the row (A1..C3)\n" % TILT, array("S"))
    write("pv_array_east.rad", head + "# the remediation: every panel turned 90 deg to face "
          "east (same tilt, same plan positions)\n", array("E"))

    site = []
    # the parking structure: a box with its roof deck at ROOF_Z
    site.append(box("concrete", "garage", DECK_X[0], DECK_X[1], DECK_Y[0], DECK_Y[1],
                    0.0, ROOF_Z))
    # the control tower: a shaft, the cab floor and roof on thin posts (the cab's glazing is
    # left out: see README), west of the parking structure
    tx, ty = TOWER
    site.append(box("concrete", "tower_shaft", tx - 4, tx + 4, ty - 4, ty + 4, 0.0,
                    CAB_FLOOR - 0.3))
    site.append(box("concrete", "cab_floor", tx - 6, tx + 6, ty - 6, ty + 6, CAB_FLOOR - 0.3,
                    CAB_FLOOR))
    site.append(box("metal_roof", "cab_roof", tx - 6.5, tx + 6.5, ty - 6.5, ty + 6.5,
                    CAB_FLOOR + 4.0, CAB_FLOOR + 4.4))
    for i, (px, py) in enumerate([(-6, -6), (6, -6), (6, 6), (-6, 6)]):
        sx, sy = tx + px, ty + py
        site.append(box("mullion", "cab_post%d" % i, sx - 0.1 * (1 if px > 0 else -1) - 0.1,
                        sx + 0.1, sy - 0.2, sy + 0.2, CAB_FLOOR, CAB_FLOOR + 4.0))
    # the taxiway (east of the structure, 2,900 m north-south), runways 17/35 and 6/24
    site.append(runway("asphalt", "taxiway", TAXI_X, -1450.0, 0.0, 2900.0, 23.0))
    site.append(runway("asphalt", "runway_17_35", RWY35[0], RWY35[1], 0.0, RWY_17_35_LEN,
                       46.0, 0.03))
    site.append(runway("asphalt", "runway_6_24", RWY6[0], RWY6[1], 60.0, RWY_6_24_LEN, 46.0,
                       0.04))
    # surrounding buildings: terminal, hangars, an office block, a rental-car building
    for name, b in BUILDINGS.items():
        site.append(box("facade", name, *b))
    site.append(poly("grass", "ground", [(-6000, -6000, 0), (6000, -6000, 0),
                                         (6000, 6000, 0), (-6000, 6000, 0)]))
    write("site.rad", head + "# parking structure, tower, taxiway, runways, buildings, "
          "ground\n", site)


# the tower: WEST of the structure (the morning sun reflects toward it), cab floor height
TOWER = (-150.0, 5.0)
CAB_FLOOR = 40.0
TAXI_X = 160.0
# runway thresholds (landing ends): 35 at the south end of 17/35, 6 at the south-west end
RWY_17_35_LEN = 2819.0      # 9,250 ft
RWY_6_24_LEN = 2332.0       # 7,651 ft
RWY35 = (420.0, -1400.0)
RWY6 = (-300.0, -1900.0)
BUILDINGS = {
    "terminal": (-120.0, 60.0, 160.0, 330.0, 0.0, 14.0),
    "hangar_1": (-40.0, 40.0, -330.0, -240.0, 0.0, 16.0),
    "hangar_2": (60.0, 120.0, -330.0, -250.0, 0.0, 12.0),
    "office": (-260.0, -220.0, -120.0, -60.0, 0.0, 20.0),
    "rental_cars": (-260.0, -210.0, 60.0, 140.0, 0.0, 8.0),
}

if __name__ == "__main__":
    main()
