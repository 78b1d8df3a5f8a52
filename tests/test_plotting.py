"""The plotting leaf (models/plotting.py): histories, shapes, an animation saved as GIF."""
from pathlib import Path

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

from boomdeploy import scenario as S  # noqa: E402
from boomdeploy.models import plotting  # noqa: E402
from boomdeploy.models.outputs import simulate_scenario  # noqa: E402

EXAMPLES = Path(__file__).parents[1] / "examples"


@pytest.fixture(scope="module")
def result():
    sc = S.read(EXAMPLES / "unequal_booms.toml")
    return simulate_scenario(S.Scenario(hub=sc.hub, booms=sc.booms, end=S.End(1.6),
                                        solver=sc.solver), shapes_at=np.linspace(0, 1.6, 9))


def test_histories_and_shapes(result):
    ax = plotting.histories(result, ["theta[0]", "theta[1]"])
    assert len(ax.lines) == 2 + len(result.lockups)
    np.testing.assert_array_equal(ax.lines[0].get_ydata(), result.series["theta[0]"])
    with pytest.raises(KeyError, match="theta\\[7\\]"):
        plotting.histories(result, ["theta[7]"])
    ax = plotting.histories(result, "theta[1]")          # one name: that output (it plotted "t", then failed)
    np.testing.assert_array_equal(ax.lines[0].get_ydata(), result.series["theta[1]"])
    ax = plotting.shapes(result)
    assert len(ax.lines) == len(result.shapes) == 9 * 2


def test_animation_saves_a_gif(result, tmp_path):
    anim = plotting.animate(result)
    anim.save(tmp_path / "run.gif", writer="pillow", fps=5)
    assert (tmp_path / "run.gif").read_bytes()[:6] in (b"GIF89a", b"GIF87a")
