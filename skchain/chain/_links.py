"""Where two linked parts meet: the intersection of their trajectory spaces."""

import numpy as np

from ..subspace import affine_hull
from ._link_types import axis_statistic


def link_position(rows_a, rows_b, subspace_dim_a, subspace_dim_b, link_type):
    """Image trajectory of the point (or axis) where two parts are linked.

    A point fixed to a rigid part moves as an affine combination of the
    part's trajectories: it lies on the part's affine hull, ``mean +
    span(directions)`` of dimension ``dim - 1``. The joint is fixed to both
    parts, so it lies where the two hulls meet:
    ``mean_a + A_a @ u = mean_b + A_b @ v``, solved in least squares. For a
    joint the hulls meet in one point; for an axis in a line, the system
    has one near-null direction, and every point ``p + t * direction`` of
    the line is a point of the axis.

    Parameters
    ----------
    rows_a, rows_b : ndarray of shape (n_a, 2 * n_frames), (n_b, 2 * n_frames)
        The two parts' (inlier) trajectories.
    subspace_dim_a, subspace_dim_b : int
        Dimensions of their linear motion subspaces (4 for rigid parts).
    link_type : {"joint", "axis"}

    Returns
    -------
    position : ndarray of shape (n_frames, 2)
        The joint's image trajectory; for an axis, the point of the axis
        closest (over the whole sequence) to the two parts' mean trajectory.
    axis_points : ndarray of shape (2, n_frames, 2) or None
        For an axis, ``position`` and a second point of the axis, as far
        from it as the parts' typical extent; None for a joint.

    Examples
    --------
    The neck of the noise-free synthetic person, from the body's and the
    head's trajectories, against the generator's own joint:

    >>> import numpy as np
    >>> from skchain.chain import link_position
    >>> from skchain.datasets import make_articulated
    >>> scene = make_articulated("human", random_state=0)
    >>> body, head = scene.part_names.index("body"), scene.part_names.index("head")
    >>> position, axis_points = link_position(
    ...     scene.X[scene.labels == body], scene.X[scene.labels == head], 4, 4, "joint")
    >>> position.shape, axis_points is None
    ((60, 2), True)
    >>> bool(np.allclose(position, scene.joints[(body, head)]))
    True
    """
    mean_a, dirs_a = affine_hull(rows_a, subspace_dim_a - 1)[:2]
    mean_b, dirs_b = affine_hull(rows_b, subspace_dim_b - 1)[:2]
    system = np.hstack([dirs_a, -dirs_b])
    u, s, vt = np.linalg.svd(system, full_matrices=False)
    # An axis leaves one direction undetermined: solve without it.
    keep = s.size - 1 if link_type == "axis" else s.size
    # Parts that never move have no directions (zero singular values): a
    # direction of nothing is left out of the solve instead of dividing by 0.
    usable = s[:keep] > np.finfo(float).eps * max(s.max(initial=0.0), np.finfo(float).tiny)
    coef = vt[:keep][usable].T @ ((u[:, :keep][:, usable].T @ (mean_b - mean_a)) / s[:keep][usable])
    n_a = dirs_a.shape[1]
    # The two sides agree up to noise; their average is the estimate.
    point = 0.5 * (mean_a + dirs_a @ coef[:n_a] + mean_b + dirs_b @ coef[n_a:])
    n_frames = point.size // 2
    if link_type != "axis":
        return point.reshape(n_frames, 2), None
    null = vt[-1]
    direction = 0.5 * (dirs_a @ null[:n_a] + dirs_b @ null[n_a:])
    # Slide along the axis to the point nearest the parts' mean trajectory,
    # then step one typical part extent along it.
    center = 0.5 * (mean_a + mean_b)
    point = point + direction * (direction @ (center - point)) / (direction @ direction)
    spread = np.sqrt(np.mean(np.vstack([rows_a - mean_a, rows_b - mean_b]) ** 2) * 2)
    per_frame = np.linalg.norm(direction.reshape(n_frames, 2), axis=1).mean()
    second = point + direction * (spread / per_frame)
    position = point.reshape(n_frames, 2)
    return position, np.stack([position, second.reshape(n_frames, 2)])


def describe_links(chains, parts, centered, located, weights, axis_cutoff):
    """Type and locate every link of ``chains``, in place.

    Each edge gets ``axis_statistic`` (:func:`axis_statistic` of the two
    parts' ``centered`` trajectories), ``type`` (``"axis"`` below
    ``axis_cutoff``, else ``"joint"``), ``position`` and, for an axis,
    ``axis_points`` (:func:`link_position` of their ``located``
    trajectories, in image coordinates).

    Parameters
    ----------
    chains : list of networkx.Graph
    parts : dict
        :class:`~skchain.chain._parts.Part` of each label.
    centered, located : ndarray of shape (n_trajectories, 2 * n_frames)
    weights : ndarray of shape (n_trajectories, 2 * n_frames) or None
        1 where observed, 0 where not; None without gaps.
    axis_cutoff : float
    """
    for chain in chains:
        for a, b, edge in chain.edges(data=True):
            # With gaps the test's noise reference is drawn row by row, so
            # the parts go in the order of their first tracks: renumbering
            # the labels must not change a link's statistic.
            part_a, part_b = parts[a], parts[b]
            first, second = sorted((part_a, part_b), key=lambda part: int(np.argmax(part.members)))
            pair = None if weights is None else np.vstack([weights[first.members], weights[second.members]])
            edge["axis_statistic"] = axis_statistic(
                centered[first.members], centered[second.members], first.basis, second.basis, pair
            )
            edge["type"] = "axis" if edge["axis_statistic"] < axis_cutoff else "joint"
            edge["position"], axis_points = link_position(
                located[part_a.members],
                located[part_b.members],
                chain.nodes[a]["dim"],
                chain.nodes[b]["dim"],
                edge["type"],
            )
            if axis_points is not None:
                edge["axis_points"] = axis_points
