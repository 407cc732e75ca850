"""LocalSubspaceClustering(window=): the affinity summed over sliding windows of frames."""

import numpy as np
import pytest

from skchain import LocalSubspaceClustering
from skchain.cluster._windows import AUTO_WINDOW, auto_window, sliding_windows
from skchain.datasets import make_rigid_motions
from skchain.metrics import segmentation_error


def _lose(X, unseen):
    """``X`` with the frames where ``unseen`` (n_tracks x n_frames) is true set to NaN."""
    X = X.copy()
    X[np.repeat(unseen, 2, axis=1)] = np.nan
    return X


def _approaching_objects(seed, n_points, life, n_frames=30):
    """Two rigid clouds driving towards a pinhole camera, each track seen for ``life`` frames.

    The clouds start 9 units away, move 0.25 a frame towards the camera and
    so double their image size over the clip: strong perspective.
    """
    rng = np.random.default_rng(seed)
    X, labels = [], []
    for k in range(2):
        cloud = rng.uniform(-1, 1, (n_points, 3))
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        velocity = rng.normal(size=3) * [0.3, 0.3, 0.0] + [0.0, 0.0, -0.25]
        start = np.array([rng.uniform(-1.5, 1.5), rng.uniform(-1, 1), 9.0])
        frames = []
        for f in range(n_frames):
            angle = 0.05 * f  # about the axis, by Rodrigues' formula
            K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
            R = np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K
            P = cloud @ R.T + start + velocity * f
            frames.append(500 * P[:, :2] / P[:, 2:3])
        X.append(np.stack(frames, axis=1).reshape(n_points, -1))
        labels += [k] * n_points
    X = np.vstack(X) + 0.5 * rng.normal(size=(2 * n_points, 2 * n_frames))
    born = rng.integers(0, n_frames - life + 1, len(X))
    frame = np.arange(n_frames)
    return _lose(X, (frame < born[:, None]) | (frame >= born[:, None] + life)), np.array(labels)


def test_windows_double_up_to_the_whole_clip_and_cover_every_frame():
    for n_frames, window in [(20, 5), (12, 5), (7, 7), (30, 2)]:
        windows = sliding_windows(n_frames, window)
        assert windows[-1] == (0, n_frames)
        lengths = sorted({length for _, length in windows})
        assert lengths[0] == window and lengths[-1] == n_frames
        assert all(b == 2 * a for a, b in zip(lengths[:-2], lengths[1:-1]))
        for length in lengths:
            starts = [start for start, size in windows if size == length]
            # Every frame in some window of each length; none past the end.
            assert starts[0] == 0 and starts[-1] == n_frames - length
            assert max(np.diff(starts), default=0) <= max(1, length // 4)


def test_one_window_of_the_whole_clip_is_the_whole_clip_segmentation():
    X, _ = make_rigid_motions(n_motions=3, random_state=0)
    whole = LocalSubspaceClustering(3, refine=None, random_state=0).fit(X)
    windowed = LocalSubspaceClustering(3, refine=None, window=X.shape[1] // 2, random_state=0).fit(X)
    np.testing.assert_array_equal(windowed.labels_, whole.labels_)
    np.testing.assert_allclose(windowed.affinity_matrix_.toarray(), whole.affinity_matrix_, atol=1e-12)
    assert (windowed.n_windows_ == 1).all()
    assert not hasattr(whole, "n_windows_")


def test_short_tracks_under_perspective_are_segmented():
    # 300 tracks a cloud, each seen for 10 of 30 frames.
    for seed in range(3):
        X, labels = _approaching_objects(seed, n_points=300, life=10)
        model = LocalSubspaceClustering(2, window=6, random_state=0).fit(X)
        assert segmentation_error(labels, model.labels_) <= 0.02
        assert (model.labels_ >= 0).all() and (model.n_windows_ > 0).all()


def test_the_whole_clip_ties_tracks_of_different_times_together():
    # Without the whole clip's window over the filled tracks, the windows
    # link only tracks seen at the same time, and this scene was cut by
    # time: 45% wrong, the early tracks against the late ones.
    X, labels = _approaching_objects(0, n_points=300, life=10)
    model = LocalSubspaceClustering(2, window=6, random_state=0).fit(X)
    seen = ~np.isnan(X[:, ::2])
    born = seen.argmax(axis=1)
    assert segmentation_error(labels, model.labels_) <= 0.02
    early = born < np.median(born)
    assert abs(np.mean(model.labels_[early]) - np.mean(model.labels_[~early])) < 0.1


def test_windows_find_the_number_of_motions_and_predict():
    X, labels = make_rigid_motions(n_motions=3, random_state=1)
    model = LocalSubspaceClustering("auto", window=6, random_state=0).fit(X)
    assert model.n_clusters_ == 3
    assert segmentation_error(labels, model.labels_) == 0.0
    np.testing.assert_array_equal(model.predict(X), model.labels_)


@pytest.mark.parametrize(
    "X, window, match",
    [
        (np.zeros((20, 11)), 2, "even number|11 columns"),
        (make_rigid_motions(2, random_state=0)[0], 31, "at most 30 frames"),
    ],
)
def test_bad_windows_raise_value_error_naming_the_fix(X, window, match):
    with pytest.raises(ValueError, match=match):
        LocalSubspaceClustering(2, window=window).fit(X)


def test_a_tiny_input_is_one_window_of_all_its_tracks():
    # 8 tracks, fewer than a local subspace's 8 neighbors and the track.
    X, _ = make_rigid_motions(2, n_points=4, noise=0.0, random_state=0)
    model = LocalSubspaceClustering(2, window=3, random_state=0).fit(X)
    assert (model.n_windows_ == len(sliding_windows(30, 3))).all()
    assert sorted(set(model.labels_)) == [0, 1]


def test_tracks_seen_a_third_of_an_affine_clip_are_segmented_by_windows():
    # The whole clip misclassifies 44.3% of this scene (seed 0) and 1.7% of
    # the two others; windows of 6 frames 0-0.3%.
    frames = np.arange(30)
    for seed in range(3):
        X, labels = make_rigid_motions(n_motions=3, n_points=100, random_state=seed)
        born = np.random.default_rng(seed).integers(0, 21, len(X))
        X = _lose(X, (frames < born[:, None]) | (frames >= born[:, None] + 10))
        model = LocalSubspaceClustering(3, window=6, random_state=0).fit(X)
        assert segmentation_error(labels, model.labels_) <= 0.01


def test_affinities_add_up_over_the_windows_two_rows_share():
    from skchain.cluster._windows import windowed_affinity

    X = np.zeros((3, 8))  # 4 frames
    X[1, 6:] = np.nan  # row 1 unseen in frame 4
    X[2, :2] = np.nan  # row 2 unseen in frame 1
    windows = [(0, 2), (1, 2), (2, 2), (0, 4)]
    affinity, n_windows = windowed_affinity(X, windows, lambda rows: np.ones((len(rows), len(rows))), 2)
    # Frames 1-2: rows 0, 1; 2-3: all; 3-4: rows 0, 2; the whole clip: row 0 alone (skipped).
    np.testing.assert_array_equal(affinity.toarray(), [[3, 2, 2], [2, 2, 1], [2, 1, 2]])
    np.testing.assert_array_equal(n_windows, [3, 2, 2])


def test_a_motion_whose_tracks_all_die_young_still_gets_its_subspace():
    X, labels = make_rigid_motions(n_motions=2, n_points=100, random_state=0)
    frames = np.arange(30)
    born = np.random.default_rng(0).integers(0, 21, 100)
    short = np.repeat((frames < born[:, None]) | (frames >= born[:, None] + 10), 2, axis=1)
    X[100:][short] = np.nan  # the second motion's tracks seen 10 frames each
    model = LocalSubspaceClustering(2, window=6, random_state=0).fit(X)
    assert segmentation_error(labels, model.labels_) <= 0.02
    assert [basis.shape[1] for basis in model.subspaces_] == [4, 4]
    assert segmentation_error(labels, model.predict(X)) <= 0.05


def test_a_fit_without_windows_leaves_no_window_count_behind():
    X, _ = make_rigid_motions(n_motions=2, random_state=0)
    model = LocalSubspaceClustering(2, window=5, random_state=0).fit(X)
    assert hasattr(model, "n_windows_")
    model.set_params(window=None).fit(X)
    assert not hasattr(model, "n_windows_")


def test_auto_slides_windows_only_where_tracks_are_born_and_lost():
    X, _ = make_rigid_motions(n_motions=2, n_points=50, n_frames=30, random_state=0)
    frame = np.arange(30)
    rng = np.random.default_rng(0)
    born = rng.integers(0, 15, len(X))[:, None]
    lost = born + rng.integers(8, 16, len(X))[:, None]
    tracker = _lose(X, (frame < born) | (frame >= lost))
    assert auto_window(tracker) == AUTO_WINDOW
    # Gaps inside tracks: random entries, or a stretch lost and found.
    assert auto_window(_lose(X, rng.uniform(size=(len(X), 30)) < 0.3)) is None
    assert auto_window(_lose(X, (frame >= born) & (frame < born + 10))) is None
    # Complete, a few tracks found late (under a tenth of the entries), no
    # trajectories (odd columns), a clip of one window, a track never seen.
    assert auto_window(X) is None
    assert auto_window(_lose(X, (frame < 10) & (np.arange(len(X)) < 10)[:, None])) is None
    assert auto_window(np.hstack([X, X[:, :1]])) is None
    assert auto_window(tracker[:, : 2 * AUTO_WINDOW]) is None
    never = X.copy()
    never[0] = np.nan
    assert auto_window(never) is None
    # A frame with an x but not a y is no gap: the error says so.
    half = tracker.copy()
    half[0, 1] = 0.0 if np.isnan(half[0, 1]) else np.nan
    with pytest.raises(ValueError, match="an x but not a y"):
        LocalSubspaceClustering(2, window="auto").fit(half)


def test_auto_window_is_the_whole_clip_or_windows_as_the_tracks_say():
    X, labels = _approaching_objects(0, n_points=150, life=10)
    auto = LocalSubspaceClustering(2, window="auto", random_state=0).fit(X)
    windowed = LocalSubspaceClustering(2, window=AUTO_WINDOW, random_state=0).fit(X)
    assert auto.window_ == AUTO_WINDOW
    np.testing.assert_array_equal(auto.labels_, windowed.labels_)
    complete, _ = make_rigid_motions(n_motions=2, random_state=0)
    model = LocalSubspaceClustering(2, window="auto", random_state=0).fit(complete)
    assert model.window_ is None and not hasattr(model, "n_windows_")
    assert LocalSubspaceClustering(2, random_state=0).fit(X).window_ is None
    assert LocalSubspaceClustering(2, window=5, random_state=0).fit(complete).window_ == 5


def test_a_failed_auto_fit_keeps_the_last_window():
    X, _ = _approaching_objects(0, n_points=150, life=10)
    model = LocalSubspaceClustering(2, window="auto", random_state=0).fit(X)
    labels = model.labels_.copy()
    with pytest.raises(ValueError, match="n_clusters"):
        # More segments than tracks: the windowed fit fails.
        model.set_params(n_clusters=len(X) + 1).fit(X)
    assert model.window_ == AUTO_WINDOW
    np.testing.assert_array_equal(model.labels_, labels)
