# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""Speed models of SPEC §2.1: James' sectors and Hamilton's continuous model."""

import math

import numpy as np
import pytest

from ship_routing.sea import hamilton_sea
from ship_routing.sea import speed_models
from ship_routing.units import ft_to_m, kn_to_ms, ms_to_kn

HEAD, BEAM, FOLLOWING = 0.0, math.pi / 2, math.pi
H_FT = np.array([0.0, 5.0, 12.5, 30.0])


def kn(model, h_ft, rel):
    """Speed in knots at a height given in feet (converted to metres for the API)."""
    return ms_to_kn(model.speed(ft_to_m(h_ft), rel))


@pytest.mark.parametrize('rel, a, b', [
    (HEAD, 18.29, 0.529), (-0.3, 18.29, 0.529),
    (BEAM, 17.90, 0.276), (-BEAM, 17.90, 0.276), (1.0, 17.90, 0.276),
    (FOLLOWING, 18.50, 0.168), (-3.0, 18.50, 0.168), (3.0 * math.pi, 18.50, 0.168),
])
def test_james_sectors_reproduce_spec(rel, a, b):
    """James (1957): head 18.29 − 0.529H, beam 17.90 − 0.276H, following 18.50 − 0.168H."""
    np.testing.assert_allclose(kn(speed_models.JamesSectors(), H_FT, rel), a - b * H_FT,
                               rtol=0, atol=1e-12)


def test_james_sector_boundaries():
    """Sectors are 90° wide, centred on bow, beam and stern; the beam sector owns 45°/135°."""
    model = speed_models.JamesSectors()
    eps = 1e-9
    h = 10.0
    head, beam, follow = 18.29 - 5.29, 17.90 - 2.76, 18.50 - 1.68
    for deg, expected in [(45 - eps, head), (45, beam), (45 + eps, beam),
                          (135 - eps, beam), (135, beam), (135 + eps, follow),
                          (-45 + eps, head), (-135 - eps, follow)]:
        assert kn(model, h, math.radians(deg)) == pytest.approx(expected, abs=1e-12), deg


def test_james_transition_is_linear_and_continuous():
    """With transition_deg = 4 the speed ramps linearly from head to beam across 43°–47°."""
    model = speed_models.JamesSectors(transition_deg=4.0)
    h = 10.0
    head, beam, follow = 18.29 - 5.29, 17.90 - 2.76, 18.50 - 1.68
    assert kn(model, h, math.radians(42.9)) == pytest.approx(head, abs=1e-12)
    assert kn(model, h, math.radians(45.0)) == pytest.approx(0.5 * (head + beam), abs=1e-12)
    assert kn(model, h, math.radians(46.0)) == pytest.approx(head + 0.75 * (beam - head),
                                                             abs=1e-12)
    assert kn(model, h, math.radians(47.1)) == pytest.approx(beam, abs=1e-12)
    assert kn(model, h, math.radians(134.0)) == pytest.approx(beam + 0.25 * (follow - beam),
                                                              abs=1e-12)
    rel = np.radians(np.linspace(0.0, 180.0, 3601))
    assert np.abs(np.diff(kn(model, h, rel))).max() < 0.1


@pytest.mark.parametrize('name, c0, c1, c2', [
    ('eq11', 18.23, 0.302, 0.189), ('eq12a', 18.23, 0.302, 0.225),
    ('eq12b', 18.23, 0.302, 0.153), ('eq13', 18.0, 0.30, 0.15),
])
def test_continuous_named_sets(name, c0, c1, c2):
    """Head c0 − (c1 + c2)H, beam c0 − c1·H, following c0 − (c1 − c2)H."""
    model = speed_models.ContinuousWaveModel.named(name)
    np.testing.assert_allclose(kn(model, H_FT, HEAD), c0 - (c1 + c2) * H_FT, atol=1e-12)
    np.testing.assert_allclose(kn(model, H_FT, BEAM), c0 - c1 * H_FT, atol=1e-12)
    np.testing.assert_allclose(kn(model, H_FT, FOLLOWING), c0 - (c1 - c2) * H_FT, atol=1e-12)
    assert model.calm_speed_ms == pytest.approx(kn_to_ms(c0), rel=1e-15)


def test_eq13_rounded_numbers():
    """Eq. 13: head 18 − 0.45H, beam 18 − 0.30H, following 18 − 0.15H (H = 10 ft = 3.048 m)."""
    model = speed_models.ContinuousWaveModel.named('eq13')
    rel = np.array([HEAD, BEAM, -BEAM, FOLLOWING])
    np.testing.assert_allclose(ms_to_kn(model.speed(3.048, rel)), [13.5, 15.0, 15.0, 16.5],
                               atol=1e-12)


def test_speed_broadcasts_and_is_even():
    """speed() broadcasts height against direction and is even in rel."""
    model = speed_models.ContinuousWaveModel(18.0, 0.3, 0.15)
    out = model.speed(np.array([[0.0], [1.0], [2.0]]), np.array([-1.0, 0.0, 1.0, 2.5]))
    assert out.shape == (3, 4)
    np.testing.assert_array_equal(out[:, 0], out[:, 2])


def test_models_do_not_clip():
    """Speeds at or below zero are returned as they are (Sea's min_speed_ms decides)."""
    model = speed_models.ContinuousWaveModel.named('eq13')
    assert kn(model, 40.0, HEAD) == pytest.approx(0.0, abs=1e-12)
    assert kn(model, 50.0, HEAD) == pytest.approx(-4.5, abs=1e-12)
    assert kn(speed_models.JamesSectors(), 40.0, HEAD) < 0.0


def test_nan_height_gives_nan_and_negative_height_is_refused():
    """A NaN height (no data) propagates; a negative height is a ValueError naming hs_m."""
    for model in (speed_models.JamesSectors(), speed_models.ContinuousWaveModel.named('eq11'),
                  speed_models.ConstantSpeed(12.0)):
        assert np.isnan(model.speed(np.nan, 0.0))
    with pytest.raises(ValueError, match=r'hs_m .*-1\.0'):
        speed_models.ContinuousWaveModel.named('eq13').speed(np.array([1.0, -1.0]), 0.0)


def test_constant_speed_ignores_the_sea():
    """A constant-speed ship keeps its speed for every height and direction."""
    model = speed_models.ConstantSpeed(12.0)
    out = model.speed(np.array([0.0, 5.0, 20.0]), np.array([0.0, 1.0, 3.0]))
    np.testing.assert_allclose(out, kn_to_ms(12.0), rtol=1e-15)
    assert model.calm_speed_ms == kn_to_ms(12.0)


@pytest.mark.parametrize('build, fragment', [
    (lambda: speed_models.ConstantSpeed(0.0), r'speed_kn must be > 0, got 0\.0'),
    (lambda: speed_models.ConstantSpeed(float('nan')), 'speed_kn must be finite, got nan'),
    (lambda: speed_models.ContinuousWaveModel(-1.0, 0.3, 0.1), r'c0_kn .*-1\.0'),
    (lambda: speed_models.ContinuousWaveModel(18.0, float('inf'), 0.1), 'c1_kn_per_ft .*inf'),
    (lambda: speed_models.ContinuousWaveModel(18.0, 0.1, 0.3), r'c1_kn_per_ft .*0\.1'),
    (lambda: speed_models.ContinuousWaveModel.named('eq99'), "name .*'eq99'"),
    (lambda: speed_models.JamesSectors(head=(0.0, 0.5)), r'head intercept_kn .*0\.0'),
    (lambda: speed_models.JamesSectors(beam=(17.9, -0.2)), r'beam slope_kn_per_ft .*-0\.2'),
    (lambda: speed_models.JamesSectors(following=(18.5,)), 'following must be'),
    (lambda: speed_models.JamesSectors(transition_deg=90.0), r'transition_deg .*90\.0'),
    (lambda: speed_models.by_name('clipper'), "name .*'clipper'"),
])
def test_nonsense_coefficients_are_refused(build, fragment):
    """Constructors reject nonsense with a ValueError naming the parameter and value."""
    with pytest.raises(ValueError, match=fragment):
        build()


def test_by_name():
    """by_name builds every named model."""
    assert isinstance(speed_models.by_name('james'), speed_models.JamesSectors)
    assert speed_models.by_name('eq12b').c2_kn_per_ft == 0.153
    assert speed_models.by_name('constant', speed_kn=15.0).speed_kn == 15.0
    with pytest.raises(ValueError, match='speed_kn'):
        speed_models.by_name('constant')


def test_folding_the_relative_direction_is_the_float_modulo_bitwise():
    """The comparisons that replace ``% 2π`` give numpy's modulo exactly, edges included."""
    from ship_routing.sea.speed_models import _abs_rel
    rng = np.random.default_rng(7)
    two_pi = 2.0 * np.pi
    edges = np.array([-np.pi, np.pi, -3 * np.pi, 3 * np.pi, 0.0, -0.0, 1e-300, -1e-17,
                      np.nextafter(np.pi, 0.0), np.nextafter(-np.pi, -4.0),
                      np.nextafter(3 * np.pi, 0.0), np.nextafter(-3 * np.pi, 0.0),
                      two_pi - np.pi, -two_pi - np.pi])
    for rel in (rng.uniform(-np.pi, np.pi, 1000), rng.uniform(-3 * np.pi, 3 * np.pi, 1000),
                edges, rng.uniform(-20.0, 20.0, 100), np.array([np.nan, 0.5]),
                np.zeros(0), np.float64(2.5)):
        want = np.abs((np.asarray(rel) + np.pi) % two_pi - np.pi)
        got = _abs_rel(rel)
        np.testing.assert_array_equal(got, want)
        assert np.array_equal(np.signbit(got), np.signbit(want))
        assert np.shape(got) == np.shape(want)


def james_by_hand(h_ft, deg, w):
    """Return James' speed (kn) at |rel| = deg with a linear blend of total width w (SPEC §2.1)."""
    head, beam, follow = 18.29 - 0.529 * h_ft, 17.90 - 0.276 * h_ft, 18.50 - 0.168 * h_ft
    if deg <= 45.0 - w / 2:
        return head
    if deg < 45.0 + w / 2:
        return head + (deg - (45.0 - w / 2)) / w * (beam - head)
    if deg <= 135.0 - w / 2:
        return beam
    if deg < 135.0 + w / 2:
        return beam + (deg - (135.0 - w / 2)) / w * (follow - beam)
    return follow


@pytest.mark.parametrize('deg', [30.0, 40.0, 42.0, 43.0, 44.0, 45.0, 46.5, 48.0, 50.0, 60.0,
                                 120.0, 130.0, 132.0, 134.0, 135.0, 136.0, 138.0, 140.0, 150.0])
def test_benchmark_ship_case1_blends_james_over_5_degrees(deg):
    """SPEC §5's Case 1 ship: sectors blended over 42.5–47.5° and 132.5–137.5° only."""
    ship = hamilton_sea.benchmark_ship(1)
    assert ship.transition_deg == 5.0
    h = 20.0
    got = kn(ship, h, math.radians(deg))
    assert got == pytest.approx(james_by_hand(h, deg, 5.0), abs=1e-9)
    # A blend three times as wide would differ by knots at 40°, 44°, 48°, 130°, ...:
    # the tolerance above is far below that.
    if abs(deg - 45.0) in (1.0, 3.0, 5.0) or abs(deg - 135.0) in (1.0, 3.0, 5.0):
        assert abs(got - james_by_hand(h, deg, 15.0)) > 0.3


@pytest.mark.parametrize('rel', [
    [0.0, 2.5 * math.pi],      # s = rel + π from π to 3.5π: only the upper turn folds
    [-2.0 * math.pi, -0.2],    # s from −π to π − 0.2: only the lower turn folds
    [-10.0, 1.0],              # s below −2π: the float modulo, not the comparisons
    [0.5, 3.5 * math.pi],      # s up to 4.5π, beyond two turns
])
def test_folding_beyond_one_side_of_a_turn(rel):
    """|rel| folded onto [0, π] by hand (rel ± 2πk) when only one end leaves [−π, π)."""
    want = []
    for r in rel:
        while r >= math.pi:
            r -= 2.0 * math.pi
        while r < -math.pi:
            r += 2.0 * math.pi
        want.append(abs(r))
    got = speed_models._abs_rel(np.array(rel))
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)


def test_folding_a_single_precision_direction_computes_in_double():
    """A float32 direction (as read from a forecast file) is folded in float64 arithmetic."""
    rel = np.array([0.7, -2.9, 4.1], dtype=np.float32)
    got = speed_models._abs_rel(rel)
    assert got.dtype == np.float64
    np.testing.assert_array_equal(got, np.abs((rel.astype(float) + np.pi) % (2 * np.pi) - np.pi))


def test_constant_speed_broadcasts_from_either_argument():
    """The answer has the broadcast shape of hs_m and rel, whichever is the array."""
    model = speed_models.ConstantSpeed(0.5)
    v = kn_to_ms(0.5)
    np.testing.assert_array_equal(model.speed(2.0, np.array([0.0, 1.0, 2.0])), [v, v, v])
    np.testing.assert_array_equal(model.speed(np.array([2.0, np.nan]), 1.0), [v, np.nan])
    assert model.speed(np.zeros((2, 1)), np.zeros(3)).shape == (2, 3)


def test_smallest_legal_coefficients_are_accepted():
    """Bounds are c0 > 0, c1 >= |c2|, intercepts > 0, slopes >= 0 and speed_kn > 0, not 1."""
    model = speed_models.ContinuousWaveModel(0.5, 0.2, -0.2)
    # c1 = |c2| with c2 < 0: head seas (cos 0 = 1) keep the calm speed at any height.
    assert kn(model, 10.0, HEAD) == pytest.approx(0.5, abs=1e-12)
    assert kn(model, 10.0, FOLLOWING) == pytest.approx(0.5 - 4.0, abs=1e-12)
    assert speed_models.ContinuousWaveModel(18.0, 0.2, 0.2).c1_kn_per_ft == 0.2
    james = speed_models.JamesSectors(head=(0.5, 0.0))
    assert kn(james, 10.0, HEAD) == pytest.approx(0.5, abs=1e-12)
    assert speed_models.ConstantSpeed(0.5).calm_speed_ms == kn_to_ms(0.5)
    with pytest.raises(ValueError, match=r'^c0_kn \(calm-water speed\) must be > 0, got 0\.0$'):
        speed_models.ContinuousWaveModel(0.0, 0.3, 0.1)


@pytest.mark.parametrize('build, message', [
    (lambda: speed_models.ContinuousWaveModel(float('nan'), 0.3, 0.1),
     'c0_kn must be finite, got nan'),
    (lambda: speed_models.ContinuousWaveModel(18.0, 0.3, float('inf')),
     'c2_kn_per_ft must be finite, got inf'),
    (lambda: speed_models.JamesSectors(transition_deg=float('nan')),
     'transition_deg must be finite, got nan'),
    (lambda: speed_models.JamesSectors(beam=(float('nan'), 0.2)),
     'beam intercept_kn must be finite, got nan'),
    (lambda: speed_models.JamesSectors(following=(18.5, float('inf'))),
     'following slope_kn_per_ft must be finite, got inf'),
    (lambda: speed_models.by_name('constant'),
     "speed_kn is required for the 'constant' model, got None"),
    (lambda: speed_models.by_name('clipper'),
     "name must be one of ['constant', 'james', 'eq11', 'eq12a', 'eq12b', 'eq13'], "
     "got 'clipper'"),
    (lambda: speed_models.ContinuousWaveModel.named('eq13').speed(np.array([1, -1]), 0.0),
     'hs_m must be >= 0 (or NaN for no data), got np.float64(-1.0)'),
])
def test_refusals_word_the_whole_message(build, message):
    """The whole message: the parameter's own name and the value as given (not a fragment)."""
    with pytest.raises(ValueError) as info:
        build()
    assert str(info.value) == message


@pytest.mark.parametrize('head, beam, following, top', [
    ((20.0, 0.5), (17.9, 0.276), (18.5, 0.168), 20.0),
    ((18.29, 0.529), (21.0, 0.276), (18.5, 0.168), 21.0),
    ((18.29, 30.0), (17.9, 25.0), (19.5, 20.0), 19.5),
])
def test_james_calm_speed_is_the_largest_intercept(head, beam, following, top):
    """calm_speed_ms is max(a_head, a_beam, a_following) in m/s, whichever sector has it."""
    model = speed_models.JamesSectors(head=head, beam=beam, following=following)
    assert model.calm_speed_ms == pytest.approx(kn_to_ms(top), rel=1e-15)
    assert speed_models.JamesSectors().calm_speed_ms == pytest.approx(kn_to_ms(18.50), rel=1e-15)


@pytest.mark.parametrize('w, deg', [(0.5, 45.0), (0.5, 45.1), (0.5, 134.9), (89.0, 90.7),
                                    (89.0, 91.0), (89.0, 60.0), (89.0, 100.0)])
def test_james_narrow_and_wide_blends(w, deg):
    """Blends narrower than 1° still blend; one 89° wide ramps up from 90.5° (SPEC §2.1)."""
    model = speed_models.JamesSectors(transition_deg=w)
    h = 10.0
    assert kn(model, h, math.radians(deg)) == pytest.approx(james_by_hand(h, deg, w), abs=1e-9)


def test_speed_slope_is_eq11_and_its_derivative():
    """speed_slope gives eq. 11's V and ∂V/∂rel = c2·sin(rel)·H (kn per rad, H in feet)."""
    c0, c1, c2 = 18.0, 0.30, 0.15
    model = speed_models.ContinuousWaveModel(c0, c1, c2)
    h_ft = np.array([[0.0], [4.0], [25.0]])
    rel = np.array([-2.5, -0.4, 0.0, 0.7, 1.6, 3.0])
    vel, dv = model.speed_slope(ft_to_m(h_ft), rel)
    assert vel.shape == dv.shape == (3, 6)
    np.testing.assert_allclose(ms_to_kn(vel), c0 - (c1 + c2 * np.cos(rel)) * h_ft,
                               rtol=0, atol=1e-12)
    np.testing.assert_allclose(ms_to_kn(dv), c2 * np.sin(rel) * h_ft, rtol=0, atol=1e-12)
    # The slope is the derivative of speed(): a central difference of eq. 11 agrees.
    h = 1e-6
    numeric = (model.speed(ft_to_m(h_ft), rel + h) - model.speed(ft_to_m(h_ft), rel - h)) / (2 * h)
    np.testing.assert_allclose(dv, numeric, rtol=1e-7, atol=1e-12)
    # V rises as the sea comes round from the bow (rel = 0) to the stern: the slope has its sign.
    assert dv[2, 3] > 0.0 > dv[2, 1]


def test_speed_slope_with_a_negative_c2_and_no_data():
    """A negative c2 turns the slope's sign; a NaN height gives NaN for both."""
    model = speed_models.ContinuousWaveModel(12.0, 0.4, -0.25)
    vel, dv = model.speed_slope(ft_to_m(8.0), 1.2)
    assert ms_to_kn(vel) == pytest.approx(12.0 - (0.4 - 0.25 * math.cos(1.2)) * 8.0, abs=1e-12)
    assert ms_to_kn(dv) == pytest.approx(-0.25 * math.sin(1.2) * 8.0, abs=1e-12)
    vel, dv = model.speed_slope(np.array([np.nan, 0.0]), 0.5)
    assert np.isnan(vel[0]) and np.isnan(dv[0]) and dv[1] == 0.0
    assert ms_to_kn(vel[1]) == pytest.approx(12.0, abs=1e-12)
