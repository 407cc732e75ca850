"""KT3DMoSeg: the reader on files written here, and the real clips when present."""

import os
from pathlib import Path

import numpy as np
import pytest
from scipy.io import savemat

from skchain.datasets import load_kt3dmoseg, load_kt3dmoseg_clip
from skchain.datasets._kt3dmoseg import KT3DMOSEG_ENV

# The clips are not shipped with skchain; the tests that need them skip
# cleanly without a copy (SKCHAIN_KT3DMOSEG, or ../shared/data/kt3dmoseg).
_DEFAULT = Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "kt3dmoseg"


@pytest.fixture(scope="module")
def kt3dmoseg_path():
    path = Path(os.environ.get(KT3DMOSEG_ENV, _DEFAULT))
    if not any(path.glob("*_Tracks.mat")):
        pytest.skip(f"KT3DMoSeg not found at {path}; set {KT3DMOSEG_ENV}")
    return path


def _write_clip(folder, name, n_tracks=6, n_frames=7, seed=0):
    rng = np.random.default_rng(seed)
    y = np.ones((3, n_tracks, n_frames))
    y[:2] = rng.uniform(0, 100, size=(2, n_tracks, n_frames))
    visible = np.ones((n_tracks, n_frames), dtype=np.uint8)
    visible[0, :3] = 0  # born in frame 4
    visible[1, 5:] = 0  # lost after frame 5
    y[:, 0, :3] = 0.0  # junk where unobserved, as the dataset has
    labels = np.arange(n_tracks) % 2 + 1
    savemat(
        folder / f"{name}_Tracks.mat", {"Data": {"ySparse": y, "visibleSparse": visible, "GtLabel": labels}}
    )
    return y, visible, labels


def test_clip_is_read_with_nan_where_unobserved(tmp_path):
    y, visible, labels = _write_clip(tmp_path, "Seq001_Clip01")
    clip = load_kt3dmoseg_clip(tmp_path / "Seq001_Clip01_Tracks.mat")
    assert clip.name == "Seq001_Clip01" and clip.n_frames == 7 and clip.n_motions == 2
    assert clip.X.shape == (6, 14)
    np.testing.assert_array_equal(np.isnan(clip.X), ~np.repeat(visible.astype(bool), 2, axis=1))
    np.testing.assert_array_equal(clip.observed, visible.astype(bool))
    # x_f, y_f of trajectory p is column 2f, 2f+1 of row p.
    assert clip.X[2, 2 * 4] == pytest.approx(y[0, 2, 4]) and clip.X[2, 2 * 4 + 1] == pytest.approx(y[1, 2, 4])
    np.testing.assert_array_equal(clip.labels, labels - 1)


def test_clips_are_sorted_and_found_through_the_environment(tmp_path, monkeypatch):
    for seed, name in enumerate(["Seq028_clip03", "Seq028_Clip01", "Seq005_Clip01"]):
        _write_clip(tmp_path, name, seed=seed)
    monkeypatch.setenv(KT3DMOSEG_ENV, str(tmp_path))
    assert [clip.name for clip in load_kt3dmoseg()] == ["Seq005_Clip01", "Seq028_Clip01", "Seq028_clip03"]


def test_absent_or_empty_folder_is_a_clear_error(tmp_path, monkeypatch):
    with pytest.raises(ValueError, match="KT3DMoSeg folder not found.*SKCHAIN_KT3DMOSEG"):
        load_kt3dmoseg(tmp_path / "nowhere")
    monkeypatch.setenv(KT3DMOSEG_ENV, str(tmp_path / "nowhere"))
    with pytest.raises(ValueError, match="KT3DMoSeg folder not found"):
        load_kt3dmoseg()
    with pytest.raises(ValueError, match="holds no \\*_Tracks.mat"):
        load_kt3dmoseg(tmp_path)


def test_a_file_without_the_fields_is_a_clear_error(tmp_path):
    savemat(tmp_path / "a_Tracks.mat", {"Data": {"ySparse": np.ones((3, 2, 2))}})
    with pytest.raises(ValueError, match="lacks the KT3DMoSeg field"):
        load_kt3dmoseg_clip(tmp_path / "a_Tracks.mat")
    savemat(tmp_path / "b_Tracks.mat", {"other": 1})
    with pytest.raises(ValueError, match="no struct 'Data'"):
        load_kt3dmoseg_clip(tmp_path / "b_Tracks.mat")
    (tmp_path / "c_Tracks.mat").write_text("not a MATLAB file")
    with pytest.raises(ValueError, match="Cannot read"):
        load_kt3dmoseg_clip(tmp_path / "c_Tracks.mat")


def test_the_22_clips(kt3dmoseg_path):
    clips = load_kt3dmoseg(kt3dmoseg_path)
    assert len(clips) == 22
    for clip in clips:
        assert 10 <= clip.n_frames <= 20 and 2 <= clip.n_motions <= 5
        assert clip.X.shape == (clip.labels.size, 2 * clip.n_frames)
        assert set(np.unique(clip.labels)) == set(range(clip.n_motions))
        missing = 1 - clip.observed.mean()
        assert 0.14 < missing < 0.55  # the README's 15-54%
        assert np.all(np.isfinite(clip.X[np.repeat(clip.observed, 2, axis=1)]))


def test_local_subspace_clustering_labels_the_short_real_tracks(kt3dmoseg_path):
    # k given. Measured: 27.2% mean misclassification over all labeled
    # tracks (-1 counts as wrong), 2.5% left -1 (benchmarks/missing.py
    # --kt3dmoseg prints the per-clip table); giving -1 to every track seen in
    # fewer than 8 frames instead: 47.1%.
    import warnings

    from skchain import LocalSubspaceClustering
    from skchain.metrics import segmentation_error

    errors, unlabeled = [], []
    for clip in load_kt3dmoseg(kt3dmoseg_path):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            labels = LocalSubspaceClustering(clip.n_motions, window=None, random_state=0).fit(clip.X).labels_
        errors.append(segmentation_error(clip.labels, labels))
        unlabeled.append(np.mean(labels < 0))
        # Every track is seen in at least 5 frames (10 coordinates against a
        # 4-dimensional subspace) except one never seen at all.
        tellable = clip.observed.sum(axis=1) >= 3
        assert np.mean(labels[tellable] >= 0) > 0.9
    assert np.mean(errors) < 0.30
    assert np.mean(unlabeled) < 0.05


def test_windows_of_frames_segment_the_perspective_clips(kt3dmoseg_path):
    # Measured with window=8: 15.6% mean misclassification (tuning half
    # 13.6%, held-out half 17.5%), one track left -1 (never seen), against
    # 27.2% and 2.5% over the whole clip (benchmarks/missing.py --kt3dmoseg).
    # window="auto" takes those windows on every clip: its tracks are born
    # and lost (15-54% of the entries unobserved, none in holes).
    import warnings

    from skchain import LocalSubspaceClustering
    from skchain.metrics import segmentation_error

    errors, unlabeled = [], []
    for clip in load_kt3dmoseg(kt3dmoseg_path):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            model = LocalSubspaceClustering(clip.n_motions, window="auto", random_state=0).fit(clip.X)
        assert model.window_ == 8
        errors.append(segmentation_error(clip.labels, model.labels_))
        unlabeled.append(np.mean(model.labels_ < 0))
    assert np.mean(errors) < 0.18
    assert np.mean(unlabeled) < 0.001


def test_the_articulated_segmenter_fits_the_largest_clip(kt3dmoseg_path):
    # 1,018 tracks: the sparse spectral path. Lanczos converged to machine
    # precision never did on this clip (ArpackNoConvergence from the fit).
    import warnings

    from skchain.cluster import ArticulatedMotionClustering

    clip = max(load_kt3dmoseg(kt3dmoseg_path), key=lambda clip: len(clip.X))
    assert len(clip.X) > 1000
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        labels = ArticulatedMotionClustering(clip.n_motions, random_state=0).fit(clip.X).labels_
    assert set(np.unique(labels[labels >= 0])) == set(range(clip.n_motions))
