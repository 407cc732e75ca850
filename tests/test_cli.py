import numpy as np

from skchain.__main__ import main
from skchain.datasets import make_rigid_motions


def test_builtin_scene(capsys):
    assert main([]) == 0
    out = capsys.readouterr().out
    assert "150 trajectories over 30 frames -> 3 motions" in out
    assert "misclassification against the ground truth: 0.00 %" in out


def test_own_file_and_output(tmp_path, capsys):
    X, _ = make_rigid_motions(n_motions=2, random_state=0)
    np.save(tmp_path / "tracks.npy", X)
    np.savetxt(tmp_path / "tracks.csv", X, delimiter=",")
    for name in ("tracks.npy", "tracks.csv"):
        assert main([str(tmp_path / name), "-k", "2", "-o", str(tmp_path / "labels.txt")]) == 0
        labels = np.loadtxt(tmp_path / "labels.txt")
        assert labels.shape == (100,) and set(labels) == {0, 1}


def test_errors_are_messages_not_tracebacks(tmp_path, capsys):
    X, _ = make_rigid_motions(n_motions=2, random_state=0)
    np.save(tmp_path / "tracks.npy", X)
    assert main([str(tmp_path / "tracks.npy")]) == 2
    assert "--n-clusters" in capsys.readouterr().err
    assert main([str(tmp_path / "tracks.xyz")]) == 2
    X[0, 0] = np.nan
    np.save(tmp_path / "tracks.npy", X)
    assert main([str(tmp_path / "tracks.npy"), "-k", "2"]) == 2
    assert "NaN" in capsys.readouterr().err
