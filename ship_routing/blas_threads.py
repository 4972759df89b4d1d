# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
One BLAS thread for a planning process, unless its user chose otherwise (issue 17: start-up).

The solver's linear algebra is small (banded and tridiagonal systems, short
least squares), which OpenBLAS runs on its calling thread or, above its size
threshold, shares with its worker threads; after a call they shared, the
workers spin for about 0.1 s of CPU each before they sleep.  In a warm plan
that was 0.2-0.3 s of CPU on a 2-core machine, spent on the core the
graph's pricing threads price on, for no speed gained.  :func:`limit` (run
by the ``ship-routing`` command and route_planner) sets
``OPENBLAS_NUM_THREADS=1`` for the BLAS libraries loaded after it (scipy's
own OpenBLAS loads at the first scipy.linalg import) and limits those
already loaded to one thread with threadpoolctl, as the test command and the
Dask workers run (``batch.WORKER_ENV``).  Where the user set any of
:data:`USER_VARIABLES`, nothing is changed.
"""

import os

#: The environment variables by which a user chooses BLAS threads; any set: left alone.
USER_VARIABLES = ('OPENBLAS_NUM_THREADS', 'MKL_NUM_THREADS', 'OMP_NUM_THREADS',
                  'BLIS_NUM_THREADS')


def limit():
    """Run BLAS on one thread unless a :data:`USER_VARIABLES` is set; return True if limited."""
    if any(os.environ.get(name, '').strip() for name in USER_VARIABLES):
        return False
    os.environ['OPENBLAS_NUM_THREADS'] = '1'
    from threadpoolctl import threadpool_limits
    threadpool_limits(limits=1, user_api='blas')
    return True
