"""The scene families of benchmarks/families.py: their scenes and their scoring."""

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
_families = pytest.importorskip("_families")

SYNTHETIC = [name for name, family in _families.FAMILIES.items() if family.takes_noise]


def test_families_are_the_ones_asked_for_and_random_is_held_out():
    assert set(SYNTHETIC) == {
        "human",
        "humanoid",
        "quadruped",
        "serial",
        "hand",
        "insect",
        "two-objects",
        "non-rigid",
        "random",
    }
    held_out = [name for name, family in _families.FAMILIES.items() if family.held_out]
    assert held_out == ["random"] and list(_families.FAMILIES)[-1] == "random"


@pytest.mark.parametrize("name", SYNTHETIC)
def test_every_family_draws_valid_varied_scenes(name):
    frames, cameras, backgrounds = set(), set(), 0
    for seed in range(1000, 1012):
        scene = _families.FAMILIES[name].scene(seed, noise=0.005)
        counts = np.bincount(scene.labels[scene.labels >= 0])
        assert scene.n_parts == len(scene.part_names) == counts.size
        nodes = sorted(n for chain in scene.chains for n in chain.nodes)
        assert nodes == list(range(scene.n_parts))
        assert 30 <= scene.X.shape[1] // 2 <= 400
        frames.add(scene.X.shape[1] // 2)
        cameras.add(scene.factors.get("camera", "affine"))
        backgrounds += "background" in scene.part_names
        if name != "human":
            parts = counts[:-1] if scene.part_names[-1] == "background" else counts
            assert parts.min() >= 8 and parts.max() <= 40
    if name == "human":  # the reference is the paper's scene, unvaried
        assert frames == {60} and cameras == {"affine"} and backgrounds == 0
    else:
        assert len(frames) >= 6 and cameras == {"affine", "perspective"} and backgrounds >= 1


def test_scenes_depend_on_the_seed_only():
    a = _families.FAMILIES["two-objects"].scene(1003, noise=0.01)
    b = _families.FAMILIES["two-objects"].scene(1003, noise=0.01)
    np.testing.assert_array_equal(a.X, b.X)
    assert 2 <= len(a.chains) - ("background" in a.part_names) <= 3
    presets = a.factors["preset"]
    assert len(set(presets)) == len(presets)
    lost = _families.FAMILIES["non-rigid"].scene(1001, missing_fraction=0.3, missing_pattern="klt")
    assert np.isnan(lost.X).mean() == pytest.approx(0.3, abs=0.02)
    assert lost.factors["non_rigid"]


def test_evaluate_scores_a_fit_and_the_chain_stage_alone():
    scene = _families.FAMILIES["human"].scene(1000, noise=0.0025)
    cache = {}
    record = _families.evaluate(
        scene, _families.estimator_factory("default"), auto=False, given_cache=cache, say=lambda text: None
    )
    assert record["error"] < 0.05 and record["exact"] and record["given_exact"]
    assert 0 <= record["link_types"] <= 1 and record["seconds"] > 0
    assert len(cache) == 1
    row = _families.summarize([record, {**record, "error": 0.5, "exact": False}])
    assert row["scenes"] == 2 and row["exact"] == 1 and row["given_exact"] == 2
    assert row["error_mean"] == pytest.approx((record["error"] + 0.5) / 2)


def test_evaluate_counts_value_errors_and_reports_other_exceptions():
    scene = _families.FAMILIES["serial"].scene(1000)

    class Broken:
        def __init__(self, error):
            self.error = error

        def get_params(self):
            return {"segmenter": None}

        def fit(self, X):
            raise self.error

    said = []
    record = _families.evaluate(
        scene, lambda n, rs: Broken(ValueError("too few")), given=False, say=said.append
    )
    assert record["value_errors"] == ["fit: too few"] and "error" not in record and not said
    record = _families.evaluate(scene, lambda n, rs: Broken(KeyError("oops")), given=False, say=said.append)
    assert len(record["bugs"]) == 1 and "KeyError" in said[0]
    assert _families.summarize([record])["bugs"] == 1


def test_estimators_by_name_or_dotted_path():
    lsa = _families.estimator_factory("lsa")(7, 0)
    assert type(lsa.segmenter).__name__ == "LocalSubspaceClustering" and lsa.segmenter.n_clusters == 7
    moves = _families.estimator_factory("part-moves")(6, 0)
    assert moves.segmenter.part_moves and moves.segmenter.n_clusters == 6
    wrapped = _families.estimator_factory("skchain.LocalSubspaceClustering")(5, 0)
    assert type(wrapped).__name__ == "KinematicChainEstimator" and wrapped.segmenter.n_clusters == 5
    direct = _families.estimator_factory("skchain:KinematicChainEstimator")(4, 0)
    assert direct.n_clusters == 4 and direct.segmenter is None
    for spec in ("nonsense", "skchain.NoSuchThing"):
        with pytest.raises(ValueError, match="--estimator"):
            _families.estimator_factory(spec)


class _Answer:
    """An 'estimator' whose fit returns the labels and chains it was given."""

    def __init__(self, labels, chains):
        self.labels, self.chains = labels, chains

    def get_params(self):
        return {"segmenter": None}

    def fit(self, X):
        self.labels_, self.chains_ = self.labels, self.chains
        return self


def test_the_background_is_right_as_a_part_or_as_outliers():
    serial = _families.FAMILIES["serial"].scene
    scene = next(s for s in map(serial, range(1000, 1020)) if "background" in s.part_names)
    background = scene.part_names.index("background")
    as_part = _families.evaluate(scene, lambda n, rs: _Answer(scene.labels, scene.chains), given=False)
    rejected = np.where(scene.labels == background, -1, scene.labels)
    as_outliers = _families.evaluate(scene, lambda n, rs: _Answer(rejected, scene.chains[:-1]), given=False)
    for record in (as_part, as_outliers):
        assert record["error"] == 0 and record["exact"] and record["rejected"] == 0
    # Linking the background to an object is wrong, and so is losing an object's tracks.
    linked = [scene.chains[0].copy()]
    linked[0].add_edge(0, background, type="joint")
    wrong = _families.evaluate(scene, lambda n, rs: _Answer(scene.labels, linked), given=False)
    assert not wrong["exact"]
    lost = np.where(scene.labels == 0, -1, scene.labels)
    partial = _families.evaluate(scene, lambda n, rs: _Answer(lost, scene.chains), given=False)
    assert partial["error"] > 0 and partial["rejected"] > 0
