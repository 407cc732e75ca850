import numpy as np
import pytest

from skchain.__main__ import main
from skchain.datasets import make_articulated, make_rigid_motions


def test_builtin_scene_prints_the_chain(capsys):
    assert main([]) == 0
    out = capsys.readouterr().out
    assert "200 trajectories over 60 frames, 10 parts" in out
    assert "1 chain(s) over 10 parts" in out
    assert out.count(" - ") == 9  # nine links
    # Parts are named after the true part they match: the body links to
    # the head, both upper arms and both thighs.
    body_links = [line for line in out.splitlines() if "(body)" in line and " - " in line]
    assert len(body_links) == 5
    for part in ("head", "ruarm", "luarm", "rthigh", "lthigh"):
        assert any(f"({part})" in line for line in body_links)
    assert "misclassification of the kept tracks against the ground truth: 0.00 %" in out


def test_own_file_segment_only_and_output(tmp_path, capsys):
    X, _ = make_rigid_motions(n_motions=2, random_state=0)
    np.save(tmp_path / "tracks.npy", X)
    np.savetxt(tmp_path / "tracks.csv", X, delimiter=",")
    for name in ("tracks.npy", "tracks.csv"):
        args = [str(tmp_path / name), "-k", "2", "--segment-only", "-o", str(tmp_path / "labels.txt")]
        assert main(args) == 0
        labels = np.loadtxt(tmp_path / "labels.txt")
        assert labels.shape == (100,) and set(labels) == {0, 1}


def test_own_file_chain(tmp_path, capsys):
    scene = make_articulated("arm", noise=0.5, random_state=0)
    np.save(tmp_path / "arm.npy", scene.X)
    assert main([str(tmp_path / "arm.npy"), "-k", "5"]) == 0
    out = capsys.readouterr().out
    assert "1 chain(s) over 5 parts" in out and out.count(" - ") == 4


def test_number_of_parts_chosen_when_not_given(tmp_path, capsys):
    scene = make_articulated("arm", noise=0.5, random_state=0)
    np.save(tmp_path / "arm.npy", scene.X)
    assert main([str(tmp_path / "arm.npy")]) == 0
    out = capsys.readouterr().out
    assert "5 parts (chosen)" in out and "1 chain(s) over 5 parts" in out
    X, _ = make_rigid_motions(n_motions=3, random_state=0)
    np.save(tmp_path / "rigid.npy", X)
    assert main([str(tmp_path / "rigid.npy"), "-k", "auto", "--segment-only"]) == 0
    assert "3 parts (chosen)" in capsys.readouterr().out


def test_errors_are_messages_not_tracebacks(tmp_path, capsys):
    X, _ = make_rigid_motions(n_motions=2, random_state=0)
    np.save(tmp_path / "tracks.npy", X)
    with pytest.raises(SystemExit):
        main([str(tmp_path / "tracks.npy"), "-k", "two"])
    assert "positive integer or 'auto'" in capsys.readouterr().err
    assert main([str(tmp_path / "missing.npy"), "-k", "2"]) == 2
    assert "No such file" in capsys.readouterr().err
    (tmp_path / "tracks.xyz").write_text("1 2")
    assert main([str(tmp_path / "tracks.xyz")]) == 2
    assert "Cannot read" in capsys.readouterr().err
    X[0, 0] = np.nan
    np.save(tmp_path / "tracks.npy", X)
    assert main([str(tmp_path / "tracks.npy"), "-k", "2"]) == 2
    assert "NaN" in capsys.readouterr().err
    np.save(tmp_path / "odd.npy", np.ones((10, 5)))
    assert main([str(tmp_path / "odd.npy"), "-k", "2"]) == 2
    assert "even number" in capsys.readouterr().err
