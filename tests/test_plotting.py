"""The pictures: rendered, and holding what they should."""

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from skchain import KinematicChainEstimator  # noqa: E402
from skchain.datasets import make_articulated  # noqa: E402
from skchain.plotting import plot_chain, plot_proximity, plot_trajectories  # noqa: E402


@pytest.fixture(scope="module")
def fitted():
    scene = make_articulated("human", noise=0.5, outlier_fraction=0.05, random_state=0)
    return scene, KinematicChainEstimator(10, random_state=0).fit(scene.X)


def _render(ax, path):
    ax.figure.savefig(path)
    plt.close(ax.figure)
    return path.stat().st_size


def test_trajectories_with_chains(fitted, tmp_path):
    scene, model = fitted
    ax = plot_trajectories(scene.X, model=model, frame=20)
    labels = [c.get_label() for c in ax.collections]
    assert "outliers" in labels
    assert sum(label.startswith("part ") for label in labels) == 10
    # One marker per link (the joints and axes), on top of the tracks.
    markers = [c for c in ax.collections if c.get_label().startswith("_")]
    assert len(markers) == 9
    grey = [c for c in ax.collections if c.get_label() == "outliers"][0]
    np.testing.assert_allclose(grey.get_facecolor()[0][:3], 0.7)
    assert ax.get_title() == "frame 21"
    assert _render(ax, tmp_path / "tracks.png") > 10_000


def test_trajectories_on_a_video_frame(fitted, tmp_path):
    scene, _ = fitted
    image = np.zeros((480, 640))
    ax = plot_trajectories(scene.X, scene.labels, image=image)
    assert len(ax.images) == 1
    assert _render(ax, tmp_path / "frame.png") > 5_000


@pytest.mark.parametrize("second", [False, True])
def test_proximity_heat_map(fitted, tmp_path, second):
    _, model = fitted
    ax = plot_proximity(model, second=second)
    assert len(ax.texts) == 100
    values = model.second_proximity_ if second else model.proximity_
    assert ax.texts[1].get_text() == f"{values[0, 1] * 1e4:.0f}"
    assert len(ax.patches) == 2 * 9  # every link framed on both sides
    assert "second" in ax.get_title() if second else "smallest" in ax.get_title()
    assert _render(ax, tmp_path / "proximity.png") > 10_000


def test_chain_diagram(fitted, tmp_path):
    scene, model = fitted
    ax = plot_chain(scene.chains[0])
    texts = sorted(t.get_text() for t in ax.texts)
    assert texts.count("axis") == 4 and texts.count("joint") == 5
    assert "body" in texts and "lleg" in texts
    dashed = [line for line in ax.lines if line.get_linestyle() == "--"]
    assert len(dashed) == 4
    assert _render(ax, tmp_path / "chain.png") > 5_000
    ax = plot_chain(model.chains_[0], names={int(s): f"p{s}" for s in model.segments_})
    assert sum(t.get_text().startswith("p") for t in ax.texts) == 10
    plt.close(ax.figure)


def test_true_colours_with_a_fitted_skeleton_and_a_precomputed_model(fitted, tmp_path):
    from skchain import LocalSubspaceClustering, SubspaceRANSAC
    from sklearn.pipeline import Pipeline

    scene, model = fitted
    # True labels colour the tracks; the skeleton stays the model's.
    ax = plot_trajectories(scene.X, scene.labels, model=model)
    skeleton = [line for line in ax.lines if line.get_color() == "k" and line.get_linestyle() == "-"]
    assert len(skeleton) == 18 and all(np.isfinite(line.get_xydata()).all() for line in skeleton)
    plt.close(ax.figure)
    pipe = Pipeline([
        ("segment", LocalSubspaceClustering(10, random_state=0)),
        ("reject", SubspaceRANSAC(random_state=0)),
        ("chain", KinematicChainEstimator(segmenter="precomputed")),
    ])
    with_column = pipe[:-1].fit_transform(scene.X)
    chain_step = pipe[-1].fit(with_column)
    ax = plot_trajectories(with_column, model=chain_step)
    assert _render(ax, tmp_path / "pipeline.png") > 10_000


def test_bad_input_to_the_plots():
    from sklearn.exceptions import NotFittedError

    with pytest.raises(NotFittedError, match="not fitted"):
        plot_proximity(KinematicChainEstimator(2))
    with pytest.raises(ValueError, match="an x and a y per frame"):
        plot_trajectories(np.ones((4, 5)))
    with pytest.raises(ValueError, match="must be 2-D"):
        plot_trajectories(np.ones(6))
