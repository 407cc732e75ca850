"""Kinematic chains on the paper's synthetic scenes and on the real ``dancing`` sequence.

Prints, over ``--seeds`` random scenes each:

- the synthetic human (10 parts x 20 trajectories, 60 frames) at several noise
  levels, including the paper-style 1% of the image extent: mean
  misclassification, scenes whose chain is exactly right (same edge set after
  matching segments to parts), scenes whose link types are all right;
- the same with the true segmentation given (the chain stage alone), also
  with 30% of the entries lost;
- two humans in one scene: scenes with two chains, each exactly right;
- ten independent parts (each from a scene of its own): scenes split into
  ten chains of one node, with the automatic threshold and the paper's 0.1;
- joint positions on the noise-free human: median error, % of the image extent;
- 10% outlier trajectories: outlier recall and exact chains;
- ``dancing`` from Hopkins 155 (``--data``): the tree and the proximity table.

    python benchmarks/chains.py --seeds 20 --data ../shared/data/hopkins155
"""

import argparse
import os
import time
import warnings

import numpy as np

from skchain import KinematicChainEstimator
from skchain.datasets import load_hopkins_sequence, make_articulated
from skchain.metrics import chain_scores, match_labels, segmentation_error
from skchain.utils._testing import GivenLabels


def scene_scores(model, scene):
    """(misclassification of the true inliers, exact chain, exact link types) of one fit."""
    inliers = scene.labels >= 0
    error = segmentation_error(scene.labels[inliers], model.labels_[inliers])
    scores = chain_scores(scene.chains, model.chains_, scene.labels, model.labels_)
    exact = scores["exact"] == 1.0
    return error, exact, exact and scores["link_type_accuracy"] == 1.0


def fit(scene, given=False, **params):
    n_parts = len(scene.part_names)
    if given:
        params["segmenter"] = GivenLabels(np.where(scene.labels < 0, 0, scene.labels))
    else:
        params["n_clusters"] = n_parts
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        return KinematicChainEstimator(random_state=0, **params).fit(scene.X)


def sweep(title, seeds, given=False, **scene_params):
    start = time.perf_counter()
    rows = []
    for seed in seeds:
        scene = make_articulated(random_state=seed, **scene_params)
        try:
            rows.append(scene_scores(fit(scene, given), scene))
        except ValueError as exc:  # reported, counted as a failure
            print(f"    seed {seed}: {exc}")
            rows.append((np.nan, False, False))
    rows = np.array(rows, dtype=float)
    n = len(seeds)
    print(
        f"{title:<46} err {100 * np.nanmean(rows[:, 0]):6.2f}%  exact chain "
        f"{int(rows[:, 1].sum()):>2}/{n}  link types {int(rows[:, 2].sum()):>2}/{n}  "
        f"({time.perf_counter() - start:.1f} s)"
    )


def joint_position_error(seeds):
    errors = []
    for seed in seeds:
        scene = make_articulated(random_state=seed)
        model = fit(scene)
        to_est = {v: k for k, v in match_labels(scene.labels, model.labels_).items()}
        for (a, b), joint in scene.joints.items():
            edge = model.chains_[0].get_edge_data(to_est[a], to_est[b])
            if edge is None:
                continue
            if edge["type"] == "joint":
                err = np.linalg.norm(edge["position"] - joint, axis=1)
            else:  # distance of the true hinge point to the estimated axis
                p, q = edge["axis_points"]
                d = (q - p) / np.linalg.norm(q - p, axis=1, keepdims=True)
                r = joint - p
                err = np.abs(r[:, 0] * d[:, 1] - r[:, 1] * d[:, 0])
            errors.append(np.median(err) / scene.extent)
    print(
        f"joint positions, noise-free human: median error {100 * np.median(errors):.4f}% "
        f"of the image extent, worst link {100 * np.max(errors):.4f}%"
    )


def outliers(seeds, **scene_params):
    recall, exact = [], []
    for seed in seeds:
        scene = make_articulated(outlier_fraction=0.1, random_state=seed, **scene_params)
        model = fit(scene)
        recall.append(np.mean(model.labels_[scene.labels < 0] == -1))
        exact.append(scene_scores(model, scene)[1])
    print(
        f"10% outliers, {scene_params}: outlier recall {100 * np.mean(recall):.1f}%  "
        f"exact chain {sum(exact)}/{len(seeds)}"
    )


def dancing(path):
    seq = load_hopkins_sequence(path)
    for title, segmenter in (
        ("estimated segmentation", None),
        ("true segmentation", GivenLabels(seq.labels)),
    ):
        params = {"segmenter": segmenter} if segmenter is not None else {"n_clusters": seq.n_motions}
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            model = KinematicChainEstimator(random_state=0, **params).fit(seq.X)
        error = segmentation_error(seq.labels[model.labels_ >= 0], model.labels_[model.labels_ >= 0])
        to_true = match_labels(seq.labels[model.labels_ >= 0], model.labels_[model.labels_ >= 0])
        dims = {to_true.get(a, a): basis.shape[1] for a, basis in zip(model.segments_, model.subspaces_)}
        print(
            f"dancing, {title}: {len(model.chains_)} tree(s), misclassification "
            f"{100 * error:.2f}%, {np.count_nonzero(model.labels_ < 0)} outliers; part dimensions "
            f"(true group: dim) {dict(sorted(dims.items()))}"
        )
        for chain in model.chains_:
            edges = sorted(
                (round(d["angle"], 4), to_true.get(a, a), to_true.get(b, b), d["type"], d["axis_statistic"])
                for a, b, d in chain.edges(data=True)
            )
            for angle, a, b, kind, statistic in edges:
                print(
                    f"    true group {a} - {b}: {kind}, angle {angle:.4f} rad, link statistic "
                    f"{statistic:.2f} (cutoff {model.axis_cutoff})"
                )
        print("    proximity (rad), rows/columns = fitted segments:")
        for row in model.proximity_:
            print("     " + " ".join(f"{v:6.4f}" for v in row))


def independent_parts(seeds, noise):
    """Ten parts, each taken from a scene of its own: ten chains of one node."""
    found = {"auto": 0, 0.1: 0}
    for seed in seeds:
        rows, labels = [], []
        for k in range(10):
            scene = make_articulated(noise=noise, random_state=1000 * seed + k)
            rows.append(scene.X[scene.labels == k])
            labels.append(np.full(len(rows[-1]), k))
        X, labels = np.vstack(rows), np.concatenate(labels)
        for threshold in found:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", UserWarning)
                model = KinematicChainEstimator(segmenter=GivenLabels(labels), threshold=threshold).fit(X)
            found[threshold] += len(model.chains_) == 10
    n = len(seeds)
    print(
        f"  10 independent parts, {noise} px, true segmentation: ten separate chains in "
        f"{found['auto']}/{n} (threshold auto), {found[0.1]}/{n} (the paper's 0.1 rad)"
    )


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--dancing-only", action="store_true", help="the dancing sequence only (--data)")
    parser.add_argument(
        "--data",
        default=os.environ.get("SKCHAIN_HOPKINS155"),
        help="Hopkins 155 folder, for the dancing sequence",
    )
    args = parser.parse_args(argv)
    have_dancing = bool(args.data) and os.path.isdir(os.path.join(args.data, "dancing"))
    if args.dancing_only:
        if not have_dancing:
            parser.error("--dancing-only needs --data pointing at Hopkins 155 (with its dancing folder)")
        dancing(os.path.join(args.data, "dancing"))
        return
    seeds = range(args.seeds)
    extent = {"noise_units": "extent"}
    print(f"synthetic human, 10 parts x 20 trajectories, 60 frames, {args.seeds} seeds")
    for noise in (0.0, 0.5, 1.0, 2.0):
        sweep(f"  noise {noise} px", seeds, noise=noise)
    sweep("  noise 1% of the image extent (6.4 px)", seeds, noise=0.01, **extent)
    print("chain stage alone (true segmentation given)")
    for noise in (0.5, 1.0, 2.0):
        sweep(f"  noise {noise} px", seeds, given=True, noise=noise)
    sweep("  noise 1% of the image extent (6.4 px)", seeds, given=True, noise=0.01, **extent)
    for noise in (0.5, 1.0):
        title = f"  noise {noise} px, 30% of the entries lost"
        sweep(title, seeds, given=True, noise=noise, missing_fraction=0.3)
    print("two humans in one scene")
    sweep("  noise 0.5 px", seeds, n_objects=2, noise=0.5)
    sweep("  noise 0.5 px, true segmentation", seeds, given=True, n_objects=2, noise=0.5)
    sweep("  1% extent", seeds, n_objects=2, noise=0.01, **extent)
    sweep("  1% extent, true segmentation", seeds, given=True, n_objects=2, noise=0.01, **extent)
    print("independent parts")
    independent_parts(seeds, 0.5)
    independent_parts(seeds, 6.4)
    joint_position_error(seeds)
    outliers(seeds, noise=0.5)
    outliers(seeds, noise=0.01, noise_units="extent")
    if have_dancing:
        dancing(os.path.join(args.data, "dancing"))


if __name__ == "__main__":
    main()
