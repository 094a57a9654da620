#!/usr/bin/env python3
"""Means of stereoview_evaluate results over scene groups, side by side for several runs.

Usage: scripts/compare_results.py OUT1 [OUT2 ...]
Each OUT is an --out directory of stereoview_evaluate (its results.csv is read). Prints a
Markdown table: per aggregator and mode, the mean NRMSE all / nonocc over the six 2005 scenes
(Art, Books, Dolls, Laundry, Moebius, Reindeer) and the mean NRMSE all over the paper's four
(tsukuba, venus, teddy, cones), for each run. Rows need every scene of a group to be present.
"""
import csv
import os
import sys

SIX = ['Art', 'Books', 'Dolls', 'Laundry', 'Moebius', 'Reindeer']
FOUR = ['tsukuba', 'venus', 'teddy', 'cones']
ORDER = ['sq', 'sh', 'bo', 'tr', 'aw', 'sgm']


def load(out):
    rows = {}
    with open(os.path.join(out, 'results.csv')) as f:
        for row in csv.DictReader(f):
            rows[(row['scene'], row['aggregator'], row['mode'])] = row
    return rows


def mean(rows, scenes, agg, mode, col):
    vals = [float(rows[(s, agg, mode)][col]) for s in scenes if (s, agg, mode) in rows and rows[(s, agg, mode)][col] != '']
    return sum(vals) / len(vals) if len(vals) == len(scenes) else float('nan')


def main(outs):
    runs = [(os.path.basename(os.path.normpath(o)), load(o)) for o in outs]
    keys = set(k for _, r in runs for k in r)
    aggs = sorted(set(k[1] for k in keys), key=lambda a: ORDER.index(a) if a in ORDER else len(ORDER))
    modes = sorted(set(k[2] for k in keys))
    print('| aggregator | mode | ' + ' | '.join('%s: six all / nonocc | %s: four all' % (n, n) for n, _ in runs) + ' |')
    print('|---|---|' + '---|---|' * len(runs))
    for a in aggs:
        for m in modes:
            cells = ['%.3f / %.3f | %.3f' % (mean(r, SIX, a, m, 'nrmse_all'), mean(r, SIX, a, m, 'nrmse_nonocc'),
                                             mean(r, FOUR, a, m, 'nrmse_all')) for _, r in runs]
            print('| %s | %s | %s |' % (a, m, ' | '.join(cells)))


if __name__ == '__main__':
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
