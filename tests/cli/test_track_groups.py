"""cli.track_groups: the scenario's particle groups by name, their statistics and plot legend
(on a hand-made result: no tracking run needed)."""
from types import SimpleNamespace

import numpy as np
import pytest

from cli.track_groups import format_groups, group_figure, group_summaries, groups_of


def _scenario(tmp_path, body):
    f = tmp_path / "s.toml"
    f.write_text(body)
    return f


def test_groups_follow_the_toml(tmp_path):
    f = _scenario(tmp_path, '[[particles]]\nname = "small"\npositions = [[0,0,0],[1,0,0]]\n'
                            '[[particles]]\nn = 3\nposition = [0,0,0]\n'
                            '[[particles]]\nname = "big"\nposition = [0,0,0]\n')
    assert groups_of(f, 6) == [("small", slice(0, 2)), ("group 2", slice(2, 5)),
                               ("big", slice(5, 6))]
    assert groups_of(f, 7) == [("all particles", slice(0, 7))]   # counts differ: no guessing


def _result(n=3):
    pos = np.zeros((4, n, 3))
    pos[:, :, 2] = -np.arange(4)[:, None] * (1 + np.arange(n))[None, :]
    pos[-1, 2] = np.nan                                           # the last one left
    recs = [{"diameter": 1e-3 * (i + 1), "residence_time": 1.0 - 0.5 * (i == 2),
             "exit": "outlet" if i == 2 else None, "n_impacts": i, "re_max": 10.0 * i}
            for i in range(n)]
    final = SimpleNamespace(v=np.array([[0, 0, -1.0], [0, 0, -2.0], [0, 0, -3.0]]))
    return SimpleNamespace(n=n, positions=pos, t_end=1.0, final=final,
                           particle_summary=lambda: recs)


def test_group_statistics_and_text():
    res = _result()
    s = group_summaries(res, [("a", slice(0, 2)), ("b", slice(2, 3))])
    assert s[0]["name"] == "a" and s[0]["n_particles"] == 2
    assert s[0]["final_mean_velocity"] == pytest.approx([0, 0, -1.5])
    assert s[0]["impacts"] == 1 and s[0]["exits"] == {"inside": 2}
    assert s[1]["exits"] == {"outlet": 1} and s[1]["final_mean_velocity"] is None
    assert s[1]["residence_time"]["mean"] == 0.5
    assert s[1]["exit_fractions"]["outlet"]["fraction"] == 1.0
    assert s[1]["exit_fractions"]["outlet"]["ci95"][0] == pytest.approx(0.2065, abs=1e-4)  # Wilson
    text = "\n".join(format_groups(s))
    assert "[a] 2 particles" in text and "[b] 1 particle," in text
    assert "outlet 1/1 (1; 95 % 0.21-1)" in text


def test_plot_legend_names_the_groups():
    pytest.importorskip("matplotlib")
    import matplotlib.pyplot as plt

    fig = group_figure(_result(), [("0.5 mm", slice(0, 2)), ("2 mm", slice(2, 3))])
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    plt.close(fig)
    assert labels == ["0.5 mm", "2 mm"]

