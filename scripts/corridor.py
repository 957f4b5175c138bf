#!/usr/bin/env python3
"""A corridor instance for `sunroute solve` and POST /api/v1/solve (issue 14, defect 3):
S at (0, 0.5), D at (LENGTH, 0.5), N places uniform in LENGTH x 1 km, rho uniform in [0.1, 1].

    scripts/corridor.py --places 19000 [--dynamic] [--time-limit-ms 20000] [--seed 1] > big.json
"""
import argparse
import json
import random
import sys

parser = argparse.ArgumentParser()
parser.add_argument("--places", type=int, default=19000)
parser.add_argument("--length", type=float, default=30.0)
parser.add_argument("--dynamic", action="store_true")
parser.add_argument("--time-limit-ms", type=float)
parser.add_argument("--time-step-min", type=float)
parser.add_argument("--seed", type=int, default=1)
args = parser.parse_args()
rng = random.Random(args.seed)
nodes = [{"id": "S", "x_km": 0, "y_km": 0.5, "rho": 1},
         {"id": "D", "x_km": args.length, "y_km": 0.5, "rho": 1}]
for i in range(args.places):
    nodes.append({"id": "L%d" % i, "x_km": round(rng.uniform(0, args.length), 3),
                  "y_km": round(rng.uniform(0, 1), 3), "rho": round(rng.uniform(0.1, 1), 2)})
doc = {"charging": "dynamic" if args.dynamic else "static", "source": "S", "target": "D",
       "nodes": nodes}
if args.time_step_min is not None:
    doc["time_step_min"] = args.time_step_min
if args.time_limit_ms is not None:
    doc["params"] = {"time_limit_ms": args.time_limit_ms}
json.dump(doc, sys.stdout, separators=(",", ":"))
