"""What the examples share: headless matplotlib and an --out folder for the PNGs."""

import argparse
import os

import matplotlib

matplotlib.use("Agg")  # headless: the examples write PNGs, CI runs them without a display

ASSETS = os.environ.get("TEACHBENCH_ASSETS",
                        os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "assets"))


def out_dir(description):
    p = argparse.ArgumentParser(description=description)
    p.add_argument("--out", default="out/examples", help="folder for the PNGs (created)")
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    return args.out
