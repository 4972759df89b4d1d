# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""The lattice search finds the global side of a storm (issue #4)."""

import itertools

import numpy as np
import pytest

from ship_routing.sea import reference_problems as rp
from ship_routing.solve import lattice
from ship_routing.solve import track as trk


def _storm(x, y):
    """Speed 1 with a slow hump centred just north of the chord (0, 0) -> (4, 0)."""
    return 1.0 - 0.6 * np.exp(-((x - 2.0) ** 2 + (y - 0.15) ** 2) / 0.5 ** 2)


def test_uniform_medium_gives_the_great_circle_and_its_time():
    path = lattice.search(rp.uniform_medium(2.0), (0.0, 0.0), (3.0, 4.0), case=2)
    np.testing.assert_array_equal(path.eta, 0.0)
    assert path.travel_time_s == pytest.approx(2.5, rel=1e-12)


def test_storm_is_passed_on_the_faster_south_side():
    path = lattice.search(rp.ZermeloMedium(_storm), (0.0, 0.0), (4.0, 0.0), case=1)
    middle = path.eta[len(path.eta) // 2]
    assert middle < -0.25          # south of the hump, well clear of its core
    straight = trk.evaluate_track(rp.ZermeloMedium(_storm),
                                  trk.make_stations((0, 0), (4, 0), n_legs=32),
                                  np.zeros(33), 1).travel_time_s
    assert path.travel_time_s < 0.97 * straight


def test_heading_dependence_and_current_are_honoured():
    # Problem 4: the shear current u = 0.5 y favours the north side; the lattice goes north.
    pr = rp.problem(4)
    path = lattice.search(pr.medium, pr.start_xy, pr.goal_xy, case=2, n_offsets=21)
    assert np.max(path.eta) > 0.3 and np.min(path.eta) >= 0.0
    assert path.travel_time_s < 4.0
    assert path.travel_time_s == pytest.approx(pr.exact_time_s, rel=0.03)


def test_slope_limit_and_interpolation():
    path = lattice.search(rp.ZermeloMedium(_storm), (0.0, 0.0), (4.0, 0.0), case=1,
                          n_stages=16, n_offsets=11, max_slope=0.5)
    assert np.max(np.abs(np.diff(path.eta) / np.diff(path.xi))) <= 0.5 + 1e-12
    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=64)
    eta = path.at(st)
    assert eta[0] == 0.0 and eta[-1] == 0.0
    np.testing.assert_allclose(eta[::4], path.eta, atol=1e-12)


def test_infeasible_everywhere_has_no_path():
    blocked = rp.ZermeloMedium(lambda x, y: np.where(np.abs(x - 2.0) < 0.5, 0.0, 1.0))
    path = lattice.search(blocked, (0.0, 0.0), (4.0, 0.0), case=1)
    assert path.travel_time_s == float('inf')


@pytest.mark.parametrize('kwargs, name', [({'n_offsets': 10}, 'n_offsets'),
                                          ({'n_stages': 1}, 'n_stages'),
                                          ({'width_frac': -1.0}, 'width_frac'),
                                          ({'max_slope': 0.0}, 'max_slope'),
                                          ({'case': 3}, 'case')])
def test_bad_parameters_are_named(kwargs, name):
    with pytest.raises(ValueError, match=name):
        lattice.search(rp.uniform_medium(1.0), (0.0, 0.0), (1.0, 0.0), **kwargs)


def test_bellman_finds_the_least_time_path_of_all():
    # Every path of a small lattice, priced edge by edge as the lattice prices them.
    medium = rp.ZermeloMedium(_storm)
    n_stages, n_offsets = 4, 5
    path = lattice.search(medium, (0.0, 0.0), (4.0, 0.0), case=2, n_stages=n_stages,
                          n_offsets=n_offsets, max_slope=1.0)
    st = trk.make_stations((0.0, 0.0), (4.0, 0.0), n_legs=n_stages)
    offsets = path.offsets_m
    jump = int(np.floor(st.spacing_m / (offsets[1] - offsets[0]) + 1e-9))
    best, best_nodes = np.inf, None
    for inner in itertools.product(range(n_offsets), repeat=n_stages - 1):
        nodes = (n_offsets // 2,) + inner + (n_offsets // 2,)
        if max(abs(b - a) for a, b in zip(nodes[:-1], nodes[1:])) > jump:
            continue
        eta = offsets[list(nodes)]
        mid_xi, mid_eta, slope, length = trk.leg_geometry(st, eta)
        val, ok = trk.psi(medium, st.frame, mid_xi, mid_eta, slope, np.zeros(n_stages))
        total = float(np.sum(length * val)) if ok.all() else np.inf
        if total < best:
            best, best_nodes = total, nodes
    assert jump >= 2 and min(best_nodes) < n_offsets // 2     # a real choice: south, jumps
    assert path.travel_time_s == pytest.approx(best, rel=1e-12)
    np.testing.assert_allclose(path.eta[1:-1], offsets[list(best_nodes[1:-1])], atol=1e-12)
