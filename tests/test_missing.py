"""Trajectories with unobserved frames: masks, completion, the chain estimator."""

import warnings

import numpy as np
import pytest
from sklearn.base import clone

from skchain import KinematicChainEstimator, LocalSubspaceClustering, SubspaceRANSAC
from skchain.cluster import ArticulatedMotionClustering
from skchain.datasets import make_articulated, make_rigid_motions
from skchain.metrics import chain_scores, segmentation_error
from skchain.missing import (
    ARTICULATED_SHARE,
    SEGMENTED_SHARE,
    complete_by_parts,
    complete_locally,
    fit_observed_subspace,
    observed_frames,
    read_gaps,
)
from skchain.missing import _local as local_module


def _fill_error(scene, filled, truth):
    missing = ~np.repeat(scene.observed, 2, axis=1)
    return np.sqrt(np.mean((filled[missing] - truth[missing]) ** 2))


@pytest.mark.parametrize("pattern", ["tracks", "occlusion", "random"])
@pytest.mark.parametrize("fraction", [0.1, 0.3, 0.5])
def test_missing_patterns_hide_the_asked_fraction(pattern, fraction):
    scene = make_articulated("human", missing_fraction=fraction, missing_pattern=pattern, random_state=0)
    hidden = 1 - scene.observed.mean()
    assert abs(hidden - fraction) < 0.02
    assert np.array_equal(np.isnan(scene.X), ~np.repeat(scene.observed, 2, axis=1))
    # The entries that stay are those of the complete scene.
    complete = make_articulated("human", random_state=0).X
    assert np.array_equal(scene.X[~np.isnan(scene.X)], complete[~np.isnan(scene.X)])


def test_tracks_pattern_loses_stretches_and_keeps_a_quarter():
    scene = make_articulated("human", missing_fraction=0.5, random_state=3)
    assert scene.observed.sum(axis=1).min() >= 0.25 * 60
    # Stretches, not scattered frames: at most two gaps (and the ends) per track.
    changes = np.count_nonzero(np.diff(scene.observed.astype(int), axis=1), axis=1)
    assert changes.max() <= 4


def test_observed_frames_refuses_half_frames_and_infinity():
    X = np.zeros((2, 6))
    X[1, 2] = np.nan
    with pytest.raises(ValueError, match="x but not a y.*trajectory 1, frame 1"):
        observed_frames(X)
    X[1, 2] = np.inf
    with pytest.raises(ValueError, match="infinity"):
        observed_frames(X)


def test_complete_locally_is_exact_on_a_noise_free_rigid_scene():
    scene = make_articulated("arm", missing_fraction=0.3, random_state=0)
    truth = make_articulated("arm", random_state=0).X
    filled = complete_locally(scene.X, scene.observed)
    assert np.array_equal(filled[~np.isnan(scene.X)], scene.X[~np.isnan(scene.X)])
    # Neighborhoods across links mix two parts: small, not zero, errors.
    assert _fill_error(scene, filled, truth) < 0.02 * scene.extent


@pytest.mark.parametrize("block_entries", [1, 7_000, 100_000])
def test_complete_locally_fills_the_same_in_any_blocks(monkeypatch, block_entries):
    # Each round refits every track's neighborhood from the previous round's
    # fill: blocks of rows (down to one row each) must not change a digit.
    scene = make_articulated("human", noise=1.0, missing_fraction=0.3, missing_pattern="klt", random_state=0)
    whole = complete_locally(scene.X, scene.observed)
    monkeypatch.setattr(local_module, "_FILL_BLOCK_ENTRIES", block_entries)
    assert np.array_equal(complete_locally(scene.X, scene.observed), whole)


@pytest.mark.parametrize("bad", [dict(n_neighbors=0), dict(n_neighbors=2.5), dict(n_iter=-1)])
def test_complete_locally_names_a_bad_setting(bad):
    scene = make_articulated("arm", missing_fraction=0.3, random_state=0)
    name = next(iter(bad))
    with pytest.raises(ValueError, match=f"{name} must be an int"):
        complete_locally(scene.X, scene.observed, **bad)
    if name == "n_neighbors":
        with pytest.raises(ValueError, match="n_neighbors must be an int"):
            read_gaps(scene.X, **bad)


def test_part_subspaces_fill_noise_free_parts_exactly():
    scene = make_articulated("human", missing_fraction=0.3, random_state=0)
    truth = make_articulated("human", random_state=0).X
    start = complete_locally(scene.X, scene.observed)
    filled = complete_by_parts(scene.X, scene.observed, scene.labels, start, {k: 4 for k in range(10)})
    assert _fill_error(scene, filled, truth) < 1e-6 * scene.extent
    assert _fill_error(scene, start, truth) > 0.1  # the first fill was not


def test_fit_observed_subspace_shrinks_undetermined_coefficients():
    rng = np.random.default_rng(0)
    basis = np.linalg.qr(rng.normal(size=(40, 3)))[0]
    rows = rng.normal(size=(30, 3)) @ basis.T
    weights = np.ones_like(rows)
    weights[0, 3:] = 0  # a row seen in 3 coordinates, fewer than the 3 dims + noise
    start = np.where(weights > 0, rows, 0.0)
    found, completed = fit_observed_subspace(rows, weights, start, 3)
    assert np.all(np.isfinite(completed))
    assert np.abs(completed[0]).max() < 10 * np.abs(rows).max()
    # The other rows are fitted exactly, and the basis is the true subspace.
    assert np.allclose(found @ (found.T @ basis), basis, atol=1e-6)


def test_the_chain_segments_every_track_that_can_tell_its_part():
    scene = make_articulated("arm", noise=0.5, random_state=0)
    X = scene.X.copy()
    X[:6, 2 * 5 :] = np.nan  # seen in the first 5 frames: segmented, gaps filled
    X[6:9, 2 * 2 :] = np.nan  # seen in 2 frames: 4 numbers fit any 4-dimensional subspace
    kept = read_gaps(X, share=ARTICULATED_SHARE).kept
    assert kept[:6].all() and not kept[6:9].any()
    with pytest.warns(UserWarning, match="are observed in too few frames"):
        model = KinematicChainEstimator(n_clusters=5, random_state=0).fit(X)
    assert np.all(model.labels_[6:9] == -1)
    # The 5-frame tracks join their own part (matched as the others are).
    mapping = {}
    for label in np.unique(model.labels_[9:][model.labels_[9:] >= 0]):
        mapping[label] = np.bincount(scene.labels[9:][model.labels_[9:] == label]).argmax()
    found = [mapping.get(label, -2) for label in model.labels_[:6]]
    assert np.count_nonzero(np.asarray(found) == scene.labels[:6]) >= 5
    assert np.count_nonzero(model.labels_ >= 0) >= 95


@pytest.mark.parametrize(
    "segmenter, share",
    [(ArticulatedMotionClustering, ARTICULATED_SHARE), (LocalSubspaceClustering, SEGMENTED_SHARE)],
)
def test_segmenters_label_short_tracks_from_their_observed_frames(segmenter, share):
    scene = make_articulated("arm", noise=0.5, random_state=0)
    X = scene.X.copy()
    X[:10, 2 * 6 :] = np.nan  # tracks of part 0 seen over 6 of 30 frames
    # LocalSubspaceClustering labels them afterwards, the articulated segmenter segments them.
    assert read_gaps(X, share=share).kept[:10].all() == (share == ARTICULATED_SHARE)
    labels = segmenter(n_clusters=5, random_state=0).fit(X).labels_
    # They join the segment that holds the rest of their part.
    rest = labels[10:][scene.labels[10:] == 0]
    assert np.count_nonzero(labels[:10] == np.bincount(rest[rest >= 0]).argmax()) >= 9


def test_short_tracks_join_the_part_their_observed_frames_fit():
    # Parts labeled 3, 7 and 9 (not 0..2), centered on an image origin: the
    # short tracks take the label of their part, in image coordinates.
    from skchain.chain._gaps import label_short_tracks_by_parts
    from skchain.chain._parts import fit_parts

    rng = np.random.default_rng(0)
    n_frames, origin = 12, np.array([3.0, -2.0])
    bases = [np.linalg.qr(rng.normal(size=(2 * n_frames, 3)))[0] for _ in range(3)]
    truth = np.repeat([3, 7, 9], 21)
    centered = np.vstack([rng.normal(size=(21, 3)) @ b.T * 10 for b in bases])
    X = centered + 0.01 * rng.normal(size=centered.shape) + np.tile(origin, n_frames)
    short = np.array([20, 41, 62])  # one track of each part, seen in 3 frames
    X[short, 6:] = np.nan
    gaps = read_gaps(X, dim=3, share=0.5)
    assert not gaps.kept[short].any() and gaps.kept.sum() == 60
    labels = np.where(gaps.kept, truth, -1)
    parts = fit_parts(gaps.filled - np.tile(origin, n_frames), labels, {3: 3, 7: 3, 9: 3}, gaps)
    found = label_short_tracks_by_parts(gaps, labels, parts, origin)
    assert found[short].tolist() == [3, 7, 9]
    assert np.array_equal(found[gaps.kept], truth[gaps.kept])


@pytest.mark.parametrize("n_small", [2, 4])
def test_a_rejected_track_rejoins_its_part_past_a_part_of_too_few_tracks(n_small):
    # After the second rejection a part can keep no more tracks than its
    # dimension (4). With fewer, readmission raised "dim=4 is out of
    # range" (human, 1 px, half of the entries lost at random); with as
    # many, the part fits its tracks exactly, its limit is zero, and a
    # rejected track nearest to it stayed out although it fits its own part.
    from skchain.chain._gaps import readmit

    rng = np.random.default_rng(0)
    n_frames = 15
    basis = np.linalg.qr(rng.normal(size=(2 * n_frames, 4)))[0]
    exact = rng.normal(size=(31 + n_small, 4)) @ basis.T * 10
    X = exact + np.r_[0.05 * rng.normal(size=(31, 2 * n_frames)), np.zeros((n_small, 2 * n_frames))]
    X[:31][np.repeat(rng.random((31, n_frames)) < 0.2, 2, axis=1)] = np.nan
    gaps = read_gaps(X, dim=4, share=0.5)
    labels = np.repeat([0, 1], [31, n_small])
    labels[0] = -1  # rejected, and nearest to part 1's exact subspace
    found = readmit(X, gaps, labels, gaps.filled, {0: 4, 1: 4})
    assert found[0] == 0
    assert np.array_equal(found[1:], labels[1:])


def test_the_chain_tells_its_segmenter_which_entries_it_filled(monkeypatch):
    # Both segmentations (of the neighbors' fill and of the parts' refill)
    # judge the ensemble on the entries seen; complete tracks take plain fit.
    calls = []
    original = ArticulatedMotionClustering._fit_filled

    def recording(self, X, observed):
        calls.append((X.copy(), observed.copy()))
        return original(self, X, observed)

    monkeypatch.setattr(ArticulatedMotionClustering, "_fit_filled", recording)
    scene = make_articulated("arm", noise=1.0, missing_fraction=0.3, random_state=0)
    KinematicChainEstimator(n_clusters=5, random_state=0).fit(scene.X)
    assert len(calls) == 2
    seen = ~np.isnan(scene.X)  # every track is long enough to be segmented
    for rows, observed in calls:
        assert np.array_equal(observed > 0, seen)
        assert np.allclose(rows[seen], scene.X[seen])
    complete = make_articulated("arm", noise=1.0, random_state=0).X
    KinematicChainEstimator(n_clusters=5, random_state=0).fit(complete)
    assert len(calls) == 2


def test_nothing_long_enough_is_a_clear_error():
    X = np.full((5, 40), np.nan)
    X[:, :4] = np.arange(20.0).reshape(5, 4)
    with pytest.raises(ValueError, match="observed \\(not NaN\\) in more than 2 frames"):
        read_gaps(X)


@pytest.mark.parametrize(
    "make",
    [
        lambda: KinematicChainEstimator(n_clusters=5, random_state=0),
        lambda: ArticulatedMotionClustering(5, random_state=0),
        lambda: LocalSubspaceClustering(5, random_state=0),
    ],
    ids=["chain", "articulated", "lsa"],
)
def test_all_nan_row_is_an_outlier(make):
    scene = make_articulated("arm", noise=0.5, random_state=0)
    X = scene.X.copy()
    X[5] = np.nan
    with pytest.warns(UserWarning, match="too few frames to tell"):
        model = make().fit(X)
    assert model.labels_[5] == -1
    assert np.all(model.labels_[np.arange(len(X)) != 5] >= 0) or isinstance(model, KinematicChainEstimator)


def test_ransac_marks_an_unobserved_track_as_an_outlier():
    scene = make_articulated("arm", noise=0.5, random_state=0)
    X = scene.X.copy()
    X[5] = np.nan
    with pytest.warns(UserWarning, match="too few frames to tell"):
        model = SubspaceRANSAC(random_state=0).fit(X, scene.labels)
    assert model.labels_[5] == -1
    assert model.inlier_mask_.sum() >= len(X) - 5


def _lose_stretches(X, fraction, rng):
    """Each track unobserved over one random stretch of ``fraction`` of the frames."""
    X = X.copy()
    n_frames = X.shape[1] // 2
    length = int(fraction * n_frames)
    for row, start in enumerate(rng.integers(0, n_frames - length + 1, size=len(X))):
        X[row, 2 * start : 2 * (start + length)] = np.nan
    return X


def _check_gappy_segmentation(model, X_gappy, X_complete, labels, margin):
    on_gaps = clone(model).fit(X_gappy)
    on_complete = clone(model).fit(X_complete)
    error = segmentation_error(labels, on_gaps.labels_)
    assert error <= segmentation_error(labels, on_complete.labels_) + margin
    # Predicting the training tracks on their observed frames mostly agrees.
    kept = on_gaps.labels_ >= 0
    assert np.mean(on_gaps.predict(X_gappy)[kept] == on_gaps.labels_[kept]) > 0.9
    assert np.isfinite(on_gaps.score(X_gappy))


def test_articulated_segmenter_takes_gappy_tracks():
    # The person at 1 px, 30% of the entries lost in stretches: segmented on
    # the neighbors' fill, against the same scene complete.
    gappy = make_articulated("human", noise=1.0, missing_fraction=0.3, random_state=0)
    complete = make_articulated("human", noise=1.0, random_state=0)
    model = ArticulatedMotionClustering(10, random_state=0)
    _check_gappy_segmentation(model, gappy.X, complete.X, gappy.labels, 0.05)


def test_local_subspace_clustering_takes_gappy_tracks():
    X, labels = make_rigid_motions(n_motions=3, n_points=60, n_frames=30, noise=0.5, random_state=0)
    gappy = _lose_stretches(X, 0.3, np.random.default_rng(0))
    model = LocalSubspaceClustering(3, random_state=0)
    _check_gappy_segmentation(model, gappy, X, labels, 0.02)
    transformed = clone(model).fit(gappy).transform(gappy)
    assert np.isnan(transformed[:, :-1]).sum() == np.isnan(gappy).sum()


def test_ransac_on_gappy_tracks_keeps_the_inliers_and_finds_outliers():
    # 10% random-walk outliers, each given to a random part (as a segmenter
    # would), 30% of the entries lost: against the same scene complete.
    kwargs = dict(noise=1.0, outlier_fraction=0.1, random_state=0)
    gappy = make_articulated("human", missing_fraction=0.3, **kwargs)
    complete = make_articulated("human", **kwargs)
    outliers = gappy.labels < 0
    given = np.where(outliers, np.random.default_rng(0).integers(0, 10, len(outliers)), gappy.labels)
    on_gaps = SubspaceRANSAC(random_state=0).fit(gappy.X, given)
    on_complete = SubspaceRANSAC(random_state=0).fit(complete.X, given)
    recall = np.mean(on_gaps.labels_[outliers] == -1)
    assert recall >= np.mean(on_complete.labels_[outliers] == -1) - 0.1
    assert np.mean(on_gaps.labels_[~outliers] >= 0) > 0.9
    # transform measures gappy tracks on their observed frames.
    column = on_gaps.transform(gappy.X)[:, -1]
    assert np.mean(column[~outliers] >= 0) > 0.85


def test_chain_with_30_percent_of_tracks_lost():
    # 1 px of noise, 30% of the entries lost in stretches (seed 0; over 20
    # seeds the benchmark measures 20 exact chains).
    scene = make_articulated("human", noise=1.0, missing_fraction=0.3, random_state=0)
    model = KinematicChainEstimator(n_clusters=10, random_state=0).fit(scene.X)
    scores = chain_scores(scene.chains, model.chains_, scene.labels, model.labels_)
    assert scores["exact"] == 1.0
    assert segmentation_error(scene.labels, model.labels_) < 0.03
    assert np.all((model.observed_shares_ > 0.6) & (model.observed_shares_ < 0.8))
    # Every link position is known in every frame, within a few pixels.
    for a, b, link in model.chains_[0].edges(data="position"):
        assert np.all(np.isfinite(link)) and link.shape == (60, 2)


def test_the_fill_whose_parts_meet_most_closely_is_kept():
    # 6.4 px, 30% lost (seed 8): the fill from 16 neighbors alone puts
    # body tracks into the limbs and the chain is wrong; 24 neighbors
    # segment it right, and their parts meet more closely along the tree.
    from skchain.chain._trees import tree_tightness

    scene = make_articulated("human", noise=6.4, missing_fraction=0.3, random_state=8)
    fits = {k: KinematicChainEstimator(10, fill_neighbors=k, random_state=0).fit(scene.X) for k in (16, 24)}
    exact = {
        k: chain_scores(scene.chains, m.chains_, scene.labels, m.labels_)["exact"] for k, m in fits.items()
    }
    assert exact == {16: 0.0, 24: 1.0}
    assert tree_tightness(fits[24].graph_) < tree_tightness(fits[16].graph_)
    both = KinematicChainEstimator(10, fill_neighbors=(16, 24), random_state=0)
    both.fit(make_articulated("human", noise=6.4, missing_fraction=0.3, random_state=3).X)
    assert both.fit(scene.X).fill_neighbors_ == 24  # a refit forgets the first fit's choice
    # The kept fit is that fill's fit, attribute for attribute.
    assert np.array_equal(both.labels_, fits[24].labels_)
    assert np.array_equal(both.hull_gaps_, fits[24].hull_gaps_)
    assert both.segmenter_ is not fits[24].segmenter_
    assert both.score(scene.X) == pytest.approx(fits[24].score(scene.X))


def test_fill_neighbors_only_matter_with_gaps():
    scene = make_articulated("arm", noise=0.5, random_state=0)
    models = [
        KinematicChainEstimator(5, fill_neighbors=k, random_state=0).fit(scene.X) for k in ((16, 12, 24), 8)
    ]
    assert all(m.fill_neighbors_ is None for m in models)
    assert np.array_equal(models[0].labels_, models[1].labels_)


@pytest.mark.parametrize("fill_neighbors", [(), (16, 0), (16, 2.5)])
def test_bad_fill_neighbors_is_a_clear_error(fill_neighbors):
    scene = make_articulated("arm", missing_fraction=0.3, random_state=0)
    with pytest.raises(ValueError, match="fill_neighbors must be a positive int"):
        KinematicChainEstimator(5, fill_neighbors=fill_neighbors).fit(scene.X)


def test_only_the_kept_fit_warns():
    # Every candidate fit warns of the duplicated tracks; the user hears
    # only the kept fit's warnings, as many as that fit alone gives.
    scene = make_articulated("arm", noise=0.5, missing_fraction=0.2, random_state=0)
    X = np.vstack([scene.X, scene.X[:3]])

    def duplicate_warnings(fill_neighbors):
        with pytest.warns(UserWarning, match="duplicate trajectories") as caught:
            model = KinematicChainEstimator(5, fill_neighbors=fill_neighbors, random_state=0).fit(X)
        return model, sum("duplicate trajectories" in str(w.message) for w in caught)

    model, count = duplicate_warnings((16, 12))
    assert count == duplicate_warnings(model.fill_neighbors_)[1] >= 1


def test_tree_tightness_is_the_capped_mean_along_the_spanning_tree():
    import networkx as nx

    from skchain.chain._trees import HULL_GAP_CUTOFF, tree_tightness

    graph = nx.Graph()
    graph.add_edge(0, 1, hull_gap=4.0)
    graph.add_edge(1, 2, hull_gap=8.0)
    graph.add_edge(0, 2, hull_gap=20.0)  # not in the tree
    graph.add_edge(2, 3, hull_gap=float("inf"))  # a cut link costs the cut-off
    assert tree_tightness(graph) == pytest.approx((4.0 + 8.0 + HULL_GAP_CUTOFF) / 3)
    assert tree_tightness(nx.empty_graph(1)) == 0.0


def test_hull_gap_ignores_frames_where_a_part_is_not_located():
    # The head keeps 2 of its 20 tracks (fewer than its dimension 4) in
    # frames 20-29: whatever its fill says there, those frames carry no
    # weight. A shift of all its rows there moves only its mean, so the gap
    # is unchanged under the mask and huge without it.
    from skchain.chain import center_image
    from skchain.chain._hull_gap import hull_gap_matrix

    scene = make_articulated("human", noise=1.0, random_state=0)
    X, _ = center_image(scene.X)
    labels, dims = scene.labels, np.array([4, 4])
    members = [labels == 0, labels == 1]
    observed = np.ones((len(X), 60), dtype=bool)
    head = np.flatnonzero(labels == 1)
    observed[np.ix_(head[2:], np.arange(20, 30))] = False
    shifted = X.copy()
    shifted[head, 40:60] += 50.0
    masked = hull_gap_matrix(X, members, dims, observed)[0, 1]
    assert masked < 30.0  # linked at the neck
    assert hull_gap_matrix(shifted, members, dims, observed)[0, 1] == pytest.approx(masked)
    assert hull_gap_matrix(shifted, members, dims)[0, 1] > 1000.0


def test_occluded_person_stays_one_chain():
    # 1 px, 10% of the entries hidden by a sweeping occluder (seed 1): counted
    # in the hull gaps, the frames where a part is hidden split the person
    # into two chains although only 0.5% of the tracks are misclassified.
    scene = make_articulated(
        "human", noise=1.0, missing_fraction=0.1, missing_pattern="occlusion", random_state=1
    )
    model = KinematicChainEstimator(n_clusters=10, random_state=0).fit(scene.X)
    assert len(model.chains_) == 1
    assert chain_scores(scene.chains, model.chains_, scene.labels, model.labels_)["exact"] == 1.0


def test_predict_measures_gappy_tracks_on_their_observed_frames():
    scene = make_articulated("arm", noise=0.5, missing_fraction=0.3, random_state=1)
    model = KinematicChainEstimator(n_clusters=5, random_state=0).fit(scene.X)
    assert np.mean(model.predict(scene.X) == model.labels_) > 0.98
    complete = make_articulated("arm", noise=0.5, random_state=1).X
    assert np.mean(model.predict(complete) == model.labels_) > 0.98
    assert np.isfinite(model.score(scene.X))


def test_gaps_leave_complete_data_alone():
    scene = make_articulated("arm", noise=0.5, random_state=0)
    gaps = read_gaps(scene.X)
    assert gaps.complete and gaps.filled is scene.X and gaps.kept.all()


def test_a_half_observed_frame_in_predict_names_its_row():
    scene = make_articulated("arm", noise=0.5, random_state=0)
    model = ArticulatedMotionClustering(5, random_state=0).fit(scene.X)
    X = scene.X.copy()
    X[2, 4] = np.nan
    with pytest.raises(ValueError, match="trajectory 2, frame 2"):
        model.predict(X)


def test_two_gappy_tracks_fill_from_each_other():
    # One neighbor each: no local direction to fit, the fill is the other track.
    X = np.tile(np.arange(20.0), (2, 1))
    X[1] += 5.0
    X[0, 4:6] = np.nan
    filled = complete_locally(X, observed_frames(X))
    np.testing.assert_allclose(filled[0, 4:6], X[1, 4:6])
    np.testing.assert_array_equal(filled[1], X[1])


def test_exact_data_with_gaps_fits():
    # Noise-free tracks leave the part fit no noise to weight its prior by:
    # every solve is ridged, so zero noise is a limit, not a singular case.
    scene = make_articulated(
        "human", noise=0.0, missing_fraction=0.3, missing_pattern="occlusion", random_state=1
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        model = KinematicChainEstimator(n_clusters=10, random_state=0, fill_neighbors=16).fit(scene.X)
    assert model.segments_.size >= 8


def test_coinciding_tracks_fill_with_their_mean():
    # Every track the same still point: the neighbors' local model has no
    # spread at all, and the fill must be that point, not NaN (an SVD that
    # did not converge, in every estimator, before the shrinkage was capped).
    X = np.zeros((12, 20))
    X[np.repeat(np.random.default_rng(0).uniform(size=(12, 10)) < 0.3, 2, axis=1)] = np.nan
    filled = complete_locally(X, observed_frames(X))
    np.testing.assert_array_equal(filled, np.zeros_like(X))


def test_neighbors_are_found_blockwise_as_from_the_whole_matrix(monkeypatch):
    from skchain.missing import _local

    rng = np.random.default_rng(0)
    points = rng.normal(size=(300, 12, 2))
    observed = rng.uniform(size=(300, 12)) > 0.3
    distances = _local.overlap_distances(points, observed)
    monkeypatch.setattr(_local, "_BLOCK", 64)  # several blocks and a short last one
    found = _local.overlap_neighbors(points, observed, 16)[0]
    nearest = np.sort(np.partition(distances, 15, axis=1)[:, :16], axis=1)
    np.testing.assert_allclose(np.sort(np.take_along_axis(distances, found, axis=1), axis=1), nearest)


@pytest.mark.parametrize("queries_among_candidates", [True, False])
def test_neighbors_of_some_queries_among_some_candidates(queries_among_candidates, monkeypatch):
    from skchain.missing import _local

    monkeypatch.setattr(_local, "_BLOCK", 7)  # queries over several blocks
    rng = np.random.default_rng(1)
    points = rng.normal(size=(200, 10, 2))
    observed = rng.uniform(size=(200, 10)) > 0.3
    candidates = np.arange(0, 200, 2)
    queries = np.arange(0, 60, 3) if queries_among_candidates else np.arange(1, 60, 2)
    distances = _local.overlap_distances(points, observed)[np.ix_(queries, candidates)]
    found, nearest = _local.overlap_neighbors(points, observed, 8, queries=queries, candidates=candidates)
    assert np.isin(found, candidates).all() and not (found == queries[:, None]).any()
    expected = np.sort(np.partition(distances, 7, axis=1)[:, :8], axis=1)
    np.testing.assert_allclose(np.sort(nearest, axis=1), expected)


def test_local_models_are_the_neighborhoods_principal_directions():
    # The Gram-matrix shortcut must give what an SVD of the centered
    # neighbors gives: the leading energies, the energy left, the span.
    from skchain.missing._local import _local_models

    rng = np.random.default_rng(0)
    local = rng.normal(size=(50, 16, 4)) @ rng.normal(size=(50, 4, 60))
    local += 1e-3 * rng.normal(size=local.shape)
    mean, energies, directions = _local_models(local, 3)
    centered = local - local.mean(axis=1, keepdims=True)
    _, singular, vt = np.linalg.svd(centered, full_matrices=False)
    np.testing.assert_allclose(mean, local.mean(axis=1))
    np.testing.assert_allclose(energies[:, :3], singular[:, :3] ** 2, rtol=1e-10)
    np.testing.assert_allclose(energies[:, 3], np.sum(singular[:, 3:] ** 2, axis=1), rtol=1e-6)
    projector = directions.transpose(0, 2, 1) @ directions
    np.testing.assert_allclose(projector, vt[:, :3].transpose(0, 2, 1) @ vt[:, :3], atol=1e-8)


def test_weighted_grams_are_the_per_row_gram_matrices():
    from skchain.missing._batched import weighted_grams

    rng = np.random.default_rng(0)
    weights = (rng.uniform(size=(30, 40)) > 0.3).astype(float)
    vectors = rng.normal(size=(40, 5))
    expected = np.einsum("nf,fd,fe->den", weights, vectors, vectors)
    np.testing.assert_allclose(weighted_grams(weights, vectors), expected, atol=1e-12)


def test_ridged_solve_matches_numpy_on_a_stack_of_small_systems():
    from skchain.missing._batched import RIDGE, ridged_solve

    rng = np.random.default_rng(0)
    factors = rng.normal(size=(500, 9, 6))
    grams = factors.transpose(0, 2, 1) @ factors  # (n, 6, 6), some nearly singular
    grams[:5] = np.outer(factors[0, 0], factors[0, 0])  # rank one: only the ridge makes them solvable
    targets = rng.normal(size=(500, 6))
    ridge = RIDGE * np.trace(grams, axis1=1, axis2=2)[:, None, None] + np.finfo(float).tiny
    ridged = grams + ridge * np.eye(6)
    solutions, inverses = ridged_solve(grams.transpose(1, 2, 0), targets)
    expected = np.linalg.solve(ridged[5:], targets[5:, :, None])[..., 0]
    inverses = inverses.transpose(2, 0, 1)
    np.testing.assert_allclose(inverses[5:], np.linalg.inv(ridged[5:]), rtol=1e-8, atol=1e-12)
    np.testing.assert_allclose(solutions[5:], expected, rtol=1e-8)
    # The ridged rank-one systems are solved, not left as inf or NaN.
    assert np.isfinite(solutions).all()
    back = np.einsum("nij,nj->ni", ridged[:5], solutions[:5])
    np.testing.assert_allclose(back, targets[:5], rtol=1e-4, atol=1e-4)


def _born_late(X, seen, rows):
    """``X`` with ``rows`` seen only in their last ``seen`` frames (born late, as real tracks are)."""
    X = X.copy()
    X[rows, : X.shape[1] - 2 * seen] = np.nan
    return X


def test_short_tracks_that_fit_a_segment_are_labeled():
    # Three rigid motions at 0.5 px; a third of the tracks seen in only their
    # last 3 or 5 of 30 frames (6 or 10 observed coordinates against a
    # 4-dimensional subspace: 2 or 6 degrees of freedom left).
    X, labels = make_rigid_motions(n_motions=3, n_points=60, n_frames=30, noise=0.5, random_state=0)
    rows = np.arange(0, len(X), 3)
    gappy = _born_late(X, 5, rows[::2])
    gappy = _born_late(gappy, 3, rows[1::2])
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # none is left -1, so nothing to warn of
        model = LocalSubspaceClustering(3, random_state=0).fit(gappy)
    assert np.all(model.labels_ >= 0)
    assert segmentation_error(labels, model.labels_) < 0.02
    complete = LocalSubspaceClustering(3, random_state=0).fit(X)
    assert segmentation_error(complete.labels_, model.labels_) < 0.02


def test_tracks_too_short_to_tell_or_fitting_nothing_are_minus_one():
    X, labels = make_rigid_motions(n_motions=2, n_points=60, n_frames=20, noise=0.5, random_state=1)
    gappy = _born_late(X, 2, [0, 1])  # 4 coordinates: fits any 4-dim subspace
    walk = np.cumsum(np.random.default_rng(0).normal(scale=20.0, size=(2, X.shape[1])), axis=1)
    gappy[2:4] = walk + X[2:4].mean()
    gappy = _born_late(gappy, 6, [2, 3])  # a random walk seen in 6 frames
    with pytest.warns(UserWarning) as caught:
        model = LocalSubspaceClustering(2, random_state=0).fit(gappy)
    message = " ".join(str(w.message) for w in caught)
    assert "4 of 120 trajectories are labeled -1" in message
    assert "2 are observed in too few frames to tell" in message
    assert "2 fit no segment's subspace" in message
    assert np.all(model.labels_[:4] == -1)
    assert segmentation_error(labels[4:], model.labels_[4:]) < 0.02


def test_ransac_keeps_short_inliers_and_rejects_short_outliers():
    scene = make_articulated("arm", noise=0.5, random_state=0)
    X = scene.X.copy()
    # Tracks 0-9 seen only in their last 6 of 60 frames, their labels kept;
    # tracks 10-11 replaced by random walks, also seen in 6 frames.
    walk = np.cumsum(np.random.default_rng(0).normal(scale=10.0, size=(2, X.shape[1])), axis=1)
    X[10:12] = walk + np.nanmean(X)
    X = _born_late(X, 6, np.arange(12))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        model = SubspaceRANSAC(random_state=0).fit(X, scene.labels)
    assert np.mean(model.labels_[:10] == scene.labels[:10]) >= 0.9
    assert np.all(model.labels_[10:12] == -1)
    assert np.mean(model.labels_[12:] == scene.labels[12:]) > 0.95


def test_the_chi_square_bound_refuses_one_track_in_a_thousand_at_any_length():
    from skchain.missing._assign import label_on_observed, segment_noise

    rng = np.random.default_rng(0)
    dof = rng.integers(1, 60, size=(200_000, 1))
    energy = 4.0 * rng.chisquare(dof)  # the segment's own tracks, sigma = 2
    noise = segment_noise(energy[:, 0], dof[:, 0])
    assert noise == pytest.approx(4.0, rel=0.01)
    labels, too_short = label_on_observed(energy, dof, [noise])
    refused = labels < 0
    assert not too_short.any()
    for short in (dof[:, 0] <= 5, dof[:, 0] >= 40):  # as fair to short tracks as to long ones
        assert 0.0003 < refused[short].mean() < 0.003


@pytest.mark.parametrize("shape", [(30, 80), (80, 30), (6, 40)])
def test_the_alternations_start_from_the_leading_directions(shape):
    from skchain.missing._parts import _leading_directions
    from skchain.subspace import principal_angles, subspace_basis

    rng = np.random.default_rng(0)
    rows = rng.normal(size=(shape[0], 3)) @ rng.normal(size=(3, shape[1])) * 10
    noisy = rows + 0.01 * rng.normal(size=shape)
    basis = _leading_directions(noisy, 3)
    np.testing.assert_allclose(basis.T @ basis, np.eye(3), atol=1e-12)
    assert np.max(principal_angles(basis, subspace_basis(noisy, 3))) < 1e-6
    # Exact rows of rank 3 asked for 5 directions: still orthonormal, and
    # the row space is among them.
    basis = _leading_directions(rows, 5)
    np.testing.assert_allclose(basis.T @ basis, np.eye(5), atol=1e-10)
    assert np.max(np.abs(rows - (rows @ basis) @ basis.T)) < 1e-8 * np.abs(rows).max()
    # As many directions as rows (the eigenvector slice's edge).
    n = min(shape)
    basis = _leading_directions(noisy[:n], n)
    np.testing.assert_allclose(basis.T @ basis, np.eye(n), atol=1e-10)
