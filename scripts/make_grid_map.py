#!/usr/bin/env python3
"""Writes scenarios/grid_map.pgm: the occupancy-grid map of scenarios/grid_map.json.

30 m x 30 m at 0.1 m per pixel (300 x 300), binary PGM (P5), ROS map_server values:
0 = occupied, 254 = free, 205 = unknown (occupancy 0.2 < occupied_thresh, so it counts as free).
The world origin [0, 0] is the lower-left pixel. A pixel is occupied when its centre lies in a
shape. Python standard library only; the output is deterministic, so re-running it reproduces
the committed file byte for byte.
"""
import math
import os
import sys

RESOLUTION = 0.1
SIZE = 300  # pixels per side
FREE, UNKNOWN, OCCUPIED = 254, 205, 0


def inside_box(x, y, x0, y0, x1, y1):
    return x0 <= x <= x1 and y0 <= y <= y1


def value_at(x, y):
    # Outer wall, 0.5 m thick.
    if not inside_box(x, y, 0.5, 0.5, 29.5, 29.5):
        return OCCUPIED
    # Central building: 0.4 m walls round an interior nobody has mapped (unknown).
    if inside_box(x, y, 9.0, 9.0, 21.0, 21.0):
        return UNKNOWN if inside_box(x, y, 9.4, 9.4, 20.6, 20.6) else OCCUPIED
    # Pillars (r = 0.4 m) along the outer wall, clear of the 8.5 m ring road's middle.
    for px, py in ((1.5, 12.0), (1.5, 20.0), (28.5, 10.0), (28.5, 18.0), (12.0, 1.5), (20.0, 1.5), (10.0, 28.5)):
        if math.hypot(x - px, y - py) <= 0.4:
            return OCCUPIED
    # A low kerb (a 45 degree wedge) in the north-west corner.
    if x + (30.0 - y) <= 3.0:
        return OCCUPIED
    return FREE


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "scenarios",
                                                            "grid_map.pgm")
    rows = []
    for r in range(SIZE):  # the first image row is the top of the map
        y = (SIZE - r - 0.5) * RESOLUTION
        rows.append(bytes(value_at((c + 0.5) * RESOLUTION, y) for c in range(SIZE)))
    header = b"P5\n# lastmile grid_map: 30 m x 30 m at 0.1 m, made by scripts/make_grid_map.py\n%d %d\n255\n" % (
        SIZE, SIZE)
    with open(out, "wb") as f:
        f.write(header + b"".join(rows))


if __name__ == "__main__":
    main()
