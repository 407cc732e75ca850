"""Synthetic articulated scenes with ground truth: chains, link types, joints."""

from dataclasses import dataclass

import networkx as nx
import numpy as np
from sklearn.utils import Bunch, check_random_state

from ._rigid import IMAGE_SIZE, _smooth_path, _smooth_rotations, axis_angle_to_matrix

LINK_TYPES = ("joint", "axis")


@dataclass(frozen=True)
class _Part:
    """One rigid (or deforming) part of a skeleton, attached to its parent.

    ``offset`` is the joint's position in the parent's frame; ``extent`` the
    half-sizes of the box of points, centred at ``centre`` in the part's own
    frame, whose origin is the joint.
    """

    name: str
    parent: str | None
    link: str | None
    offset: tuple
    centre: tuple
    extent: tuple
    axis: tuple = (1.0, 0.0, 0.0)


# Units: a person about 180 tall. y is down the image, z towards the camera;
# hinge axes (elbows, knees) point along x, across the body.
_HUMAN = (
    _Part("body", None, None, (0, 0, 0), (0, 0, 0), (22, 32, 12)),
    _Part("head", "body", "joint", (0, -34, 0), (0, -12, 0), (9, 11, 9)),
    _Part("ruarm", "body", "joint", (-24, -30, 0), (-4, 14, 0), (5, 13, 5)),
    _Part("rlarm", "ruarm", "axis", (-4, 28, 0), (0, 14, 0), (4, 13, 4)),
    _Part("luarm", "body", "joint", (24, -30, 0), (4, 14, 0), (5, 13, 5)),
    _Part("llarm", "luarm", "axis", (4, 28, 0), (0, 14, 0), (4, 13, 4)),
    _Part("rthigh", "body", "joint", (-12, 32, 0), (0, 20, 0), (7, 19, 7)),
    _Part("rleg", "rthigh", "axis", (0, 40, 0), (0, 20, 0), (5, 19, 5)),
    _Part("lthigh", "body", "joint", (12, 32, 0), (0, 20, 0), (7, 19, 7)),
    _Part("lleg", "lthigh", "axis", (0, 40, 0), (0, 20, 0), (5, 19, 5)),
)

# A serial arm: a base, then links alternating hinges and ball joints.
_ARM = (
    _Part("base", None, None, (0, 0, 0), (0, 0, 0), (20, 10, 20)),
    _Part("link1", "base", "axis", (0, -10, 0), (0, -25, 0), (6, 24, 6), axis=(0, 0, 1)),
    _Part("link2", "link1", "joint", (0, -50, 0), (0, -22, 0), (5, 21, 5)),
    _Part("link3", "link2", "axis", (0, -44, 0), (0, -18, 0), (4, 17, 4), axis=(0, 0, 1)),
    _Part("hand", "link3", "joint", (0, -36, 0), (0, -8, 0), (8, 7, 4)),
)

PRESETS = {"human": _HUMAN, "arm": _ARM}


def make_articulated(
    preset="human",
    *,
    n_objects=1,
    n_points=20,
    n_frames=60,
    noise=0.0,
    noise_units="pixels",
    motion=2.0,
    non_rigid=None,
    n_key_shapes=2,
    outlier_fraction=0.0,
    missing_fraction=0.0,
    missing_pattern="tracks",
    camera="affine",
    image_size=IMAGE_SIZE,
    random_state=None,
):
    """An articulated scene with its kinematic chains as ground truth.

    Every object is a tree of parts. The root part moves freely (rotation
    and translation along random walks); every other part hangs from its
    parent at a fixed point of the parent, by a **joint** (a ball joint: it
    rotates freely about that point) or an **axis** (a hinge: it rotates
    about one fixed direction through that point). Each part is a box of
    random 3-D points; a camera images the scene, scaled to fill the image.

    Under the affine camera each rigid part's trajectories span a
    4-dimensional subspace; linked parts' subspaces meet in 1 dimension (a
    joint) or 2 (an axis), the structure
    :class:`~skchain.KinematicChainEstimator` recovers.

    Parameters
    ----------
    preset : {"human", "arm"}, default="human"
        - ``"human"``: the 10 parts of Yan & Pollefeys' synthetic person,
          joints at the neck, shoulders and hips, axes at the elbows and
          knees;
        - ``"arm"``: a serial arm of 5 parts, alternating axes and joints.
    n_objects : int, default=1
        Independent copies of the preset, each with its own motion, side by
        side in the image.
    n_points : int, default=20
        Trajectories per part.
    n_frames : int, default=60
        Frames.
    noise : float, default=0.0
        Standard deviation of the Gaussian noise on every image coordinate,
        in ``noise_units``.
    noise_units : {"pixels", "extent"}, default="pixels"
        ``"extent"`` reads ``noise`` as a fraction of the image extent,
        ``max(image_size)``: ``noise=0.01`` is 6.4 pixels on a 640 x 480
        image.
    motion : float, default=2.0
        Largest rotation of a part about its joint over the sequence, in
        radians (the root turns by half of it).
    non_rigid : sequence of str, default=None
        Names of parts that deform: their shape is a time-varying
        combination of ``n_key_shapes`` key shapes, spanning up to
        ``3 * n_key_shapes + 1`` dimensions. The joint point stays rigid.
    n_key_shapes : int, default=2
        Key shapes of each non-rigid part.
    outlier_fraction : float, default=0.0
        Outlier trajectories (random walks across the image) added, as a
        fraction of the inlier trajectories; their label is -1.
    missing_fraction : float, default=0.0
        Fraction of the (trajectory, frame) entries left unobserved: their
        x and y are ``NaN``.
    missing_pattern : {"tracks", "occlusion", "random"}, default="tracks"
        How entries go missing:

        - ``"tracks"``: tracks are lost and found, as a tracker's are; each
          track misses one or two stretches of frames (at its start, its end
          or in between), of total length about ``missing_fraction`` of the
          sequence, and is seen for at least a quarter of it;
        - ``"occlusion"``: an occluder, a vertical band across the image,
          sweeps from left to right over the sequence and hides every point
          behind it, so parts disappear over stretches of frames; its width
          is chosen to hide ``missing_fraction`` of the entries;
        - ``"random"``: each entry independently (as when Hopkins 155
          entries are removed at random).
    camera : {"affine", "perspective"}, default="affine"
        ``"perspective"`` puts a pinhole camera at about three object
        heights: the affine subspace model then holds only approximately.
    image_size : tuple of int, default=(640, 480)
        Width and height of the image, in pixels.
    random_state : int, RandomState instance or None, default=None
        Seed for reproducible scenes.

    Returns
    -------
    scene : :class:`~sklearn.utils.Bunch`
        - ``X``: ndarray of shape (n_trajectories, 2 * n_frames), rows
          ``x_1, y_1, x_2, y_2, ...``;
        - ``labels``: ndarray of shape (n_trajectories,), the part of each
          trajectory, -1 for outliers;
        - ``part_names``: list of str, the name of each label;
        - ``chains``: list of ``networkx.Graph`` trees, one per object;
          nodes are part labels (attribute ``name``), edges have ``type``
          (``"joint"`` or ``"axis"``);
        - ``joints``: dict mapping each edge ``(parent, child)`` to the
          image trajectory of its joint point, shape (n_frames, 2);
        - ``axes``: dict mapping each axis edge to the image of a second
          point on the axis, one unit of the part's length away, shape
          (n_frames, 2);
        - ``observed``: bool ndarray of shape (n_trajectories, n_frames),
          False where the entry is ``NaN``;
        - ``image_size``, ``extent`` (``max(image_size)``).

    Examples
    --------
    >>> from skchain.datasets import make_articulated
    >>> scene = make_articulated("human", random_state=0)
    >>> scene.X.shape
    (200, 120)
    >>> sorted(t for _, _, t in scene.chains[0].edges(data="type"))[:5]
    ['axis', 'axis', 'axis', 'axis', 'joint']
    """
    parts = _check_args(preset, n_objects, n_points, n_frames, noise, noise_units,
                        non_rigid, n_key_shapes, outlier_fraction, camera)
    _check_missing(missing_fraction, missing_pattern)
    rng = check_random_state(random_state)
    width, height = image_size
    extent = float(max(image_size))

    world, labels, names, chains, joints_3d, axes_3d = [], [], [], [], {}, {}
    non_rigid = set(non_rigid or ())
    for obj in range(n_objects):
        # Objects side by side along x, 150 units apart.
        origin = np.array([150.0 * (obj - (n_objects - 1) / 2), 0.0, 0.0])
        base = len(names)
        index = {p.name: base + k for k, p in enumerate(parts)}
        chain = nx.Graph()
        poses = {}
        for part in parts:
            label = index[part.name]
            suffix = f"_{obj}" if n_objects > 1 else ""
            names.append(part.name + suffix)
            chain.add_node(label, name=part.name + suffix)
            if part.parent is None:
                rotations = _smooth_rotations(n_frames, motion / 2, rng)
                origin_path = origin + np.column_stack([
                    _smooth_path(n_frames, 2, 25.0, rng), np.zeros(n_frames)
                ])
            else:
                parent_rot, parent_origin = poses[part.parent]
                origin_path = parent_origin + parent_rot @ np.asarray(part.offset, float)
                if part.link == "joint":
                    local = _smooth_rotations(n_frames, motion, rng)
                else:
                    axis = np.asarray(part.axis, float)
                    angle = _smooth_path(n_frames, 1, motion, rng)[:, 0]
                    local = axis_angle_to_matrix(np.tile(axis, (n_frames, 1)), angle)
                rotations = parent_rot @ local
                edge = (index[part.parent], label)
                chain.add_edge(*edge, type=part.link)
                joints_3d[edge] = origin_path
                if part.link == "axis":
                    # A second point on the hinge, one part length along it.
                    length = 2.0 * max(part.extent)
                    axes_3d[edge] = origin_path + parent_rot @ (length * np.asarray(part.axis, float))
            poses[part.name] = (rotations, origin_path)
            shape = rng.uniform(-1, 1, size=(n_points, 3)) * part.extent + part.centre
            if part.name in non_rigid:
                points = _deforming_points(shape, n_key_shapes, n_frames, part.extent, rng)
                world.append(origin_path[:, None] + np.einsum("fij,fpj->fpi", rotations, points))
            else:
                world.append(origin_path[:, None] + np.einsum("fij,pj->fpi", rotations, shape))
            labels.append(np.full(n_points, label))
        chains.append(chain)

    world = np.concatenate(world, axis=1)  # (F, P, 3)
    project = _camera(camera, world, image_size, rng)
    xy = project(world)  # (F, P, 2)
    X = xy.transpose(1, 0, 2).reshape(xy.shape[1], -1)
    labels = np.concatenate(labels)
    joints = {e: project(j[:, None])[:, 0] for e, j in joints_3d.items()}
    axes = {e: project(a[:, None])[:, 0] for e, a in axes_3d.items()}

    if outlier_fraction > 0:
        n_out = int(round(outlier_fraction * X.shape[0]))
        starts = rng.uniform([0.2 * width, 0.2 * height], [0.8 * width, 0.8 * height], size=(n_out, 1, 2))
        walks = starts + np.cumsum(rng.normal(scale=0.02 * extent, size=(n_out, n_frames, 2)), axis=1)
        X = np.vstack([X, walks.reshape(n_out, -1)])
        labels = np.concatenate([labels, np.full(n_out, -1)])
    sigma = noise * extent if noise_units == "extent" else noise
    if sigma > 0:
        X = X + sigma * rng.normal(size=X.shape)
    observed = _observed(X, missing_fraction, missing_pattern, rng)
    X = np.where(np.repeat(observed, 2, axis=1), X, np.nan)
    return Bunch(
        X=X, labels=labels, part_names=names, chains=chains, joints=joints,
        axes=axes, observed=observed, image_size=tuple(image_size), extent=extent,
    )


# Under "tracks", every track is seen in at least this fraction of the frames.
_MIN_SEEN = 0.25


def _observed(X, fraction, pattern, rng):
    """(n_trajectories, n_frames) mask of the entries that stay observed."""
    n_tracks, n_frames = X.shape[0], X.shape[1] // 2
    if fraction == 0:
        return np.ones((n_tracks, n_frames), dtype=bool)
    if pattern == "random":
        return rng.uniform(size=(n_tracks, n_frames)) >= fraction
    if pattern == "occlusion":
        return _occluded(X.reshape(n_tracks, n_frames, 2)[..., 0], fraction)
    observed = np.ones((n_tracks, n_frames), dtype=bool)
    longest = int((1 - _MIN_SEEN) * n_frames)
    lengths = np.clip(np.rint(fraction * n_frames * rng.uniform(0.5, 1.5, n_tracks)), 0, longest)
    for row, length in zip(observed, lengths.astype(int)):
        # One stretch, or two: split the lost frames at a random point.
        cut = rng.randint(0, length + 1) if rng.uniform() < 0.5 else length
        for gap in (cut, length - cut):
            if gap:
                start = rng.randint(0, n_frames - gap + 1)
                row[start:start + gap] = False
        # Overlapping stretches lose less than asked: lose the rest at the end.
        short = length - np.count_nonzero(~row)
        if short > 0:
            row[np.flatnonzero(row)[-short:]] = False
    return observed


def _occluded(x, fraction):
    """Mask of a vertical band sweeping across ``x`` (tracks x frames), by width."""
    n_frames = x.shape[1]
    lo, hi = np.nanmin(x), np.nanmax(x)

    def hidden(width):
        # The band's centre travels from one side of the scene to the other.
        centre = np.linspace(lo - width / 2, hi + width / 2, n_frames)
        return np.abs(x - centre) < width / 2

    low, high = 0.0, 2.0 * (hi - lo)
    for _ in range(40):  # bisection on the width for the hidden fraction
        width = (low + high) / 2
        low, high = (width, high) if hidden(width).mean() < fraction else (low, width)
    return ~hidden((low + high) / 2)


def _deforming_points(shape, n_key_shapes, n_frames, extent, rng):
    """(F, P, 3) points: the rest shape plus weighted deformation modes."""
    modes = rng.uniform(-0.5, 0.5, size=(n_key_shapes - 1, *shape.shape)) * extent
    weights = np.column_stack([
        _smooth_path(n_frames, 1, 1.0, rng)[:, 0] for _ in range(n_key_shapes - 1)
    ])
    return shape + np.einsum("fk,kpi->fpi", weights, modes)


def _camera(kind, world, image_size, rng):
    """A function mapping (F, N, 3) world points to (F, N, 2) pixels."""
    width, height = image_size
    # Fit the whole scene into 80% of the image, whatever its motion.
    lo, hi = world.reshape(-1, 3).min(0), world.reshape(-1, 3).max(0)
    centre = (lo + hi) / 2
    scale = 0.8 * min(width / max(hi[0] - lo[0], 1e-9), height / max(hi[1] - lo[1], 1e-9))
    principal = np.array([width / 2, height / 2])
    if kind == "affine":
        return lambda P: (P[..., :2] - centre[:2]) * scale + principal
    distance = 3.0 * (hi[1] - lo[1])

    def perspective(P):
        depth = distance + (P[..., 2:3] - centre[2])
        return (P[..., :2] - centre[:2]) * (scale * distance / depth) + principal

    return perspective


def _check_missing(fraction, pattern):
    if not 0 <= fraction < 1:
        raise ValueError(f"missing_fraction must be in [0, 1), got {fraction}.")
    if fraction > 1 - _MIN_SEEN and pattern == "tracks":
        raise ValueError(
            f"missing_fraction={fraction} leaves tracks seen in fewer than "
            f"{_MIN_SEEN:.0%} of the frames; use at most {1 - _MIN_SEEN}."
        )
    if pattern not in ("tracks", "occlusion", "random"):
        raise ValueError(
            f"missing_pattern must be 'tracks', 'occlusion' or 'random', got {pattern!r}."
        )


def _check_args(preset, n_objects, n_points, n_frames, noise, noise_units,
                non_rigid, n_key_shapes, outlier_fraction, camera):
    if preset not in PRESETS:
        raise ValueError(f"preset must be one of {sorted(PRESETS)}, got {preset!r}.")
    for name, value, low in (("n_objects", n_objects, 1), ("n_points", n_points, 2),
                             ("n_frames", n_frames, 3), ("n_key_shapes", n_key_shapes, 1)):
        if int(value) != value or value < low:
            raise ValueError(f"{name} must be an integer >= {low}, got {value!r}.")
    if noise < 0:
        raise ValueError(f"noise must be non-negative, got {noise}.")
    if noise_units not in ("pixels", "extent"):
        raise ValueError(f"noise_units must be 'pixels' or 'extent', got {noise_units!r}.")
    if not 0 <= outlier_fraction < 1:
        raise ValueError(f"outlier_fraction must be in [0, 1), got {outlier_fraction}.")
    if camera not in ("affine", "perspective"):
        raise ValueError(f"camera must be 'affine' or 'perspective', got {camera!r}.")
    parts = PRESETS[preset]
    unknown = set(non_rigid or ()) - {p.name for p in parts}
    if unknown:
        raise ValueError(
            f"non_rigid names unknown parts {sorted(unknown)}; the {preset!r} "
            f"parts are {[p.name for p in parts]}."
        )
    return parts
