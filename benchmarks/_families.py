"""Independent scene families for evaluation, and how one fit on a scene is scored.

Every family is a function ``scene(seed, noise=..., missing_fraction=0.0,
missing_pattern="tracks") -> Bunch`` (:data:`FAMILIES`). A synthetic
family draws everything that varies between its scenes from the seed:
tracks per part (8-40, uneven), limb proportions, motion amplitude, the
camera (affine, or perspective at 1.5-6 scene heights), the clip length
(30-400 frames, log-uniform), and for some seeds static background tracks
(one seed in three) or outlier tracks (one in four). ``noise`` is a
fraction of the image extent.

The families: the paper's ``human`` as the reference (the scene the
defaults were tuned on, as the paper made it), ``humanoid``,
``quadruped``, ``serial``, ``hand``, ``insect``, ``two-objects`` (two or
three skeletons of different presets), ``non-rigid`` (a person with one or
two deforming parts), real tracks (``hopkins-articulated``: the Hopkins 155
articulated and non-rigid sequences; ``klt-video``: KLT tracks of rendered
videos), and last the held-out ``random`` trees, which no default may be
tuned on.

:func:`evaluate` fits an estimator to one scene and scores it;
:func:`summarize` turns a family's records into one row.
"""

import hashlib
import importlib
import os
import time
import traceback
import warnings
import zlib
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from sklearn.base import clone
from sklearn.utils import Bunch

from skchain import KinematicChainEstimator, LocalSubspaceClustering
from skchain.cluster import ArticulatedMotionClustering
from skchain.datasets import load_hopkins_sequence, make_articulated
from skchain.datasets._loss_patterns import check_missing, observed_mask
from skchain.metrics import chain_scores, match_labels, segmentation_error

# Seeds from here on were never used to tune anything.
FIRST_SEED = 1000

# The presets of the tuned synthetic families (the held-out one is "random").
SKELETONS = ("humanoid", "quadruped", "serial", "hand", "insect")

# Sequences of Hopkins 155 (and beside it) with articulated or non-rigid motion.
HOPKINS_ARTICULATED = (
    "arm",
    "articulated",
    "articulated_g12",
    "articulated_g13",
    "articulated_g23",
    "head",
    "kanatani1",
    "kanatani2",
    "kanatani3",
    "people1",
    "people2",
    "two_cranes",
    "two_cranes_g12",
    "two_cranes_g13",
    "two_cranes_g23",
    "dancing",
)


def hopkins_folder():
    """``$SKCHAIN_HOPKINS155``, or ``../shared/data/hopkins155`` beside the repository."""
    default = Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "hopkins155"
    return Path(os.environ.get("SKCHAIN_HOPKINS155", default))


@dataclass(frozen=True)
class Family:
    """A family of scenes: how to draw one, and how it is reported.

    ``n_scenes`` fixes the scenes of a real family (seeds 0, 1, ... index
    them, whatever seeds are asked for); ``unavailable`` says why a family
    cannot run here (missing data or package), or returns None.
    ``takes_noise`` is False for real tracks, which carry their own.
    """

    name: str
    scene: Callable
    description: str
    held_out: bool = False
    takes_noise: bool = True
    n_scenes: int | None = None
    unavailable: Callable = field(default=lambda: None)


def family_random_state(family, seed):
    """The random state of a family's scene ``seed``: seeded by both, so families draw apart."""
    return np.random.RandomState([seed, zlib.crc32(family.encode())])


def scene_factors(rng, *, frames=(30, 400)):
    """The varying factors of one synthetic scene, as ``make_articulated`` arguments."""
    low = rng.randint(8, 16)
    factors = {
        "n_frames": int(round(np.exp(rng.uniform(np.log(frames[0]), np.log(frames[1]))))),
        "n_points": (int(low), int(rng.randint(max(low, 20), 41))),
        "proportions": round(float(rng.uniform(0.05, 0.3)), 3),
        "amplitude": round(float(rng.uniform(0.4, 1.0)), 3),
        "camera": "perspective" if rng.uniform() < 0.5 else "affine",
    }
    factors["depth"] = round(float(rng.uniform(1.5, 6.0)), 2) if factors["camera"] == "perspective" else 3.0
    factors["background"] = int(rng.randint(20, 81)) if rng.uniform() < 1 / 3 else 0
    factors["outlier_fraction"] = round(float(rng.uniform(0.03, 0.1)), 3) if rng.uniform() < 0.25 else 0.0
    return factors


def _synthetic(name, preset, factors, seed, noise, missing_fraction, missing_pattern, rng, **extra):
    """A scene of ``make_articulated``, with what it was drawn from."""
    scene = make_articulated(
        preset,
        noise=noise,
        noise_units="extent",
        missing_fraction=missing_fraction,
        missing_pattern=missing_pattern,
        random_state=rng.randint(2**31 - 1),
        **factors,
        **extra,
    )
    scene.update(
        family=name, seed=seed, n_parts=len(scene.part_names), factors={"preset": preset, **factors, **extra}
    )
    return scene


def _skeleton_family(preset):
    def scene(seed, noise=0.005, missing_fraction=0.0, missing_pattern="tracks"):
        rng = family_random_state(preset, seed)
        return _synthetic(
            preset, preset, scene_factors(rng), seed, noise, missing_fraction, missing_pattern, rng
        )

    return scene


def human_scene(seed, noise=0.005, missing_fraction=0.0, missing_pattern="tracks"):
    """The paper's person as the defaults were tuned on it: 10 x 20 tracks, 60 frames, affine."""
    rng = family_random_state("human", seed)
    return _synthetic("human", "human", {}, seed, noise, missing_fraction, missing_pattern, rng)


def two_objects_scene(seed, noise=0.005, missing_fraction=0.0, missing_pattern="tracks"):
    """Two or three skeletons of different presets side by side, each moving on its own."""
    rng = family_random_state("two-objects", seed)
    factors = scene_factors(rng)
    pool = (*SKELETONS, "human", "arm")
    presets = [str(p) for p in rng.choice(pool, size=rng.randint(2, 4), replace=False)]
    factors["n_points"] = (8, int(rng.randint(20, 31)))  # keeps three objects near 1000 tracks
    return _synthetic("two-objects", presets, factors, seed, noise, missing_fraction, missing_pattern, rng)


def non_rigid_scene(seed, noise=0.005, missing_fraction=0.0, missing_pattern="tracks"):
    """A humanoid or the paper's person with one or two parts deforming (2-3 key shapes)."""
    rng = family_random_state("non-rigid", seed)
    factors = scene_factors(rng)
    preset = "humanoid" if rng.uniform() < 0.5 else "human"
    candidates = {
        "humanoid": ("head", "chest", "waist", "rthigh", "luarm", "lshin"),
        "human": ("head", "body", "rthigh", "luarm", "lleg"),
    }[preset]
    deforming = [str(p) for p in rng.choice(candidates, size=rng.randint(1, 3), replace=False)]
    return _synthetic(
        "non-rigid",
        preset,
        factors,
        seed,
        noise,
        missing_fraction,
        missing_pattern,
        rng,
        non_rigid=deforming,
        n_key_shapes=int(rng.randint(2, 4)),
    )


def _random_tree_scene(seed, noise=0.005, missing_fraction=0.0, missing_pattern="tracks"):
    rng = family_random_state("random", seed)
    return _synthetic(
        "random", "random", scene_factors(rng), seed, noise, missing_fraction, missing_pattern, rng
    )


def hopkins_scene(seed, noise=None, missing_fraction=0.0, missing_pattern="tracks"):
    """Hopkins sequence number ``seed`` of :data:`HOPKINS_ARTICULATED` (no chain truth).

    With ``missing_fraction``, entries are removed by the loss pattern,
    drawn from ``seed``.
    """
    name = HOPKINS_ARTICULATED[seed % len(HOPKINS_ARTICULATED)]
    seq = load_hopkins_sequence(hopkins_folder() / name)
    X = seq.X
    if missing_fraction > 0:
        check_missing(missing_fraction, missing_pattern, seq.n_frames)
        observed = observed_mask(
            X, missing_fraction, missing_pattern, family_random_state("hopkins-articulated", seed)
        )
        X = np.where(np.repeat(observed, 2, axis=1), X, np.nan)
    return Bunch(
        X=X,
        labels=seq.labels,
        chains=None,
        n_parts=seq.n_motions,
        family="hopkins-articulated",
        seed=seed,
        factors={"sequence": name, "n_frames": seq.n_frames},
    )


def _hopkins_unavailable():
    folder = hopkins_folder()
    missing = [name for name in HOPKINS_ARTICULATED if not (folder / name).is_dir()]
    if missing:
        return f"Hopkins 155 sequences {missing[:3]}... not found under {folder}; set SKCHAIN_HOPKINS155"
    return None


def video_scene(seed, noise=None, missing_fraction=0.0, missing_pattern="tracks"):
    """KLT tracks of a rendered three-link arm video (30-60 frames), as ``skchain run`` tracks it.

    Every track is kept, gaps included; tracks that start off the arm are
    outliers (-1). The loss comes from the tracker itself: ``noise`` and
    ``missing_fraction`` do not apply.
    """
    from skchain.datasets import make_planar_arm_video
    from skchain.tracking import track_features

    rng = family_random_state("klt-video", seed)
    n_frames = int(rng.randint(30, 61))
    video = make_planar_arm_video(n_frames=n_frames, random_state=rng.randint(2**31 - 1))
    tracks = track_features(video.frames)
    points = tracks.X.reshape(len(tracks.X), -1, 2)
    starts = points[np.arange(len(points)), tracks.first_frame]
    labels = np.array([video.part_at(p, f)[0] for p, f in zip(starts, tracks.first_frame)])
    return Bunch(
        X=tracks.X,
        labels=labels,
        chains=[video.chain],
        n_parts=3,
        family="klt-video",
        seed=seed,
        factors={"n_frames": n_frames, "n_tracks": len(labels)},
    )


def _video_unavailable():
    try:
        import cv2  # noqa: F401
    except ImportError:
        return "klt-video needs OpenCV: pip install 'skchain[tracking]'"
    return None


FAMILIES = {
    family.name: family
    for family in (
        Family("human", human_scene, "the paper's person, 10 parts x 20 tracks, 60 frames (reference)"),
        *(Family(p, _skeleton_family(p), f"make_articulated({p!r}), varied") for p in SKELETONS),
        Family("two-objects", two_objects_scene, "2-3 skeletons of different presets"),
        Family("non-rigid", non_rigid_scene, "humanoid or human, 1-2 deforming parts"),
        Family(
            "hopkins-articulated",
            hopkins_scene,
            "Hopkins 155 articulated and non-rigid sequences",
            takes_noise=False,
            n_scenes=len(HOPKINS_ARTICULATED),
            unavailable=_hopkins_unavailable,
        ),
        Family(
            "klt-video",
            video_scene,
            "KLT tracks of rendered 3-link arm videos",
            takes_noise=False,
            unavailable=_video_unavailable,
        ),
        Family("random", _random_tree_scene, "random trees of 4-12 parts", held_out=True),
    )
}


# Estimators by name: each a factory ``(n_clusters, random_state) -> estimator``.
def _default(n_clusters, random_state):
    return KinematicChainEstimator(n_clusters=n_clusters, random_state=random_state)


def _lsa(n_clusters, random_state):
    # The paper's segmentation: LSA with the rank estimated (linked parts'
    # subspaces intersect, so 4 per part over-counts).
    segmenter = LocalSubspaceClustering(n_clusters, rank="noise", random_state=random_state)
    return KinematicChainEstimator(segmenter=segmenter, random_state=random_state)


def _three_fills(n_clusters, random_state):
    # One fit per first fill of the gaps, the tightest tree kept.
    return KinematicChainEstimator(
        n_clusters=n_clusters, fill_neighbors=(16, 12, 24), random_state=random_state
    )


def _part_moves(n_clusters, random_state):
    # The default segmenter followed by the whole-part search.
    segmenter = ArticulatedMotionClustering(n_clusters, part_moves=True, random_state=random_state)
    return KinematicChainEstimator(segmenter=segmenter, random_state=random_state)


ESTIMATORS = {"default": _default, "lsa": _lsa, "three-fills": _three_fills, "part-moves": _part_moves}


def estimator_factory(spec):
    """A factory ``(n_clusters, random_state) -> estimator`` from a name or a dotted path.

    ``spec`` is a name of :data:`ESTIMATORS` (``"default"``: today's
    ``KinematicChainEstimator(n_clusters=k, random_state=0)``; ``"lsa"``: the
    paper's segmentation, ``LocalSubspaceClustering`` with the rank
    estimated, as its segmenter; ``"three-fills"``: ``fill_neighbors=(16, 12,
    24)``; ``"part-moves"``: ``ArticulatedMotionClustering(part_moves=True)``
    as its segmenter), or ``"package.module:name"`` (or
    ``"package.module.name"``) of a callable taking ``n_clusters`` and
    ``random_state``. When what it returns has no ``segmenter`` parameter
    it is taken as a segmenter, inside ``KinematicChainEstimator``.
    """
    if spec in ESTIMATORS:
        return ESTIMATORS[spec]
    module, _, attr = spec.partition(":") if ":" in spec else spec.rpartition(".")
    if not module or not attr:
        raise ValueError(
            f"--estimator {spec!r} is neither one of {sorted(ESTIMATORS)} nor a dotted "
            f"path such as 'mypackage.designs:make_estimator'."
        )
    try:
        target = getattr(importlib.import_module(module), attr)
    except (ImportError, AttributeError) as exc:
        raise ValueError(f"--estimator {spec!r}: cannot import {attr!r} from {module!r}: {exc}") from exc

    def factory(n_clusters, random_state):
        estimator = target(n_clusters=n_clusters, random_state=random_state)
        if "segmenter" not in estimator.get_params():
            estimator = KinematicChainEstimator(segmenter=estimator, random_state=random_state)
        return estimator

    return factory


def _fit(estimator, X):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        return estimator.fit(X)


def _attempt(record, key, step, say):
    """Run ``step()``; a ValueError is counted, any other exception is a bug, printed."""
    try:
        return step()
    except ValueError as exc:
        record.setdefault("value_errors", []).append(f"{key}: {exc}")
    except Exception:  # noqa: BLE001 - every other exception is a bug to report and go on
        text = traceback.format_exc()
        record.setdefault("bugs", []).append(f"{key}: {text}")
        say(f"BUG in {record['family']} seed {record['seed']} ({key}):\n{text}")
    return None


def evaluate(scene, factory, *, auto=False, given=True, given_cache=None, say=print):
    """Fit one scene and score the fit; a dict of plain values.

    - ``error``: misclassification of the true inliers
      (:func:`~skchain.metrics.segmentation_error`; a true inlier called an
      outlier counts as wrong, but for static background tracks, which are
      right as a part of their own or as outliers), and ``rejected``: the
      share of the objects' tracks called outliers (-1);
    - ``exact``, ``f1``, ``link_types``: :func:`~skchain.metrics.chain_scores`
      of the estimated chains (not for scenes without chain truth); a
      background that no estimated part matches is left out of the true
      chains;
    - ``given_*``: the same for the chain stage alone, the estimator with
      ``segmenter="precomputed"`` fed the true labels (true outliers marked
      -1); ``given_cache`` (a dict) shares those between estimators whose
      chain stage is the same;
    - ``auto_parts``: parts found with ``n_clusters="auto"`` (``auto=True``);
    - ``seconds``: the fit with the true number of parts;
    - ``value_errors``, ``bugs``: what went wrong, by step.
    """
    X, truth = scene.X, scene.labels
    inliers = truth >= 0
    names = scene.get("part_names") or []
    background = names.index("background") if "background" in names else None
    record = {
        "family": scene.family,
        "seed": int(scene.seed),
        "n_parts": int(scene.n_parts),
        "n_tracks": int(X.shape[0]),
        "n_frames": int(X.shape[1] // 2),
        "factors": scene.factors,
    }
    has_chains = scene.chains is not None

    def scores(model):
        chains = scene.chains
        if background is not None and background not in match_labels(truth, model.labels_).values():
            # The background rejected as outliers is right too: it links to nothing.
            chains = [c for c in chains if background not in c]
        found = chain_scores(chains, model.chains_, truth, model.labels_)
        return {"exact": found["exact"] == 1.0, "f1": found["f1"], "link_types": found["link_type_accuracy"]}

    estimator = factory(int(scene.n_parts), 0)
    start = time.perf_counter()
    model = _attempt(record, "fit", lambda: _fit(estimator, X), say)
    record["seconds"] = time.perf_counter() - start
    if model is not None:
        rejected = model.labels_ < 0
        # Background tracks called outliers are right: they are no object's.
        accepted = np.where((truth == background) & rejected, -1, truth) if background is not None else truth
        record["error"] = segmentation_error(accepted[inliers], model.labels_[inliers])
        objects = inliers if background is None else inliers & (truth != background)
        record["rejected"] = float(np.mean(rejected[objects]))
        if has_chains:
            record.update(scores(model))
    if given and has_chains:
        chain_stage = clone(estimator).set_params(segmenter="precomputed", n_clusters="auto")
        key = (hashlib.sha1(np.ascontiguousarray(X).tobytes()).hexdigest(), repr(chain_stage))
        if given_cache is not None and key in given_cache:
            record.update(given_cache[key])
        else:
            column = np.column_stack([X, truth])
            model = _attempt(record, "given", lambda: _fit(chain_stage, column), say)
            found = {} if model is None else {f"given_{k}": v for k, v in scores(model).items()}
            record.update(found)
            if given_cache is not None and model is not None:
                given_cache[key] = found
    if auto:
        model = _attempt(record, "auto", lambda: _fit(factory("auto", 0), X), say)
        if model is not None:
            record["auto_parts"] = int(np.unique(model.labels_[model.labels_ >= 0]).size)
    return record


def summarize(records):
    """One row of a family and setting: means, medians and counts over its scenes."""

    def values(key):
        return np.array([r[key] for r in records if key in r], dtype=float)

    n = len(records)
    error = values("error")
    row = {
        "scenes": n,
        "error_mean": float(error.mean()) if error.size else None,
        "error_median": float(np.median(error)) if error.size else None,
        "rejected": float(values("rejected").mean()) if error.size else None,
        "seconds": float(values("seconds").mean()) if n else None,
        "value_errors": sum(len(r.get("value_errors", [])) for r in records),
        "bugs": sum(len(r.get("bugs", [])) for r in records),
    }
    for prefix in ("", "given_"):
        exact = values(prefix + "exact")
        row[prefix + "exact"] = int(exact.sum()) if exact.size else None
        row[prefix + "f1"] = float(values(prefix + "f1").mean()) if exact.size else None
        row[prefix + "link_types"] = float(values(prefix + "link_types").mean()) if exact.size else None
    auto = [r for r in records if "auto_parts" in r]
    row["auto_right"] = sum(r["auto_parts"] == r["n_parts"] for r in auto) if auto else None
    row["auto_scenes"] = len(auto) if auto else None
    return row
