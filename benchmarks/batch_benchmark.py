# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Departure sweep, serial against a Dask LocalCluster on this machine (issue #10).

72 departures, 3-hourly over 9 days, through a moving-storm forecast
(:func:`ship_routing.sea.synthetic.moving_storm_sea`, 221 x 121 cells at
20 n mi, slabs every 3 h to 480 h, a current band), planned once serially
in this process and once as Dask tasks on the ``LocalCluster(n_workers=2)``
of :func:`ship_routing.batch.client` (127.0.0.1, one thread per worker, its
malloc tuned).  Prints the wall times, the speed-up, the per-plan times in
this process and in the workers, and what sets the scaling: tasks per plan,
bytes scattered (once per worker), bytes per task, and the serial fraction.

    python benchmarks/batch_benchmark.py [--departures 72] [--workers 2] [--json FILE]
"""

import argparse
import json
import os
import pickle
import statistics
import sys
import time

os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')

import numpy as np  # noqa: E402

from ship_routing import batch  # noqa: E402
from ship_routing.sea import speed_models, synthetic  # noqa: E402
from ship_routing.solve import pipeline  # noqa: E402
from ship_routing.units import h_to_s, nm_to_m, s_to_h  # noqa: E402


def main(argv=None):
    """Run the benchmark and print its table."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--departures', type=int, default=72)
    parser.add_argument('--every-h', type=float, default=3.0)
    parser.add_argument('--workers', type=int, default=2)
    parser.add_argument('--seed', type=int, default=3)
    parser.add_argument('--json', metavar='FILE')
    args = parser.parse_args(argv)

    waves, currents = synthetic.moving_storm_sea(args.seed, step_h=3.0, horizon_h=480.0,
                                                 current=True)
    fields = batch.SeaFields(waves=waves, currents=currents)
    ship = speed_models.ContinuousWaveModel.named('eq13')
    settings = pipeline.Settings(case=2, spacing_m=nm_to_m(60.0))
    start, goal = synthetic.START_XY, synthetic.GOAL_XY
    departures = h_to_s(np.arange(args.departures) * args.every_h)

    # Warm both paths once (numba's cache, imports), outside the timings.
    batch.sweep(ship, fields, start, goal, settings, departures[:1], serial=True)

    load_before = os.getloadavg()[0]
    began, cpu = time.perf_counter(), time.process_time()
    serial = batch.sweep(ship, fields, start, goal, settings, departures, serial=True)
    serial_s, serial_cpu_s = time.perf_counter() - began, time.process_time() - cpu

    with batch.client(n_workers=args.workers) as client:     # the LocalCluster of batch.run
        batch.sweep(ship, fields, start, goal, settings, departures[:args.workers],
                    client=client)                        # warm every worker
        cpu = client.run(time.process_time)
        began = time.perf_counter()
        dask = batch.sweep(ship, fields, start, goal, settings, departures, client=client)
        dask_s = time.perf_counter() - began
        workers_cpu_s = sum(client.run(time.process_time).values()) - sum(cpu.values())
    load_after = os.getloadavg()[0]

    same = all(a.route is not None and b.route is not None
               and a.route.travel_time_s == b.route.travel_time_s
               and np.array_equal(a.route.xy, b.route.xy)
               for a, b in zip(serial.outcomes, dask.outcomes))
    plan_s = [o.solve_s for o in serial.outcomes]
    worker_s = [o.solve_s for o in dask.outcomes]
    scattered = len(pickle.dumps(fields, protocol=pickle.HIGHEST_PROTOCOL))
    per_task = len(pickle.dumps(batch.Job('departure 0', ship, start, goal, settings, 0.0),
                                protocol=pickle.HIGHEST_PROTOCOL))
    best = serial.rows()[serial.best]
    rows = {
        'departures': int(args.departures), 'workers': int(args.workers),
        'serial_s': serial_s, 'dask_s': dask_s, 'speed_up': serial_s / dask_s,
        'plan_ms_median': 1e3 * statistics.median(plan_s), 'plan_ms_max': 1e3 * max(plan_s),
        'worker_plan_ms_median': 1e3 * statistics.median(worker_s),
        'worker_over_parent_plan': statistics.median(worker_s) / statistics.median(plan_s),
        'worker_busy_fraction': sum(worker_s) / (args.workers * dask_s),
        'serial_cpu_ms_per_plan': 1e3 * serial_cpu_s / args.departures,
        'worker_cpu_ms_per_plan': 1e3 * workers_cpu_s / args.departures,
        'cpu_bound_speed_up': args.workers * serial_cpu_s / workers_cpu_s,
        'load_before': load_before, 'load_after': load_after,
        'tasks_per_plan': 1, 'bytes_scattered_per_worker': scattered,
        'bytes_per_task': per_task, 'bitwise_equal': bool(same),
        'best_departure_h': s_to_h(best['departure_time_s']),
        'best_travel_time_h': s_to_h(best['travel_time_s']),
    }
    print('departure sweep: %d departures every %.0f h, moving storms, 221 x 121 cells, '
          '60 n mi legs' % (args.departures, args.every_h))
    print('%-28s %12s' % ('', 'value'))
    for key, fmt in (('serial_s', '%.2f s'), ('dask_s', '%.2f s'), ('speed_up', '%.2fx'),
                     ('plan_ms_median', '%.0f ms'), ('plan_ms_max', '%.0f ms'),
                     ('worker_plan_ms_median', '%.0f ms'), ('worker_over_parent_plan', '%.2fx'),
                     ('worker_busy_fraction', '%.2f'), ('serial_cpu_ms_per_plan', '%.0f ms'),
                     ('worker_cpu_ms_per_plan', '%.0f ms'), ('cpu_bound_speed_up', '%.2fx'),
                     ('load_before', '%.2f'), ('load_after', '%.2f'),
                     ('tasks_per_plan', '%d'), ('bytes_scattered_per_worker', '%d B'),
                     ('bytes_per_task', '%d B'), ('bitwise_equal', '%s'),
                     ('best_departure_h', '%.0f h'), ('best_travel_time_h', '%.2f h')):
        print('%-28s %12s' % (key, fmt % rows[key]))
    ideal = args.workers
    print('\nCPU seconds per plan in this process and in the workers (their whole '
          'processes); cpu_bound_speed_up = workers x their ratio, the speed-up '
          'when nothing else uses the cores; load_* = the 1-minute load average.')
    print('Scaling: one task per plan, the forecast scattered once per worker '
          '(%.1f MB), %d B sent per task; the speed-up is bound by the workers (ideal %dx)'
          ' and the serial part (submit, gather, the first numba load per worker).'
          % (scattered / 1e6, per_task, ideal))
    if args.json:
        with open(args.json, 'w', encoding='utf-8') as handle:
            json.dump(rows, handle, indent=2)
    return 0 if same else 1


if __name__ == '__main__':
    sys.exit(main())
