"""Inertial lift on a rigid neutrally buoyant sphere in a square channel (Ho & Leal 1974; Hood,
Lee & Roper 2015): the parameter table of the ``inertial-lift`` campaign and of the combined
(inertia + deformability) migration queries, and the scalings the layers share.

Lengths in units of the channel side H (cross-section [-1/2, 1/2]²), velocities in units of the
mean velocity ū. The lift force on a sphere of radius a = βH/2 at (y, z) is, to leading order in
the particle Reynolds number (Hood, Lee & Roper 2015, section 2: the O(Re_p) term),

    F_L = ρ U_m² a⁴ c_L(β, y, z) / H²,                                         (1)

with U_m = κ ū the centreline velocity (κ = u(0, 0)/ū, :func:`problems.duct.centreline_to_mean`).
The lift velocity of the force-free sphere is its lateral mobility times F_L; written with the
unbounded Stokes mobility 1/(6πµa) and a velocity coefficient c_v (= the wall-corrected mobility
in units of 1/(6πµa) applied to c_L, computed by the full model),

    v_L / ū = c_v(β, y, z) κ² Re β³ / (48 π),   Re = ρ ū H / µ                  (2)

(the form of :mod:`rom.inertia`, eq. 1, which uses c_L and 1/(6πµa) in place of c_v).
"""
from .parameters import Parameter, ParameterTable

# FCM near a wall: the sphere's centre must stay inside the channel; DuctLift takes a < H/4
PARAMETERS = ParameterTable(
    Parameter("beta", "1", 0.0, 0.5, "confinement D/H of the rigid sphere", lo_open=True,
              hi_open=True, validated=(0.15, 0.3)),
    Parameter("y", "H", -0.5, 0.5, "sphere centre, lateral coordinate (|y| < (1 - beta)/2)",
              lo_open=True, hi_open=True),
    Parameter("z", "H", -0.5, 0.5, "sphere centre, lateral coordinate (|z| < (1 - beta)/2)",
              lo_open=True, hi_open=True),
)

# the O(Re_p) theory is a regular perturbation in the channel Reynolds number (Ho & Leal 1974):
# above this Re an answer is an extrapolation of it (docs/inertia.md, "Order of the theory")
REYNOLDS_THEORY_MAX = 1.0


def velocity_scale(beta, reynolds):
    """v_L/ū per unit c_v, eq. (2): κ² Re β³/(48π)."""
    import math

    from .duct import centreline_to_mean

    return centreline_to_mean() ** 2 * float(reynolds) * float(beta) ** 3 / (48.0 * math.pi)
