"""The seed-sweep command's run list and pairing (its runs are recorded in docs, not run here)."""
from fullmodels.electrokinetic import seed_sweeps


def test_runs_cover_six_moduli_both_field_sets_and_the_four_humps_once_each():
    runs = seed_sweeps.runs()
    assert len(runs) == len(set(runs)) == 6 + 3 * 2 + 4 * 2
    moduli = [G for s, G, E, r1, r2 in runs if s == "moduli"]
    assert moduli[0] == 20.0 and moduli[-1] == 200.0 and moduli == sorted(moduli)
    assert {E for s, G, E, *_ in runs if s in ("field", "moduli")} == {10e3, 20e3, 30e3, 40e3}
    assert all(abs(r1 + r2 - 180e-6) < 1e-12 for *_, r1, r2 in runs)


def test_pairs_report_separation_and_the_exit_difference():
    row = dict(field_V_per_m=30e3, r1_m=60e-6, r2_m=120e-6)
    rows = [dict(row, shear_modulus_Pa=20.0, outlet="lower", exit_position_m=60e-6),
            dict(row, shear_modulus_Pa=200.0, outlet="upper", exit_position_m=140e-6),
            dict(row, shear_modulus_Pa=50.2, outlet="lower", exit_position_m=70e-6)]
    (p,) = seed_sweeps.pairs(rows)
    assert p["separated"] and p["outlets"] == ["lower", "upper"]
    assert abs(p["exit_difference_m"] - 80e-6) < 1e-12
