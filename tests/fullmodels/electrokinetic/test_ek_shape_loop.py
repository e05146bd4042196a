"""The shape loop's under-relaxed step (soft_particle._elastic_shape), with a stand-in disc."""
import numpy as np
import pytest

from fullmodels.electrokinetic.elastic_disc import SurfaceLoad
from fullmodels.electrokinetic.soft_particle import _elastic_shape


class ThresholdDisc:
    """Converges only for loads whose largest coefficient is at most ``limit``."""

    def __init__(self, limit):
        self.limit, self.calls = limit, []

    def solve(self, load, initial=None):
        self.calls.append(float(np.abs(load.cos).max()))
        if self.calls[-1] > self.limit:
            raise RuntimeError("neo-Hookean disc: Newton did not converge")
        return ("shape", self.calls[-1], initial)


def _load(a):
    return SurfaceLoad(np.full((3, 2), float(a)), np.zeros((3, 2)))


def test_the_full_load_is_applied_when_it_converges():
    shape, applied = _elastic_shape(ThresholdDisc(10.0), _load(4.0), _load(2.0), "prev")
    assert shape == ("shape", 4.0, "prev") and applied.cos.max() == 4.0


@pytest.mark.parametrize("limit, expected", [(3.0, 3.0), (2.5, 2.5)])
def test_a_failed_solve_steps_halfway_then_a_quarter_from_the_previous_load(limit, expected):
    disc = ThresholdDisc(limit)
    shape, applied = _elastic_shape(disc, _load(4.0), _load(2.0), "prev")
    assert applied.cos.max() == pytest.approx(expected) and shape[2] == "prev"
    assert disc.calls[0] == 4.0


def test_the_first_iterate_relaxes_from_no_load_and_the_failure_is_raised_when_all_fail():
    _, applied = _elastic_shape(ThresholdDisc(2.0), _load(4.0), None, None)
    assert applied.cos.max() == pytest.approx(2.0)
    with pytest.raises(RuntimeError, match="did not converge"):
        _elastic_shape(ThresholdDisc(0.5), _load(4.0), None, None)
