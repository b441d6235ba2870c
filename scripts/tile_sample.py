#!/usr/bin/python3
"""Tiles a compacted grain sample into a larger column, for scenes too large to
generate and compact when they are built (scenes/dry_collapse_100k.pbtxt).

    scripts/tile_sample.py SAMPLE.csv --wide W --count N --block-width M > OUT.csv

Copies of SAMPLE (a grain file: id,x,y,r in metres) side by side every
--block-width metres, W across, and stacked every block height (the top of
its highest grain) as often as needed; keeps the N lowest grains (by centre
height; a stable order) and numbers them 0 to N-1. The copies touch at the
seams as the sample touches its walls, so no two grains overlap more than
in the sample itself. Exit 2 on bad options or a bad sample.
"""
import argparse
import csv
import os
import sys


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("sample")
    p.add_argument("--wide", type=int, required=True)
    p.add_argument("--count", type=int, required=True)
    p.add_argument("--block-width", type=float, required=True, help="the sample's column width, m")
    a = p.parse_args()
    if a.wide < 1 or a.count < 1 or not a.block_width > 0:
        p.error("--wide and --count must be >= 1 and --block-width > 0")
    try:
        with open(a.sample) as f:
            rows = [r for r in csv.reader(l for l in f if not l.startswith("#"))]
    except OSError as e:
        sys.exit(f"tile_sample: {a.sample}: {e.strerror}")
    if not rows or rows[0] != ["id", "x", "y", "r"]:
        print(f"tile_sample: {a.sample}: line 1: expected the header id,x,y,r", file=sys.stderr)
        sys.exit(2)
    block = []
    for n, r in enumerate(rows[1:], start=2):
        try:
            block.append((float(r[1]), float(r[2]), float(r[3])))
        except (ValueError, IndexError):
            print(f"tile_sample: {a.sample}: row {n}: not four numbers", file=sys.stderr)
            sys.exit(2)
    top = max(y + r for _, y, r in block)
    high = -(-a.count // (a.wide * len(block)))
    grains = [(x + bx * a.block_width, y + by * top, r)
              for by in range(high) for bx in range(a.wide) for x, y, r in block]
    grains.sort(key=lambda g: g[1])
    out = csv.writer(sys.stdout, lineterminator="\n")
    print(f"# {a.count} grains: {os.path.basename(a.sample)} tiled {a.wide} wide (every {a.block_width:g} m) and "
          f"{high} high (every {top:.6g} m), the lowest kept: scripts/tile_sample.py")
    out.writerow(["id", "x", "y", "r"])
    for k, (x, y, r) in enumerate(grains[:a.count]):
        out.writerow([k, "%.10g" % x, "%.10g" % y, "%.10g" % r])


if __name__ == "__main__":
    main()
