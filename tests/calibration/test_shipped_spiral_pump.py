"""The shipped spiral-pump impact surrogate against fresh full-model runs (validation step).

At the two held-out Latin-hypercube points of seed 0 (`calibration.campaign_spiral_pump.
holdout_points`: 0.81 mm, 1182 kg/m3, 2901 rpm, 24.3 m3/h and 1.78 mm, 1486 kg/m3, 3149 rpm,
34.5 m3/h; 40 particles, seeds 201 and 202, as the campaign's points) the surrogate's impacts per
particle and mean normal impact speed on the impeller blades, guide vanes and casing must agree
with the full model (`fullmodels.machines.spiral_pump_point`) within 2 of its stated one-sigma
uncertainties (the fit's leave-one-out error of ln y, docs/machines.md, "Surrogate"): in ln y,
with the 0.5/N count shift of the fit on the rates. About a minute of CPU per point."""
import math

import pytest

KINDS = ("impeller", "guide", "casing")


@pytest.mark.validation
def test_surrogate_matches_fresh_full_model_runs():
    from calibration import registry
    from rom.artifact import default_artifact
    from rom.impacts import impacts

    art = default_artifact("spiral-pump", kind="spiral_pump_impacts")
    spec = registry.get("spiral-pump")
    shift = 0.5 / art.params["particles"]
    misses = []
    for p in spec.holdout(2, 0):
        full = spec.model.run(p)
        sur = {s.kind: s for s in impacts(p["particle_diameter"], p["density"], p["speed"],
                                          p["flow_rate"], art)}
        for k in KINDS:
            s = sur[k]
            rate = full[f"impacts_per_particle_{k}"]
            d = abs(math.log((rate + shift) / (s.impacts_per_particle + shift)))
            sigma = s.uncertainty_rel * max(s.impacts_per_particle, shift) \
                / (s.impacts_per_particle + shift)
            print(f"{p['particle_diameter'] * 1e3:.2f} mm {k}: impacts per particle full "
                  f"{rate:.2f}, surrogate {s.impacts_per_particle:.2f} (ln error {d:.2f}, "
                  f"sigma {sigma:.2f})")
            if d > 2 * sigma:
                misses.append((p["particle_diameter"], k, "rate", rate, s.impacts_per_particle,
                               d, sigma))
            vn = full[f"normal_speed_{k}_m_per_s"]
            d = abs(math.log(vn / s.normal_speed_m_per_s))
            print(f"{p['particle_diameter'] * 1e3:.2f} mm {k}: normal speed full {vn:.3f}, "
                  f"surrogate {s.normal_speed_m_per_s:.3f} m/s (ln error {d:.2f}, sigma "
                  f"{s.normal_speed_uncertainty_rel:.2f})")
            if d > 2 * s.normal_speed_uncertainty_rel:
                misses.append((p["particle_diameter"], k, "v_n", vn, s.normal_speed_m_per_s, d,
                               s.normal_speed_uncertainty_rel))
    assert not misses, misses
