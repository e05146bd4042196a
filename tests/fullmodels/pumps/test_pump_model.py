"""Pump model on the FCM/FEM stack (Liu, Maxey & Karniadakis 2004, sections 3-4).

Default tests run coarse grids with few phase points (a few seconds each); the checks against the seed's
published figures are marked ``validation`` (pytest -m validation) and state source and tolerance.
"""
import json
import math

import numpy as np
import pytest

from fullmodels.pumps import run_point

UM = 1e-6
BASE = dict(design="peristaltic", width=4 * UM, radius=1.5 * UM, frequency=1.0, viscosity=1e-3,
            resolution="coarse", phases=4, dipole=True)

REQUIRED_KEYS = ("design", "width_m", "Q_over_a3omega", "Q_m3_per_s", "Q_nl_per_h", "F1max", "F2max",
                 "efficiency", "omega_t0", "resolution", "wall_time_s")


@pytest.fixture(scope="module")
def coarse():
    return run_point(BASE)


def test_record_has_issue_keys_and_is_json(coarse):
    for k in REQUIRED_KEYS:
        assert k in coarse
    json.dumps(coarse)
    assert len(coarse["omega_t0"]) == 6
    a3w = (1.5 * UM) ** 3 * 2 * math.pi
    assert abs(coarse["Q_m3_per_s"] - coarse["Q_over_a3omega"] * a3w) < 1e-12 * a3w
    assert abs(coarse["Q_nl_per_h"] - coarse["Q_m3_per_s"] * 3.6e15) < 1e-9 * abs(coarse["Q_nl_per_h"])


def test_coarse_peristaltic_flow_sign_and_magnitude(coarse):
    """Net flow towards -x1 (seed §3 and appendix: 'net flow, from right to left'), |Q|/(a^3 w) of order
    the seed's 1.426. Tolerance: a factor 1.5 either way on this coarse grid (sigma1/h = 0.56, 4 phases);
    the converged value is checked in test_validation_mean_flow_rate."""
    q = coarse["Q_over_a3omega"]
    assert q < 0
    assert 1.426 / 1.5 < abs(q) < 1.426 * 1.5


def test_bead_velocity_tracking_within_one_percent(coarse):
    assert coarse["velocity_tracking_error"] < 0.01


def test_forces_and_efficiency_are_sane(coarse):
    # x2 strokes need more force than the x1 jiggle (seed figs. 5-7: F2max ~ 4-6, F1max ~ 1.2-1.5)
    assert coarse["F2max"] > coarse["F1max"] > 0
    assert coarse["power_dot"] > 0            # dissipation of torque-free beads is positive
    assert 0 < coarse["efficiency"] < 10


def test_stokes_linearity_in_frequency_and_viscosity(coarse):
    """Stokes flow: Q/(a^3 w) and F/(6 pi mu w a^2) do not depend on w or mu (to solver precision)."""
    other = run_point(dict(BASE, frequency=3.7, viscosity=2.5e-3))
    assert abs(other["Q_over_a3omega"] - coarse["Q_over_a3omega"]) < 1e-6 * abs(coarse["Q_over_a3omega"])
    assert abs(other["F2max"] - coarse["F2max"]) < 1e-6 * coarse["F2max"]
    assert abs(other["Q_m3_per_s"] / coarse["Q_m3_per_s"] - 3.7) < 1e-5


def test_bad_params_raise_valueerror():
    with pytest.raises(ValueError, match="resolution"):
        run_point(dict(BASE, resolution="ultra"))
    with pytest.raises(ValueError, match="design"):
        run_point(dict(BASE, design="screw"))
    with pytest.raises(ValueError, match="viscosity"):
        run_point(dict(BASE, viscosity=-1.0))
    with pytest.raises(ValueError, match="widht"):
        run_point(dict(BASE, widht=4e-6))


def test_gear_pump_straight_channel_runs_and_pumps_forward():
    """Gear pump, straight channel (docs/pumps.md geometry): the lobes' outer sides move towards +x1, so the
    net flow is towards +x1 (seed §4: Q/(a^3 w) = +1.483 with a cavity). Sign only on this coarse grid."""
    rec = run_point(dict(BASE, design="gear", phases=2, cavity="none"))
    assert rec["Q_over_a3omega"] > 0
    assert rec["velocity_tracking_error"] < 0.01
    assert len(rec["omega_t0"]) == 4


def test_gear_pump_figure8_cavity_mapped_mesh_runs():
    """The lobed (figure-8) cavity on the mapped hexahedral mesh: one phase point, coarse. At t = 0 the
    instantaneous flow is forward (+x1) and the targets are met."""
    rec = run_point(dict(BASE, design="gear", phases=1, cavity="figure8"))
    assert rec["cavity"] == "figure8"
    assert rec["Q_t0_over_a3omega"] > 0
    assert rec["velocity_tracking_error"] < 0.01


# ------------------------------------------------------------------------------------------ validation
# Measured values behind the expectations below: docs/pumps.md, "Measured results".

@pytest.mark.validation
@pytest.mark.parametrize("wall_rule", [
    "renormalise",
    pytest.param("truncate", marks=pytest.mark.xfail(strict=True, reason=(
        "measured -1.4699 (fine) / -1.4684 (xfine): 3.1%/3.0% above |-1.426|, just outside 3%"))),
])
def test_validation_mean_flow_rate(wall_rule):
    """Liu, Maxey & Karniadakis (2004) §3: mean Q/(a^3 w) = -1.426 (dipole on). Tolerance 3%, fine grid, 16 phases,
    under both wall rules (both are checked; they differ by 1.1%)."""
    rec = run_point(dict(BASE, resolution="fine", phases=16, wall_rule=wall_rule))
    assert abs(rec["Q_over_a3omega"] / -1.426 - 1) < 0.03, rec["Q_over_a3omega"]


@pytest.mark.validation
@pytest.mark.xfail(strict=True, reason=(
    "measured: without stresslets |Q| is 8.0% LARGER (fine, truncate: -1.5875 vs -1.4699), the seed says "
    "7.5% less; the FCM stresslet itself is verified against Batchelor's S = 20/3 pi mu a^3 E (fcm-shear)"))
def test_validation_dipole_effect():
    """Liu, Maxey & Karniadakis (2004) §5: without the dipole the flow rate is 7.5% less. Tolerance: +-3 percentage points."""
    on = run_point(dict(BASE, resolution="fine", phases=8))
    off = run_point(dict(BASE, resolution="fine", phases=8, dipole=False))
    drop = 1 - abs(off["Q_over_a3omega"]) / abs(on["Q_over_a3omega"])
    assert abs(drop - 0.075) < 0.03, drop


FIG15 = [0.223, -0.009, -0.265, -0.002, 0.271, -0.047]


@pytest.mark.validation
def test_validation_rotation_rates_at_t0_six_micron_channel():
    """Liu, Maxey & Karniadakis (2004) fig. 15 caption: Omega3/w at t = 0 = 0.223, -0.009, -0.265, -0.002, 0.271, -0.047
    (beads n = 0..5). Tolerance 0.005 each. Channel height 6 µm (§3's channel); see the next
    test for the 6.4 µm channel the appendix names. Also discriminates the indexing: n = 1..6 gives a
    different pattern (docs/pumps.md)."""
    rec = run_point(dict(BASE, resolution="fine", phases=1))
    err = np.abs(np.array(rec["omega_t0"]) - FIG15)
    assert err.max() < 0.005, rec["omega_t0"]
    other = run_point(dict(BASE, resolution="fine", phases=1, index_base=1))
    assert np.abs(np.array(other["omega_t0"]) - FIG15).max() > 0.05


@pytest.mark.validation
@pytest.mark.xfail(strict=True, reason=(
    "measured at H = 6.4 µm (fine, truncate): [0.251, -0.005, -0.323, -0.001, 0.328, -0.046], up to "
    "0.058 off fig. 15; the caption values match the 6 µm channel instead"))
def test_validation_rotation_rates_at_t0_appendix_channel():
    """Liu, Maxey & Karniadakis (2004) appendix: 'the height of the channel has been expanded to 6.4 µm' for fig. 15-18."""
    rec = run_point(dict(BASE, resolution="fine", phases=1, height=6.4 * UM))
    assert np.abs(np.array(rec["omega_t0"]) - FIG15).max() < 0.005, rec["omega_t0"]


@pytest.mark.validation
def test_validation_flow_rate_at_t0():
    """Liu, Maxey & Karniadakis (2004) appendix: Q(t=0)/(a^3 w) = -1.57 from FCM (DNS -1.57 to -1.63), 6.4 µm channel.
    Tolerance 3%."""
    rec = run_point(dict(BASE, resolution="fine", phases=1, height=6.4 * UM))
    assert abs(rec["Q_t0_over_a3omega"] / -1.57 - 1) < 0.03, rec["Q_t0_over_a3omega"]


@pytest.mark.validation
def test_validation_parasitic_x3():
    """Liu, Maxey & Karniadakis (2004) §5, fig. 14: a 10% x3 oscillation changes the net flow by ~0.3%. Tolerance: below 1%."""
    base = run_point(dict(BASE, resolution="medium", phases=8))
    par = run_point(dict(BASE, resolution="medium", phases=8, parasitic_x3=0.1))
    assert abs(par["Q_over_a3omega"] / base["Q_over_a3omega"] - 1) < 0.01


@pytest.mark.validation
@pytest.mark.xfail(strict=True, reason=(
    "measured (medium): |Q| = 1.478, 1.475, 1.303, 1.314, 1.388, 1.413 and efficiency 0.467, 0.589, "
    "0.745, 0.798, 0.853, 0.868 at W = 3.2, 4, 7, 10, 15, 20 µm: |Q| is flat from 3.2 to 4 µm with a "
    "minimum near 7-10 µm, and the efficiency rises monotonically; neither claim is reproduced"))
def test_validation_width_sweep_claims():
    """Liu, Maxey & Karniadakis (2004) §3, figs. 7-8: net flow rises from W = 3.2 to 4 µm and falls beyond; best efficiency at
    10 µm among the swept widths. Tested, not assumed (medium grid, 8 phases)."""
    recs = {W: run_point(dict(BASE, resolution="medium", phases=8, width=W * UM))
            for W in (3.2, 4.0, 7.0, 10.0, 15.0, 20.0)}
    q = {W: abs(r["Q_over_a3omega"]) for W, r in recs.items()}
    assert q[4.0] > q[3.2] and q[4.0] > q[7.0] > q[10.0] > q[20.0]
    eff = {W: r["efficiency"] for W, r in recs.items()}
    assert max(eff, key=eff.get) == 10.0, eff


@pytest.mark.validation
def test_validation_gear_pump_mean_flow_rate():
    """Liu, Maxey & Karniadakis (2004) §4: gear pump mean Q/(a^3 w) = +1.483. Our geometry (figure-8 cavity, docs/pumps.md) is
    inferred, not fitted; tolerance 10% (the issue's estimate of the geometric sensitivity is 10-40%)."""
    rec = run_point(dict(BASE, design="gear", resolution="medium", phases=8, cavity="figure8"))
    assert abs(rec["Q_over_a3omega"] / 1.483 - 1) < 0.10, rec["Q_over_a3omega"]


@pytest.mark.validation
def test_validation_gear_pump_best_efficiency_at_4um():
    """Liu, Maxey & Karniadakis (2004) §4, fig. 13: for the gear pump the optimum efficiency is at a width of 4 µm (among the
    widths swept there: 3.2, 4, 10, 20 µm). Medium grid, 8 phases, figure-8 cavity."""
    eff = {W: run_point(dict(BASE, design="gear", resolution="medium", phases=8, cavity="figure8",
                             width=W * UM))["efficiency"] for W in (3.2, 4.0, 10.0, 20.0)}
    assert max(eff, key=eff.get) == 4.0, eff
