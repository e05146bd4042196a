"""Published design laws, for comparison with the surrogates (numpy only)."""
import numpy as np


def focusing_length_law(beta, ca, C=0.29):
    """Focusing length L_focus/H ≈ C / (β³ Ca_e) of an elastic particle in a square channel.

    Villone et al. (seed 003) eq. 15, with C = 0.29 fitted there from β ∈ {0.1, 0.3} and
    Ca_e ∈ {0.001, 0.01, 0.1} (Newtonian liquid, inertialess flow). L_focus is the axial
    distance a particle starting on the diagonal at 90 % of the available distance from the
    centre travels before reaching 1 % of it; lengths in units of the side H.

    >>> round(float(focusing_length_law(0.3, 0.1)), 1)   # H = 100 µm: about 1 cm
    107.4
    >>> round(float(focusing_length_law(0.1, 0.001)))    # H = 100 µm: about 29 m
    290000
    """
    beta = np.asarray(beta, dtype=float)
    ca = np.asarray(ca, dtype=float)
    if np.any(~(beta > 0)) or np.any(~(beta < 1)):
        raise ValueError(f"beta = {beta!r} must lie in (0, 1)")
    if np.any(~(ca > 0)) or np.any(~np.isfinite(ca)):
        raise ValueError(f"ca = {ca!r} must be positive and finite")
    return C / (beta ** 3 * ca)
