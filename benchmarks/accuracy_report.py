# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Accuracy report (issue #4): station spacing vs travel time on the SPEC §4 problems.

    .venv/bin/python benchmarks/accuracy_report.py [--json FILE]

For problems 2 (V = k·y, Case 1, exact 2.88727) and 4 (linear shear,
Case 2, exact 3.57067) the planner's fast solver (Newton, great-circle start,
no restarts) is run on 8, 16, ..., 512 legs to 1e-10; the table lists the
spacing D, the travel time, its error against the closed form and the
observed order ``log2(e(2D)/e(D))`` (midpoint rule and central differences:
2 expected).
"""

import argparse
import json
import sys

import numpy as np

from ship_routing.sea import reference_problems as rp
from ship_routing.solve import planner

LEGS = (8, 16, 32, 64, 128, 256, 512)


def rows_for(number, legs=LEGS):
    """Return the report rows of SPEC §4 problem ``number``."""
    pr = rp.problem(number)
    chord = float(np.hypot(pr.goal_xy[0] - pr.start_xy[0], pr.goal_xy[1] - pr.start_xy[1]))
    rows, previous = [], None
    for n in legs:
        route = planner.plan_route(pr.medium, pr.start_xy, pr.goal_xy, case=pr.case,
                                   n_legs=n, tol_m=1e-10, restarts=False,
                                   global_search=False)
        error = route.travel_time_s - pr.exact_time_s
        order = None if previous is None else float(np.log2(abs(previous / error)))
        rows.append({'problem': number, 'n_legs': n, 'spacing': chord / n,
                     'travel_time': route.travel_time_s, 'exact': pr.exact_time_s,
                     'error': error, 'order': order, 'converged': bool(route.converged)})
        previous = error
    return rows


def main(argv=None):
    """Print the accuracy table; optionally write JSON."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    parser.add_argument('--json', metavar='FILE', help='also write the rows as JSON')
    args = parser.parse_args(argv)
    rows = rows_for(2) + rows_for(4)
    print('%7s %5s %9s %12s %12s %11s %6s'
          % ('problem', 'N', 'D', 'T', 'exact', 'error', 'order'))
    for row in rows:
        print('%7d %5d %9.5f %12.8f %12.8f %+11.3e %6s'
              % (row['problem'], row['n_legs'], row['spacing'], row['travel_time'],
                 row['exact'], row['error'],
                 '' if row['order'] is None else '%.3f' % row['order']))
    if args.json:
        with open(args.json, 'w') as out:
            json.dump(rows, out, indent=1)
    return 0


if __name__ == '__main__':
    sys.exit(main())
