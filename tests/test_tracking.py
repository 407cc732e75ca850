"""From a rendered video to tracks to a chain (OpenCV)."""

import numpy as np
import pytest

cv2 = pytest.importorskip("cv2")

from skchain import KinematicChainEstimator  # noqa: E402
from skchain.datasets import make_planar_arm_video  # noqa: E402
from skchain.metrics import chain_scores, segmentation_error  # noqa: E402
from skchain.tracking import read_video, track_features  # noqa: E402


@pytest.fixture(scope="module")
def video(tmp_path_factory):
    path = tmp_path_factory.mktemp("video") / "arm.avi"
    return make_planar_arm_video(path, random_state=3)


def _true_positions(scene, start_points, start_frames):
    """Where each tracked point truly is in every frame: its link's motion."""
    n_frames = scene.poses.shape[0]
    truth = np.full((len(start_points), n_frames, 2), np.nan)
    for i, (point, frame) in enumerate(zip(start_points, start_frames)):
        link = scene.part_at(point, frame)[0]
        if link < 0:
            continue
        angle, x0, y0 = scene.poses[frame, link]
        c, s = np.cos(angle), np.sin(angle)
        local = np.array([[c, s], [-s, c]]) @ (point - (x0, y0))
        for f in range(n_frames):
            angle, x0, y0 = scene.poses[f, link]
            c, s = np.cos(angle), np.sin(angle)
            truth[i, f] = np.array([[c, -s], [s, c]]) @ local + (x0, y0)
    return truth


def test_the_video_file_reads_back(video):
    frames = read_video(video.path)
    assert len(frames) == len(video.frames)
    # Motion-JPEG is lossy, but close.
    assert np.mean(np.abs(frames[5].astype(float) - video.frames[5])) < 5


def test_tracks_follow_the_true_motion(video):
    tracks = track_features(video.path)
    points = tracks.X.reshape(len(tracks.X), -1, 2)
    starts = points[np.arange(len(points)), tracks.first_frame]
    truth = _true_positions(video, starts, tracks.first_frame)
    on_arm = ~np.isnan(truth[:, 0, 0])
    assert on_arm.mean() >= 0.95
    error = np.linalg.norm(points[on_arm] - truth[on_arm], axis=2)
    # Measured on this video: median 0.64 px, 95% under 3 px (the
    # flow drifts a little from frame to frame; the video is Motion-JPEG).
    assert np.nanmedian(error) < 1.0
    assert np.nanpercentile(error, 95) < 4.0
    # Tracks are lost and found: some start late, NaN outside their frames.
    assert np.any(tracks.first_frame > 0)
    assert np.all(np.isnan(points[tracks.first_frame > 0, 0]))


def test_video_to_tracks_to_chain(video):
    tracks = track_features(video.path)
    complete = ~np.isnan(tracks.X).any(axis=1)
    X = tracks.X[complete]
    labels = video.part_at(X[:, :2], 0)
    on_arm = labels >= 0
    model = KinematicChainEstimator(3, random_state=0).fit(X[on_arm])
    assert segmentation_error(labels[on_arm], model.labels_) <= 0.2
    assert chain_scores([video.chain], model.chains_, labels[on_arm], model.labels_)["exact"] == 1.0


def test_video_to_gappy_tracks_to_chain(video):
    # Every track on the arm, those lost and found included (NaN frames).
    tracks = track_features(video.path)
    points = tracks.X.reshape(len(tracks.X), -1, 2)
    starts = points[np.arange(len(points)), tracks.first_frame]
    labels = np.array([video.part_at(p, f)[0] for p, f in zip(starts, tracks.first_frame)])
    on_arm = labels >= 0
    gappy = np.isnan(tracks.X[on_arm]).any(axis=1)
    assert gappy.sum() > 0
    model = KinematicChainEstimator(3, random_state=0).fit(tracks.X[on_arm])
    kept = model.labels_ >= 0
    assert kept.sum() > (~gappy).sum()  # more tracks than the complete ones
    assert segmentation_error(labels[on_arm][kept], model.labels_[kept]) <= 0.2
    assert chain_scores([video.chain], model.chains_, labels[on_arm], model.labels_)["exact"] == 1.0


def test_bad_inputs(tmp_path):
    with pytest.raises(ValueError, match="No such video"):
        read_video(tmp_path / "none.avi")
    (tmp_path / "bad.avi").write_bytes(b"not a video")
    with pytest.raises(ValueError, match="no frame could be read"):
        read_video(tmp_path / "bad.avi")
    with pytest.raises(ValueError, match="same size"):
        track_features([np.zeros((10, 10), np.uint8), np.zeros((12, 10), np.uint8)])
    with pytest.raises(ValueError, match="8-bit"):
        track_features([np.zeros((10, 10))])


def test_command_line_track_and_run(video, tmp_path, capsys):
    pytest.importorskip("matplotlib")
    import json

    from skchain.__main__ import main
    from skchain.io import read_tracks

    assert main(["track", video.path, "--out", str(tmp_path / "tracks.csv"), "--quiet"]) == 0
    tracks = read_tracks(tmp_path / "tracks.csv")
    assert tracks.X.shape[1] == 2 * len(video.frames) and np.any(tracks.first_frame > 0)
    args = ["run", video.path, "-k", "3", "--out", str(tmp_path / "r.json"), "--plot", str(tmp_path / "r.png")]
    assert main(args) == 0
    out = capsys.readouterr().out
    assert "1 chain(s) over 3 parts" in out and out.count(" - ") == 2
    assert len(json.loads((tmp_path / "r.json").read_text())["chains"][0]["edges"]) == 2
    assert (tmp_path / "r.png").stat().st_size > 10_000
    assert main(["run", str(tmp_path / "none.avi")]) == 2
    assert "No such video" in capsys.readouterr().err
