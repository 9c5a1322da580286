#!/usr/bin/env python3
"""Draws the built-in maps into maps/*.pgm (plain-text PGM, editable by hand or in any image editor).

Pixel value 0 = outside the area or obstacle, k >= 1 = inside at density level k. Every map is
100 x 100 cells; a cell is inside when its centre is inside the shape. Run again after editing a shape:
    python3 scripts/make_maps.py
Large maps for the simulator's scale benchmark (bench/sim_scale.sh), as binary PGM:
    python3 scripts/make_maps.py --disc SIDE OUT.pgm     (a disc of radius SIDE / 2 - 2 on SIDE x SIDE cells)
"""
import math
import os
import sys

SIZE = 100


def polygon_contains(poly, x, y):
    inside = False
    n = len(poly)
    for i in range(n):
        x1, y1 = poly[i]
        x2, y2 = poly[(i + 1) % n]
        if (y1 > y) != (y2 > y):
            if x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
                inside = not inside
    return inside


def star(cx, cy, outer, inner):
    pts = []
    for k in range(10):
        r = outer if k % 2 == 0 else inner
        a = -math.pi / 2 + k * math.pi / 5
        pts.append((cx + r * math.cos(a), cy + r * math.sin(a)))
    return pts


def disc(cx, cy, r):
    return lambda x, y: (x - cx) ** 2 + (y - cy) ** 2 <= r * r


def poly(points):
    return lambda x, y: polygon_contains(points, x, y)


def rect(x0, y0, x1, y1):
    return lambda x, y: x0 <= x <= x1 and y0 <= y <= y1


def ellipse(cx, cy, rx, ry):
    return lambda x, y: ((x - cx) / rx) ** 2 + ((y - cy) / ry) ** 2 <= 1


def union(*shapes):
    return lambda x, y: any(s(x, y) for s in shapes)


def minus(shape, *holes):
    return lambda x, y: shape(x, y) and not any(h(x, y) for h in holes)


def render(levels, size=SIZE):
    """levels: list of (shape, level), later entries drawn over earlier ones."""
    grid = [[0] * size for _ in range(size)]
    for r in range(size):
        for c in range(size):
            x, y = c + 0.5, r + 0.5
            for shape, level in levels:
                if shape(x, y):
                    grid[r][c] = level
    return grid


def write(name, grid, comment):
    path = os.path.join(os.path.dirname(__file__), "..", "maps", name + ".pgm")
    maxval = max(1, max(max(row) for row in grid))
    with open(path, "w") as f:
        f.write("P2\n# %s\n# 0 = outside/obstacle, k >= 1 = inside at density level k\n" % comment)
        f.write("%d %d\n%d\n" % (len(grid[0]), len(grid), maxval))
        for row in grid:
            f.write(" ".join(str(v) for v in row) + "\n")
    inside = sum(1 for row in grid for v in row if v > 0)
    print("%-26s %5d inside cells  %s" % (name + ".pgm", inside, comment))


STAR = star(50, 53, 48, 48 * 0.382)

MAPS = {
    "circle": ("Map 1: circle, radius 45", [(disc(50, 50, 45), 1)]),
    "star": ("Map 2: five-pointed star, outer radius 48", [(poly(STAR), 1)]),
    "star_obstacles": (
        "Map 3: star with two round obstacles",
        [(minus(poly(STAR), disc(40, 58, 5), disc(61, 45, 4)), 1)],
    ),
    "irregular_obstacles": (
        "Map 4: irregular area with three obstacles",
        [
            (
                minus(
                    poly([(8, 20), (30, 6), (55, 14), (80, 5), (94, 30), (85, 52), (95, 78), (70, 94),
                          (45, 82), (22, 95), (6, 70), (16, 46)]),
                    disc(35, 35, 6), rect(58, 40, 70, 52), disc(42, 72, 5),
                ),
                1,
            )
        ],
    ),
    "funnel": (
        "Map 5: funnel, a wide mouth narrowing into a channel",
        [(union(poly([(5, 5), (95, 5), (58, 58), (42, 58)]), rect(42, 55, 58, 96)), 1)],
    ),
    "ring": ("Map 6: circular ring, radii 22 and 45", [(minus(disc(50, 50, 45), disc(50, 50, 22)), 1)]),
    "star_density": (
        "Map 7: star with a density division (centre at level 2)",
        [(poly(STAR), 1), (disc(50, 53, 15), 2)],
    ),
    "letter_k": (
        "Letter K (Figure 14)",
        [(union(rect(14, 5, 34, 95), poly([(34, 42), (72, 5), (94, 5), (34, 64)]),
                poly([(40, 50), (55, 40), (94, 95), (70, 95)])), 1)],
    ),
    "teapot": (
        "Teapot (Figure 16)",
        [(union(ellipse(48, 60, 30, 24), ellipse(48, 33, 14, 5), disc(48, 26, 3),
                poly([(74, 58), (86, 40), (94, 30), (96, 34), (90, 46), (80, 70)]),
                minus(ellipse(16, 58, 12, 15), ellipse(16, 58, 6, 9)),
                rect(30, 82, 66, 88)), 1)],
    ),
}

# Not from the paper: a larger circle for the scale benchmark (bench/distributed_scale.sh), so that
# 200 robots keep about the density of benchmark No. 1 (47 robots on 6376 cells).
LARGE_MAPS = {
    "circle_large": ("Circle of radius 95 on 200 x 200 cells (scale benchmark)", [(disc(100, 100, 95), 1)], 200),
}

def write_disc(side, path):
    """A disc on side x side cells as binary PGM (P5), row by row: text and per-cell shapes are too slow at
    16 million cells."""
    centre, radius = side / 2.0, side / 2.0 - 2
    with open(path, "wb") as f:
        f.write(b"P5\n%d %d\n1\n" % (side, side))
        for r in range(side):
            dy = r + 0.5 - centre
            f.write(bytes(1 if (c + 0.5 - centre) ** 2 + dy * dy <= radius * radius else 0 for c in range(side)))


if __name__ == "__main__":
    if len(sys.argv) > 1:
        if len(sys.argv) != 4 or sys.argv[1] != "--disc" or not sys.argv[2].isdigit() or not 8 <= int(sys.argv[2]) <= 4096:
            sys.exit("usage: make_maps.py [--disc SIDE OUT.pgm]   (SIDE in 8..4096)")
        write_disc(int(sys.argv[2]), sys.argv[3])
        sys.exit(0)
    for name, (comment, levels) in MAPS.items():
        write(name, render(levels), comment)
    for name, (comment, levels, size) in LARGE_MAPS.items():
        write(name, render(levels, size), comment)
