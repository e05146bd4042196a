"""FCMSystem on small FEM meshes: input validation, discrete symmetry, resistance vs mobility,
wall rules, torques. (Accuracy against outside references: test_fcm_verification.py.)"""
import math

import numpy as np
import pytest

from fullmodels.fcm import FCMSystem, LinearFlow
from fullmodels.fcm.spectral import grand_mobility_periodic
from fullmodels.fem.mesh import BoxMesh
from fullmodels.fem.stokes import StokesSolver


@pytest.fixture(scope="module")
def periodic():
    return StokesSolver(BoxMesh((1.0, 1.0, 1.0), (8, 8, 8), (True, True, True)), 1.0, tol=1e-10)


@pytest.fixture(scope="module")
def channel():
    # periodic in x, walls in y and z; h = 0.5, a = 0.8 -> sigma1/h = 0.90
    return StokesSolver(BoxMesh((6.0, 3.0, 3.0), (12, 6, 6), (True, False, False)), 2.0, tol=1e-10)


def test_bad_input(channel):
    with pytest.raises(ValueError, match="radius"):
        FCMSystem(channel, 0.0)
    with pytest.raises(ValueError, match="radius"):
        FCMSystem(channel, float("nan"))
    with pytest.raises(ValueError, match="wall_rule"):
        FCMSystem(channel, 0.8, wall_rule="mirror")
    with pytest.raises(ValueError, match=r"under-resolved: sigma1/h = 0\.2.*must be >= 0\.5"):
        FCMSystem(channel, 0.2)
    f = FCMSystem(channel, 0.8)
    with pytest.raises(ValueError, match="outside the fluid domain"):
        f.mobility([[1.0, 3.2, 1.5]], [[1.0, 0, 0]])
    with pytest.raises(ValueError, match="positions must have shape"):
        f.mobility([[1.0, 1.5]], [[1.0, 0, 0]])
    with pytest.raises(ValueError, match="forces must be"):
        f.mobility([[1.0, 1.5, 1.5]], [[1.0, 0]])
    with pytest.raises(ValueError, match="prescribed must be a boolean"):
        f.resistance([[1.0, 1.5, 1.5]], [[1.0, 0, 0]], prescribed=[[1, 0, 0]])
    with pytest.raises(ValueError, match="trace"):
        LinearFlow(gradient=np.eye(3))
    # x is periodic: a position beyond the box along x wraps and is accepted
    f.mobility([[7.0, 1.5, 1.5]], [[1.0, 0, 0]])


@pytest.mark.parametrize("dipole", [False, True])
def test_discrete_mobility_is_symmetric(channel, dipole):
    f = FCMSystem(channel, 0.8, dipole=dipole, tol=1e-9)
    Y = np.array([[2.0, 1.3, 1.4], [3.9, 1.7, 1.6]])
    cols = []
    for n in range(2):
        for c in range(3):
            F = np.zeros((2, 3))
            F[n, c] = 1.0
            cols.append(f.mobility(Y, F).velocities.ravel())
    M = np.array(cols).T
    assert np.abs(M - M.T).max() < 1e-7 * np.abs(M).max()
    assert np.all(np.linalg.eigvalsh(0.5 * (M + M.T)) > 0)


def test_resistance_inverts_mobility(channel):
    f = FCMSystem(channel, 0.8, dipole=True, tol=1e-6)
    Y = np.array([[2.0, 1.3, 1.4], [3.9, 1.7, 1.6], [5.2, 1.5, 1.2]])
    F = np.array([[1.0, 0.3, 0.0], [-0.5, 0.8, 0.1], [0.2, -0.4, 0.6]])
    mob = f.mobility(Y, F)
    res = f.resistance(Y, mob.velocities)
    assert np.abs(res.forces - F).max() < 1e-4 * np.abs(F).max()
    assert np.abs(res.velocities - mob.velocities).max() < 1e-5 * np.abs(mob.velocities).max()
    assert np.abs(res.torques).max() == 0.0
    # stresslets agree between the two problems (same physical state)
    assert np.abs(res.stresslets - mob.stresslets).max() < 1e-4 * np.abs(mob.stresslets).max()
    # partly prescribed: x components prescribed, y and z force-free
    pres = np.zeros((3, 3), dtype=bool)
    pres[:, 0] = True
    Vt = mob.velocities.copy()
    r2 = f.resistance(Y, Vt, prescribed=pres)
    assert np.abs(r2.velocities[:, 0] - Vt[:, 0]).max() < 1e-2 * np.abs(Vt[:, 0]).max()   # < 1% (the FCM accuracy target)
    assert np.all(r2.forces[:, 1:] == 0.0)
    # and a known force on an unprescribed component is honoured
    r3 = f.resistance(Y, Vt, prescribed=pres, forces=np.where(pres, 0.0, F))
    assert np.abs(r3.forces - F).max() < 1e-4 * np.abs(F).max()


def test_linearity_and_warm_start(channel):
    f = FCMSystem(channel, 0.8, tol=1e-7)
    Y = np.array([[2.0, 1.3, 1.4], [3.9, 1.7, 1.6]])
    F = np.array([[1.0, 0.3, 0.0], [-0.5, 0.8, 0.1]])
    v1 = f.mobility(Y, F).velocities
    r2 = f.mobility(Y, 2 * F)            # warm-started from the previous moments
    assert np.allclose(r2.velocities, 2 * v1, rtol=0, atol=1e-6 * np.abs(v1).max())


def test_wall_rules(channel):
    Y = [[3.0, 0.45, 1.5]]                       # 0.45 from the wall y = 0: the envelope is cut
    F = [[1.0, 0.0, 0.0]]
    tr = FCMSystem(channel, 0.8, wall_rule="truncate")
    rn = FCMSystem(channel, 0.8, wall_rule="renormalise")
    st_t, st_r = tr.stencil(Y), rn.stencil(Y)
    b_t = st_t.spread(np.array(F), np.zeros((1, 3, 3)))
    b_r = st_r.spread(np.array(F), np.zeros((1, 3, 3)))
    # nodal loads sum to the force that reaches the fluid (partition of unity)
    mass = st_t.mass1[0]
    assert 0.6 < mass < 0.9
    assert b_t.sum(axis=0)[0] == pytest.approx(mass, rel=1e-10)
    assert b_r.sum(axis=0)[0] == pytest.approx(1.0, rel=1e-10)
    # monopoles only: renormalising scales the spread force and the average by 1/mass each, so
    # V_renormalise = V_truncate / mass^2 exactly (Stokes is linear)
    tr0 = FCMSystem(channel, 0.8, dipole=False, wall_rule="truncate")
    rn0 = FCMSystem(channel, 0.8, dipole=False, wall_rule="renormalise")
    vt = tr0.mobility(Y, F).velocities[0, 0]
    vr = rn0.mobility(Y, F).velocities[0, 0]
    assert vr == pytest.approx(vt / mass ** 2, rel=1e-7)
    # with dipoles too the renormalised sphere is more mobile (full force applied)
    assert tr.mobility(Y, F).velocities[0, 0] < rn.mobility(Y, F).velocities[0, 0]


def test_torque_and_shear_against_gridfree_fcm(periodic):
    # fully periodic 8^3, a/L = 0.2 (sigma1/h = 0.9): FEM vs the exact grid-free periodic FCM
    a = 0.2
    f = FCMSystem(periodic, a, tol=1e-7)
    Y = np.array([[0.43, 0.52, 0.47]])
    M = grand_mobility_periodic(Y, a, 1.0)
    T = np.array([[0.3, -0.2, 1.0]])
    r = f.mobility(Y, np.zeros((1, 3)), torques=T)
    assert np.allclose(r.angular_velocities[0], M[3:6, 3:6] @ T[0], rtol=0, atol=2e-2 * np.abs(M[5, 5]))
    assert np.abs(r.velocities).max() < 1e-3 * np.abs(r.angular_velocities).max() * a
    shear = LinearFlow(gradient=[[0, 1.0, 0], [0, 0, 0], [0, 0, 0]], origin=tuple(Y[0]))
    r = f.mobility(Y, np.zeros((1, 3)), background=shear)
    assert r.angular_velocities[0] == pytest.approx([0, 0, -0.5], abs=5e-3)
    e = r.strain_rates[0]
    dev = e - np.trace(e) / 3 * np.eye(3)          # the isotropic part (discrete div u) is not a moment
    assert np.abs(dev).max() < 1e-6                 # zero mean strain enforced (eq. 6)
    assert abs(np.trace(e)) < 1e-4
    S_expected = 0.5 * math.sqrt(2) / M[8, 8]              # s = (E : B_xy) / M_SS, E_xy = 1/2
    assert r.stresslets[0, 0, 1] * math.sqrt(2) == pytest.approx(S_expected, rel=2e-2)
