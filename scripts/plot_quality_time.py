#!/usr/bin/env python3
"""Quality against time: NRMSE all against ms per view, one point per aggregator x mode x
sub-pixel setting, from stereoview_evaluate runs, with the peers of peers.md as reference lines.

    python3 scripts/plot_quality_time.py --off DIR_OFF [--on DIR_ON] [--peers PEERS_MD]
                                         [--scenes all|2005|NAME,...] --out FIGURE.svg

DIR_OFF / DIR_ON: --out folders of two stereoview_evaluate runs with --subpixel off / on (the
same scenes, aggregators and modes). Each point is the mean over the chosen scenes of
nrmse_all and of ms_per_view. The peers (SGBM + DIBR and the true-disparity renderers) have no
time of the same run, so they are drawn as horizontal lines at their mean NRMSE over the same
scenes. Writes an SVG (no plotting library needed) and prints the points as a Markdown table.
"""
import argparse
import csv
import math
import sys

SIX_2005 = ["Art", "Books", "Dolls", "Laundry", "Moebius", "Reindeer"]
COLOURS = {"sq": "#1f77b4", "sh": "#ff7f0e", "bo": "#2ca02c", "tr": "#d62728", "aw": "#9467bd", "sgm": "#8c564b"}
LABELS = {"sq": "SQ square", "sh": "SH shiftable", "bo": "BO boundary", "tr": "TR truncated", "aw": "AW adaptive",
          "sgm": "SGM semi-global"}
MODE_NAMES = {"splat": "splat forward (paper)", "forward": "disparity-first forward", "inverse": "inverse (paper)"}


def read_results(folder):
    with open(folder + "/results.csv", newline="") as f:
        return list(csv.DictReader(f))


def read_peers(path):
    """scene -> {column: nrmse_all} from the first table of peers.md."""
    peers, header = {}, None
    with open(path) as f:
        for line in f:
            if not line.startswith("|"):
                continue
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if header is None:
                header = cells
                continue
            if set(cells[0]) <= set("-: "):
                continue
            if cells[0].startswith("**"):
                continue
            row = {}
            for name, value in zip(header, cells):
                if "DIBR" in name:
                    try:
                        row[name] = float(value.split("/")[0])
                    except ValueError:
                        pass
            peers[cells[0].lower()] = row
    return peers


def mean(xs):
    return sum(xs) / len(xs) if xs else float("nan")


def points(rows, scenes, subpixel):
    out = {}
    for r in rows:
        if r["scene"] not in scenes or not r["nrmse_all"]:
            continue
        key = (r["aggregator"], r["mode"], subpixel)
        out.setdefault(key, ([], []))
        out[key][0].append(float(r["ms_per_view"]))
        out[key][1].append(float(r["nrmse_all"]))
    return {k: (mean(v[0]), mean(v[1]), len(v[0])) for k, v in out.items()}


def marker(mode, x, y, colour, filled):
    fill = colour if filled else "white"
    common = 'fill="%s" stroke="%s" stroke-width="1.6"' % (fill, colour)
    if mode == "inverse":
        return '<circle cx="%.1f" cy="%.1f" r="5.5" %s/>' % (x, y, common)
    if mode == "forward":
        return '<rect x="%.1f" y="%.1f" width="10" height="10" %s/>' % (x - 5, y - 5, common)
    return '<polygon points="%.1f,%.1f %.1f,%.1f %.1f,%.1f" %s/>' % (x, y - 6.5, x - 6, y + 5, x + 6, y + 5, common)


def svg(pts, peer_lines, title):
    W, H, L, R, T, B = 900, 560, 70, 250, 40, 55
    xs = [p[0] for p in pts.values()]
    ys = [p[1] for p in pts.values()] + [v for v in peer_lines.values()]
    # log time axis: the aggregators span more than a decade
    x0, x1 = math.log10(min(xs) * 0.8), math.log10(max(xs) * 1.25)
    y0, y1 = 0.0, max(ys) * 1.08
    px = lambda v: L + (math.log10(v) - x0) / (x1 - x0) * (W - L - R)
    py = lambda v: H - B - (v - y0) / (y1 - y0) * (H - T - B)
    o = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="sans-serif" font-size="12">' % (W, H),
         '<rect width="100%" height="100%" fill="white"/>',
         '<text x="%d" y="22" font-size="15">%s</text>' % (L, title)]
    o.append('<rect x="%d" y="%d" width="%d" height="%d" fill="none" stroke="#444"/>' % (L, T, W - L - R, H - T - B))
    for e in range(int(math.floor(x0)), int(math.ceil(x1)) + 1):
        for m in (1, 2, 5):
            v = m * 10 ** e
            if x0 <= math.log10(v) <= x1:
                X = px(v)
                o.append('<line x1="%.1f" y1="%d" x2="%.1f" y2="%d" stroke="#ddd"/>' % (X, T, X, H - B))
                o.append('<text x="%.1f" y="%d" text-anchor="middle">%g</text>' % (X, H - B + 16, v))
    step = 0.5 if y1 < 6 else 1.0
    v = 0.0
    while v <= y1:
        Y = py(v)
        o.append('<line x1="%d" y1="%.1f" x2="%d" y2="%.1f" stroke="#ddd"/>' % (L, Y, W - R, Y))
        o.append('<text x="%d" y="%.1f" text-anchor="end">%.1f</text>' % (L - 6, Y + 4, v))
        v += step
    o.append('<text x="%d" y="%d" text-anchor="middle">ms per view, end to end (log scale; this CPU, mean over the scenes)</text>'
             % ((L + W - R) / 2, H - 12))
    o.append('<text x="18" y="%d" transform="rotate(-90 18 %d)" text-anchor="middle">NRMSE all (mean over the scenes)</text>'
             % ((T + H - B) / 2, (T + H - B) / 2))
    dashes = ["6,4", "2,3", "10,3,2,3"]
    for i, (name, value) in enumerate(sorted(peer_lines.items())):
        Y = py(value)
        o.append('<line x1="%d" y1="%.1f" x2="%d" y2="%.1f" stroke="#555" stroke-dasharray="%s"/>'
                 % (L, Y, W - R, Y, dashes[i % len(dashes)]))
        o.append('<text x="%d" y="%.1f" fill="#555" font-size="11">%s %.2f</text>' % (L + 6, Y - 4, name, value))
    for (agg, mode, sub), (t, n, _) in sorted(pts.items()):
        o.append(marker(mode, px(t), py(n), COLOURS.get(agg, "#000"), sub == "on"))
    # legend
    lx, ly = W - R + 18, T + 10
    o.append('<text x="%d" y="%d" font-weight="bold">aggregator</text>' % (lx, ly))
    for i, agg in enumerate(a for a in COLOURS if any(k[0] == a for k in pts)):
        o.append('<rect x="%d" y="%d" width="12" height="12" fill="%s"/>' % (lx, ly + 10 + 18 * i, COLOURS[agg]))
        o.append('<text x="%d" y="%d">%s</text>' % (lx + 18, ly + 21 + 18 * i, LABELS[agg]))
    ly += 10 + 18 * 6 + 20
    o.append('<text x="%d" y="%d" font-weight="bold">warping mode</text>' % (lx, ly))
    for i, mode in enumerate(m for m in ("inverse", "forward", "splat") if any(k[1] == m for k in pts)):
        o.append(marker(mode, lx + 6, ly + 16 + 20 * i, "#333", True))
        o.append('<text x="%d" y="%d">%s</text>' % (lx + 18, ly + 20 + 20 * i, MODE_NAMES[mode]))
    ly += 16 + 20 * 3 + 10
    o.append('<text x="%d" y="%d" font-weight="bold">sub-pixel</text>' % (lx, ly))
    o.append(marker("inverse", lx + 6, ly + 16, "#333", True) + '<text x="%d" y="%d">on (filled)</text>' % (lx + 18, ly + 20))
    o.append(marker("inverse", lx + 6, ly + 36, "#333", False) + '<text x="%d" y="%d">off (hollow)</text>' % (lx + 18, ly + 40))
    o.append('<text x="%d" y="%d" font-size="11" fill="#555">lower left is better</text>' % (lx, ly + 66))
    o.append('<text x="%d" y="%d" font-size="11" fill="#555">dashed: peers.md, NRMSE only</text>' % (lx, ly + 82))
    o.append("</svg>")
    return "\n".join(o) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--off", required=True, help="stereoview_evaluate --out folder, --subpixel off")
    ap.add_argument("--on", help="stereoview_evaluate --out folder, --subpixel on")
    ap.add_argument("--peers", help="peers.md (reference lines)")
    ap.add_argument("--scenes", default="all", help="all, 2005 (the six 2005 scenes) or a comma list")
    ap.add_argument("--out", required=True, help="SVG to write")
    a = ap.parse_args()
    off = read_results(a.off)
    present = sorted({r["scene"] for r in off})
    if a.scenes == "all":
        scenes = present
    elif a.scenes == "2005":
        scenes = [s for s in SIX_2005 if s in present]
    else:
        scenes = [s for s in a.scenes.split(",") if s in present]
    if not scenes:
        sys.exit("plot_quality_time: no scene of --scenes in %s/results.csv" % a.off)
    pts = points(off, scenes, "off")
    if a.on:
        pts.update(points(read_results(a.on), scenes, "on"))
    peer_lines = {}
    if a.peers:
        peers = read_peers(a.peers)
        cols = sorted({c for s in scenes for c in peers.get(s.lower(), {})})
        for c in cols:
            vals = [peers[s.lower()][c] for s in scenes if c in peers.get(s.lower(), {})]
            if len(vals) == len(scenes):  # a line only where the peer has every scene
                peer_lines[c] = mean(vals)
    title = "Quality vs time, mean over " + (", ".join(scenes) if len(scenes) <= 6 else "%d scenes" % len(scenes))
    with open(a.out, "w") as f:
        f.write(svg(pts, peer_lines, title))
    print("| aggregator | mode | sub-pixel | ms per view | NRMSE all | scenes |")
    print("|---|---|---|---:|---:|---:|")
    for (agg, mode, sub), (t, n, k) in sorted(pts.items(), key=lambda kv: kv[1][1]):
        print("| %s | %s | %s | %.1f | %.3f | %d |" % (agg, mode, sub, t, n, k))
    for name, v in sorted(peer_lines.items()):
        print("| %s (peers.md) | | | – | %.3f | %d |" % (name, v, len(scenes)))


if __name__ == "__main__":
    main()
