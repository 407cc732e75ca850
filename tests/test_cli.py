import numpy as np
import pytest

from skchain.__main__ import main
from skchain.datasets import make_articulated, make_rigid_motions


def test_builtin_scene_prints_the_chain(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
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
    assert main([str(tmp_path / "tracks.npy"), "-k", "2", "--segment-only"]) == 2
    assert "miss frames" in capsys.readouterr().err
    assert main([str(tmp_path / "tracks.npy"), "-k", "2", "--complete-only", "--segment-only"]) == 0
    assert "99 trajectories" in capsys.readouterr().out
    np.save(tmp_path / "odd.npy", np.ones((10, 5)))
    assert main([str(tmp_path / "odd.npy"), "-k", "2"]) == 2
    assert "even number" in capsys.readouterr().err


def test_demo_writes_a_picture(tmp_path, monkeypatch, capsys):
    pytest.importorskip("matplotlib")
    monkeypatch.chdir(tmp_path)
    assert main(["demo"]) == 0
    assert (tmp_path / "skchain_demo.png").stat().st_size > 10_000
    assert "picture written to skchain_demo.png" in capsys.readouterr().out


def test_fit_a_long_csv_and_write_every_output(tmp_path, capsys):
    import json

    import networkx as nx

    from skchain.io import write_tracks

    scene = make_articulated("arm", noise=0.5, random_state=0)
    write_tracks(tmp_path / "arm.csv", scene.X)
    args = [
        "fit", str(tmp_path / "arm.csv"), "--n-parts", "5", "--threshold", "auto",
        "--out", str(tmp_path / "result.json"), "--graphml", str(tmp_path / "chain.graphml"),
        "-o", str(tmp_path / "labels.txt"),
    ]
    assert main(args) == 0
    out = capsys.readouterr().out
    assert "1 chain(s) over 5 parts" in out
    result = json.loads((tmp_path / "result.json").read_text())
    assert len(result["labels"]) == 100 and len(result["chains"][0]["edges"]) == 4
    edge = result["chains"][0]["edges"][0]
    assert {"source", "target", "type", "angle", "hull_gap"} <= set(edge)
    assert np.shape(edge["position"]) == (60, 2)
    graph = nx.read_graphml(tmp_path / "chain.graphml")
    assert graph.number_of_nodes() == 5 and graph.number_of_edges() == 4
    assert np.loadtxt(tmp_path / "labels.txt").shape == (100,)


def test_fit_quiet_prints_nothing_and_plot_writes(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    scene = make_articulated("arm", noise=0.5, random_state=0)
    np.save(tmp_path / "arm.npy", scene.X)
    assert main(["fit", str(tmp_path / "arm.npy"), "-k", "5", "--quiet", "--plot", str(tmp_path / "a.png")]) == 0
    assert capsys.readouterr().out == ""
    assert (tmp_path / "a.png").stat().st_size > 10_000


def test_bad_arguments_exit_with_a_message(tmp_path, capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["fit", "x.npy", "--threshold", "-1"])
    assert exit_info.value.code == 2
    assert "positive number or 'auto'" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["fit"])
    assert "TRACKS" in capsys.readouterr().err


def test_fit_takes_tracks_with_missing_frames(tmp_path, capsys):
    scene = make_articulated("arm", noise=0.5, missing_fraction=0.3, random_state=0)
    np.save(tmp_path / "gappy.npy", scene.X)
    assert main([str(tmp_path / "gappy.npy"), "-k", "5"]) == 0
    assert "1 chain(s) over 5 parts" in capsys.readouterr().out
