#!/usr/bin/env python3
"""The standalone and the in-tree opencv_perf_stereoview side by side, in one sitting.

Both binaries run the same benchmark bodies (perf/perf_precomp.hpp): Google Benchmark
standalone, OpenCV's perf framework in OpenCV's tree. This runs them alternately for
--rounds rounds on the Teddy cases (or --gtest-filter), pairs the cases by their Google
Benchmark name (the in-tree XML carries it as the property stereoview_name) and prints a
Markdown table: the median over the rounds of each build's time per call (in-tree: the median, or
mean, of its samples; standalone: Google Benchmark's mean), their ratio,
and the spread of each build over the rounds (max/min), the noise the ratio is judged
against: a ratio is "within noise" when it lies inside the larger of the two spreads.

  python3 scripts/perf_side_by_side.py --standalone build/bin/opencv_perf_stereoview \\
      --intree build-contrib/bin/opencv_perf_stereoview --rounds 3 > side_by_side.md

OPENCV_OPENCL_DEVICE=:CPU: is set for both unless set already (the /ocl cases on PoCL).
Standard library only.
"""
import argparse
import json
import math
import os
import re
import statistics
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET


def run_intree(binary, gtest_filter, samples, env, stat):
    """{google benchmark name: ms (the samples' median or mean)} of one in-tree run."""
    with tempfile.TemporaryDirectory() as tmp:
        xml = os.path.join(tmp, "perf.xml")
        cmd = [binary, f"--perf_min_samples={samples}", f"--perf_force_samples={samples}",
               f"--gtest_filter={gtest_filter}", f"--gtest_output=xml:{xml}"]
        subprocess.run(cmd, env=env, stdout=subprocess.DEVNULL, check=False)
        res = {}
        for tc in ET.parse(xml).getroot().iter("testcase"):
            # gtest >= 1.10 writes the properties as <property> children, older as attributes
            props = dict(tc.attrib)
            props.update({p.get("name"): p.get("value") for p in tc.iter("property")})
            name, value, freq = props.get("stereoview_name"), props.get(stat), props.get("frequency")
            if name and value and freq and float(freq) > 0:
                res[name] = float(value) * 1e3 / float(freq)
        return res


def norm_name(name):
    parts = [p for p in name.split("/") if not re.match(r"^(min_time|iterations|repeats|real_time)(:|$)", p)]
    return "/".join(parts)


def run_standalone(binary, names, env):
    """{name: mean ms (the ms counter)} of one standalone run of exactly `names`."""
    regex = "^(" + "|".join(re.escape(n) for n in sorted(names)) + ")(/|$)"
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "perf.json")
        cmd = [binary, f"--benchmark_filter={regex}", f"--benchmark_out={out}", "--benchmark_out_format=json"]
        subprocess.run(cmd, env=env, stdout=subprocess.DEVNULL, check=False)
        with open(out) as f:
            data = json.load(f)
    res = {}
    for b in data.get("benchmarks", []):
        name = norm_name(b.get("run_name", b["name"]))
        if b.get("error_occurred") or "ms" not in b or name not in names:
            continue  # the filter matches prefixes too (Stage/wta/teddy/ocl for Stage/wta/teddy)
        res[name] = float(b["ms"])
    return res


def spread(values):
    return max(values) / min(values) if values and min(values) > 0 else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--standalone", default="build/bin/opencv_perf_stereoview")
    ap.add_argument("--intree", default="build-contrib/bin/opencv_perf_stereoview")
    ap.add_argument("--gtest-filter", default="*teddy*", help="the in-tree cases (gtest filter)")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--samples", type=int, default=20, help="in-tree samples per case")
    ap.add_argument("--intree-stat", choices=["median", "mean"], default="median",
                    help="the in-tree statistic of the samples (OpenCV's perf framework reports both)")
    args = ap.parse_args()
    env = dict(os.environ)
    env.setdefault("OPENCV_OPENCL_DEVICE", ":CPU:")

    intree, standalone = {}, {}
    for r in range(args.rounds):
        print(f"round {r + 1}/{args.rounds}: in-tree", file=sys.stderr)
        for k, v in run_intree(args.intree, args.gtest_filter, args.samples, env, args.intree_stat).items():
            intree.setdefault(k, []).append(v)
        print(f"round {r + 1}/{args.rounds}: standalone ({len(intree)} cases)", file=sys.stderr)
        for k, v in run_standalone(args.standalone, intree.keys(), env).items():
            standalone.setdefault(k, []).append(v)

    names = sorted(set(intree) & set(standalone))
    print(f"{args.rounds} rounds, alternately in-tree then standalone; in-tree: {args.intree_stat} of {args.samples} "
          f"samples (OpenCV's perf framework), standalone: Google Benchmark's ms counter (mean over its minimum "
          f"time). Times: the median over the rounds. Spread: max/min over the rounds.\n")
    print("| benchmark | standalone ms | in-tree ms | in-tree / standalone | spread standalone | spread in-tree | within noise |")
    print("|---|---:|---:|---:|---:|---:|:---:|")
    ratios, inside = [], 0
    for n in names:
        s, i = statistics.median(standalone[n]), statistics.median(intree[n])
        ratio = i / s if s > 0 else float("nan")
        noise = max(spread(standalone[n]), spread(intree[n]))
        ok = abs(math.log(ratio)) <= math.log(noise) if ratio > 0 and noise >= 1 else False
        inside += ok
        ratios.append(ratio)
        print(f"| {n} | {s:.3f} | {i:.3f} | {ratio:.2f} | {spread(standalone[n]):.2f} | {spread(intree[n]):.2f} | "
              f"{'yes' if ok else 'no'} |")
    if ratios:
        print(f"\n{len(names)} benchmarks; ratio median {statistics.median(ratios):.2f}, "
              f"min {min(ratios):.2f}, max {max(ratios):.2f}; within noise: {inside} of {len(names)}.")
    missing = sorted(set(intree) ^ set(standalone))
    if missing:
        print(f"\nIn one build only (not compared): {', '.join(missing)}")
    return 0 if names else 1


if __name__ == "__main__":
    sys.exit(main())
