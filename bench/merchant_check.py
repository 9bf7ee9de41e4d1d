#!/usr/bin/env python3
"""Merchant's shear-angle check of cutting runs (docs/validation.md, "Replicates, and the chip
against Merchant's shear angle").

Reads the scalars that `scenario_presets --only cutting ...` prints (one file per run) and, for
each run, derives from them what orthogonal-cutting theory relates:
  - the rake face's friction angle beta = atan(friction force / normal force) on the face
    (rake_face_friction_force, rake_face_normal_force: the face's own loads, not the edge's);
  - the shear angle phi from a chip compression lambda and the rake angle gamma,
    tan(phi) = cos(gamma) / (lambda - sin(gamma)) (the chip's geometry, mass conserved);
  - Merchant's sum C = 2 phi + beta - gamma, which his minimum-work solution (1945) puts at
    90 deg for a material whose shear strength does not depend on pressure;
  - the chip compression Merchant's relation predicts from beta alone,
    lambda = cos(phi_M - gamma) / sin(phi_M), phi_M = 45 deg - (beta - gamma) / 2.
The experiment's own C follows from Table 14.2 in the same way (--table).

  bench/merchant_check.py [--rake DEG] [--table] RUN.txt ...
"""
import argparse
import math
import re
import sys

# Table 14.2 (shared/reference/paper-data.json, experiments_C45): F_p/F_c and the chip
# compression K_a at the two depths, the middle of each measured range.
TABLE_14_2 = {"0.15 mm": (0.66, 2.56), "0.3 mm": (0.495, 2.3)}


def shear_angle(compression, rake):
    """phi [rad] of a chip compressed by `compression` on a tool of rake angle `rake` [rad]."""
    if not compression > math.sin(rake):
        return float("nan")
    return math.atan(math.cos(rake) / (compression - math.sin(rake)))


def merchant_compression(beta, rake):
    """The chip compression of Merchant's minimum-work shear angle at friction angle beta."""
    phi = math.pi / 4 - (beta - rake) / 2
    return math.cos(phi - rake) / math.sin(phi)


def scalars(path):
    text = open(path, encoding="utf-8").read()
    return {k: float(v) for k, v in re.findall(r"^\s+(\w+) = ([-+0-9.eE]+)", text, re.M)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rake", type=float, default=8.0, help="rake angle [deg] (Table 14.2: 8)")
    ap.add_argument("--table", action="store_true", help="also print Table 14.2's own C")
    ap.add_argument("runs", nargs="*")
    args = ap.parse_args()
    rake = math.radians(args.rake)
    deg = math.degrees
    print(f"{'run':28s} {'Fp/Fc':>6s} {'face mu':>7s} {'beta':>5s} | {'lambda':>6s} {'phi':>5s} {'C':>6s} "
          f"| {'flow':>5s} {'phi':>5s} {'C':>6s} | {'Merchant lambda':>15s}")
    if args.table:
        for depth, (ratio, compression) in TABLE_14_2.items():
            # All of the measured thrust taken as the rake face's (a sharp tool): beta - gamma = atan(F_p / F_c).
            beta = rake + math.atan(ratio)
            phi = shear_angle(compression, rake)
            print(f"{'Table 14.2, ' + depth:28s} {ratio:6.3f} {math.tan(beta):7.3f} {deg(beta):5.1f} | "
                  f"{compression:6.2f} {deg(phi):5.1f} {deg(2 * phi + beta - rake):6.1f} | {'':5s} {'':5s} {'':6s} | "
                  f"{merchant_compression(beta, rake):15.2f}")
    failed = 0
    for path in args.runs:
        v = scalars(path)
        need = ("rake_face_normal_force", "rake_face_friction_force", "chip_compression", "chip_flow_compression",
                "cutting_force", "passive_force")
        if any(k not in v for k in need):
            print(f"{path}: not a cutting run's scalars (needs {', '.join(need)})", file=sys.stderr)
            failed += 1
            continue
        beta = math.atan2(v["rake_face_friction_force"], v["rake_face_normal_force"])
        row = f"{path[-28:]:28s} {v['passive_force'] / v['cutting_force']:6.3f} {math.tan(beta):7.3f} {deg(beta):5.1f}"
        for key in ("chip_compression", "chip_flow_compression"):
            phi = shear_angle(v[key], rake)
            row += f" | {v[key]:6.2f} {deg(phi):5.1f} {deg(2 * phi + beta - rake):6.1f}"
        print(row + f" | {merchant_compression(beta, rake):15.2f}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
