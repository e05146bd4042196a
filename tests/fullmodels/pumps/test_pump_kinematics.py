"""Pump kinematics (Liu, Maxey & Karniadakis 2004, eqs. 12-17): velocities are the time derivatives of positions, the stated
symmetries hold, the beads stay inside the channel and never overlap."""
import numpy as np
import pytest

from fullmodels.pumps.kinematics import (
    GearKinematics,
    PeristalticKinematics,
    gear_min_spacing,
    make_kinematics,
)

UM = 1e-6
KINEMATICS = [
    PeristalticKinematics(),
    PeristalticKinematics(parasitic_x3=0.1, width=10 * UM, frequency=2.5),
    PeristalticKinematics(index_base=1),
    GearKinematics(),
    GearKinematics(frequency=2.0, spacing=5 * UM),
]


@pytest.mark.parametrize("k", KINEMATICS, ids=lambda k: f"{k.design}")
def test_velocities_are_time_derivatives(k):
    T = k.period
    h = 1e-6 * T
    for t in np.linspace(0, T, 13):
        fd = (k.positions(t + h) - k.positions(t - h)) / (2 * h)     # O(h^2) central difference
        scale = np.abs(k.velocities(t)).max()
        assert np.abs(fd - k.velocities(t)).max() < 1e-6 * scale


@pytest.mark.parametrize("k", KINEMATICS, ids=lambda k: f"{k.design}")
def test_motion_is_periodic(k):
    for t in (0.0, 0.13 * k.period):
        np.testing.assert_allclose(k.positions(t + k.period), k.positions(t), atol=1e-12 * UM)


@pytest.mark.parametrize("k", KINEMATICS, ids=lambda k: f"{k.design}")
def test_symmetry_maps_state_to_later_state(k):
    """The symmetry used to average over T/2 (peristaltic) or T/4 (gear) holds bead by bead."""
    dt = k.symmetry_fraction * k.period
    perm = k.symmetry_permutation()
    for t in np.linspace(0, k.period, 7):
        y, v = k.positions(t), k.velocities(t)
        y2, v2 = k.positions(t + dt), k.velocities(t + dt)
        np.testing.assert_allclose(y2[perm], k.mirror(y), atol=1e-9 * UM)
        np.testing.assert_allclose(v2[perm], k.mirror(v), atol=1e-9 * np.abs(v).max())


def test_peristaltic_initial_state_matches_eqs_12_13():
    k = PeristalticKinematics()
    y = k.positions(0.0) / UM
    np.testing.assert_allclose(y[:, 0], [7, 9.7, 12.4, 15.1, 17.8, 20.5])
    # n = 0..5: sin((n-1) pi/2) = -1, 0, 1, 0, -1, 0
    np.testing.assert_allclose(y[:, 1], [-1.5, 0, 1.5, 0, -1.5, 0], atol=1e-12)
    v = k.velocities(0.0) / (k.radius * k.omega)
    np.testing.assert_allclose(v[:, 0], 2 * 0.2 / 1.5 * np.array([1, -1, 1, -1, 1, -1]))
    np.testing.assert_allclose(v[:, 1], [0, 1, 0, -1, 0, 1], atol=1e-12)
    assert k.prescribed()[:, :2].all() and not k.prescribed()[:, 2].any()


def test_index_base_one_is_a_quarter_period_shift():
    k0, k1 = PeristalticKinematics(), PeristalticKinematics(index_base=1)
    for t in (0.0, 0.21):
        np.testing.assert_allclose(k1.positions(t), k0.positions(t + k0.period / 4), atol=1e-15)


def test_peristaltic_beads_stay_in_channel_and_apart():
    k = PeristalticKinematics()
    t = np.linspace(0, k.period, 400)
    assert k.min_gap(t) > 0.05 * UM          # the x1 motion keeps them apart (seed §3)
    assert k.min_wall_gap(t) > -1e-9 * UM    # beads just touch the x2 walls at the ends of the stroke
    assert abs(k.min_wall_gap(t)) < 1e-3 * UM


def test_parasitic_x3_is_prescribed_with_stated_amplitude():
    k = PeristalticKinematics(parasitic_x3=0.1)
    assert k.prescribed().all()
    t = np.linspace(0, k.period, 200)
    amp = max(np.abs(k.positions(s)[:, 2]).max() for s in t)
    assert abs(amp - 0.15 * UM) < 1e-3 * UM


def test_gear_lobes_rotate_rigidly_and_mesh_without_overlap():
    k = GearKinematics()
    c = k.centres()
    for t in np.linspace(0, k.period, 50):
        y = k.positions(t)
        np.testing.assert_allclose(np.linalg.norm(y - c, axis=1), k.radius)
        # each lobe is a touching pair (eqs. 14-17: diametrically opposite at distance a)
        assert abs(np.linalg.norm(y[0] - y[1]) - 2 * k.radius) < 1e-12
        assert abs(np.linalg.norm(y[2] - y[3]) - 2 * k.radius) < 1e-12
    t = np.linspace(0, k.period, 1000)
    assert k.min_lobe_gap(t) >= 0.1 * UM - 1e-12
    assert k.min_wall_gap(t) >= 0.5 * UM - 1e-12
    # counter-rotation: upper lobe clockwise, lower lobe counter-clockwise
    _, rate = k.angles(0.0)
    assert rate[0] < 0 and rate[1] < 0 and rate[2] > 0 and rate[3] > 0


def test_gear_min_spacing_closed_form():
    a = 1.5 * UM
    assert abs(gear_min_spacing(a, 0.0) - 2 * np.sqrt(2) * a) < 1e-4 * a


def test_bad_input_raises_valueerror_naming_value():
    with pytest.raises(ValueError, match="width"):
        PeristalticKinematics(width=1 * UM)
    with pytest.raises(ValueError, match="frequency"):
        PeristalticKinematics(frequency=-1.0)
    with pytest.raises(ValueError, match="parasitic_x3"):
        PeristalticKinematics(parasitic_x3=1.5)
    with pytest.raises(ValueError, match="design"):
        make_kinematics("screw")
    with pytest.raises(ValueError, match="phases"):
        PeristalticKinematics().phase_times(0)


def test_phase_times_cover_symmetry_window():
    k = PeristalticKinematics(frequency=2.0)
    t = k.phase_times(16)
    assert len(t) == 16 and t[0] == 0.0 and abs(t[-1] - 0.25 * 15 / 16) < 1e-15


@pytest.mark.parametrize("k", [PeristalticKinematics(), GearKinematics()], ids=lambda k: k.design)
def test_full_period_extension_by_symmetry(k):
    """Series sampled over the symmetry window, extended by the mirror map, equal direct sampling."""
    from fullmodels.pumps.model import full_period_series

    V = np.array([k.velocities(t) for t in k.phase_times(8)])
    full = full_period_series(k, V)
    tf = np.arange(len(full)) * k.period / len(full)
    np.testing.assert_allclose(full, [k.velocities(t) for t in tf], atol=1e-12 * np.abs(V).max())


def test_trig_max_abs_band_limited():
    from fullmodels.pumps.model import trig_max_abs

    t = np.arange(8) / 8
    x = np.sin(2 * np.pi * t + 0.3) + 0.3 * np.cos(4 * np.pi * t)
    tt = np.linspace(0, 1, 200001)
    exact = np.abs(np.sin(2 * np.pi * tt + 0.3) + 0.3 * np.cos(4 * np.pi * tt)).max()
    assert abs(trig_max_abs(x[:, None]) - exact) < 1e-3 * exact
    assert trig_max_abs(x[:, None]) >= np.abs(x).max()
