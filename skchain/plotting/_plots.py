"""Pictures of segmentations, proximity tables and chains (matplotlib, optional).

Each function draws on the ``ax`` it is given (a new figure's otherwise) and
returns it, so that pictures compose and can be saved by the caller.
"""

import networkx as nx
import numpy as np
from sklearn.utils.validation import check_is_fitted

from ..utils._segment_column import OUTLIER
from ..utils._validation import check_even_columns

_OUTLIER_COLOUR = "0.7"


def _pyplot():
    try:
        import matplotlib.pyplot as plt
    except ImportError as exc:  # pragma: no cover - exercised without the extra
        raise ImportError(
            "skchain.plotting needs matplotlib: pip install 'skchain[plot]'."
        ) from exc
    return plt


def _axes(ax):
    return _pyplot().subplots()[1] if ax is None else ax


def _colours(labels):
    """One colour per segment label (tab10/tab20), outliers grey."""
    plt = _pyplot()
    segments = np.unique(labels[labels != OUTLIER])
    cmap = plt.get_cmap("tab10" if segments.size <= 10 else "tab20")
    return {int(s): cmap(k % cmap.N) for k, s in enumerate(segments)}


def plot_trajectories(X, labels=None, *, model=None, frame=0, image=None, ax=None):
    """Trajectories coloured by segment, outliers grey, the chains drawn at ``frame``.

    As the paper's Figures 2-5: each track's path over all frames, faint;
    its position at ``frame``, solid; and, with a fitted ``model``, every
    chain as a skeleton: each part's centroid linked to its joints (circles)
    and axes (squares, with the axis drawn through its two points).

    Parameters
    ----------
    X : array-like of shape (n_trajectories, 2 * n_frames)
    labels : array-like of shape (n_trajectories,), default=None
        The colours: segments, -1 for outliers (true labels, say);
        ``model.labels_`` when a model is given, else all one colour.
    model : KinematicChainEstimator, default=None
        Fitted on ``X`` (with its segment column, if it was fitted with
        ``segmenter="precomputed"``); its chains are drawn, at the
        centroids of its own parts.
    frame : int, default=0
        The frame (0-based) whose positions and joints are drawn.
    image : array-like, default=None
        A video frame drawn underneath (``imshow``), in pixel coordinates.
    ax : matplotlib Axes, default=None

    Returns
    -------
    ax : matplotlib Axes

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from skchain import KinematicChainEstimator
    >>> from skchain.datasets import make_articulated
    >>> from skchain.plotting import plot_trajectories
    >>> scene = make_articulated("arm", noise=0.5, random_state=0)
    >>> model = KinematicChainEstimator(5, random_state=0).fit(scene.X)
    >>> ax = plot_trajectories(scene.X, model=model, frame=10)
    >>> len(ax.collections) >= 5
    True
    """
    X = np.asarray(X, dtype=float)
    if model is not None:
        check_is_fitted(model, "chains_")
        if getattr(model, "segmenter", None) == "precomputed":
            X = X[:, :-1]  # the segment column the model was fitted with
    if X.ndim != 2:
        raise ValueError(f"X must be 2-D (n_trajectories, 2 * n_frames), got shape {X.shape}.")
    check_even_columns(X)
    ax = _axes(ax)
    points = X.reshape(len(X), -1, 2)
    if labels is None:
        labels = model.labels_ if model is not None else np.zeros(len(points), dtype=int)
    labels = np.asarray(labels)
    colours = _colours(labels)
    if image is not None:
        ax.imshow(image, cmap="gray" if np.ndim(image) == 2 else None)
    for label in [OUTLIER, *colours]:
        rows = labels == label
        if not rows.any():
            continue
        colour = colours.get(label, _OUTLIER_COLOUR)
        for track in points[rows]:
            ax.plot(track[:, 0], track[:, 1], color=colour, alpha=0.25, lw=0.6)
        ax.scatter(
            points[rows, frame, 0], points[rows, frame, 1], s=12, color=colour,
            label="outliers" if label == OUTLIER else f"part {label}", zorder=3,
        )
    if model is not None:
        _draw_skeletons(ax, points, np.asarray(model.labels_), model, frame)
    if image is None:
        ax.invert_yaxis()  # image coordinates: y grows downwards
    ax.set_aspect("equal")
    ax.set_xlabel("x (pixels)")
    ax.set_ylabel("y (pixels)")
    ax.set_title(f"frame {frame + 1}")
    return ax


def _draw_skeletons(ax, points, labels, model, frame):
    centroids = {int(s): points[labels == s, frame].mean(axis=0) for s in model.segments_}
    for chain in model.chains_:
        for a, b, link in chain.edges(data=True):
            joint = link["position"][frame]
            for part in (a, b):
                ax.plot(*np.transpose([centroids[part], joint]), color="k", lw=1.5, zorder=4)
            marker = "o" if link["type"] == "joint" else "s"
            ax.scatter(*joint, marker=marker, s=60, facecolor="w", edgecolor="k", zorder=5)
            if "axis_points" in link:
                ends = link["axis_points"][:, frame]
                ax.plot(ends[:, 0], ends[:, 1], color="k", ls="--", lw=1, zorder=4)


def plot_proximity(model, *, second=False, ax=None):
    """The proximity table as an annotated heat map, spanning-tree links framed.

    The paper's Table 1 (smallest principal angles) or, with ``second``,
    Table 2 (second smallest): values in units of 1e-4 rad, as the paper
    prints them; the links of the recovered chains are outlined.

    Parameters
    ----------
    model : KinematicChainEstimator
        Fitted.
    second : bool, default=False
    ax : matplotlib Axes, default=None

    Returns
    -------
    ax : matplotlib Axes

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from skchain import KinematicChainEstimator
    >>> from skchain.datasets import make_articulated
    >>> from skchain.plotting import plot_proximity
    >>> scene = make_articulated("arm", noise=0.5, random_state=0)
    >>> model = KinematicChainEstimator(5, random_state=0).fit(scene.X)
    >>> ax = plot_proximity(model)
    >>> len(ax.texts), len(ax.patches)  # 5 x 5 values, 4 links framed twice
    (25, 8)
    """
    check_is_fitted(model, "proximity_")
    plt = _pyplot()
    ax = _axes(ax)
    table = model.second_proximity_ if second else model.proximity_
    shown = np.nan_to_num(table, nan=0.0) * 1e4
    image = ax.imshow(shown, cmap="viridis_r")
    plt.colorbar(image, ax=ax, label="angle (1e-4 rad)")
    names = [str(s) for s in model.segments_]
    ax.set_xticks(range(len(names)), names)
    ax.set_yticks(range(len(names)), names)
    threshold = np.nanmax(shown) / 2 if shown.size else 0
    for i in range(len(names)):
        for j in range(len(names)):
            ax.text(j, i, f"{shown[i, j]:.0f}", ha="center", va="center", fontsize=7,
                    color="w" if shown[i, j] > threshold else "k")
    index = {int(s): k for k, s in enumerate(model.segments_)}
    for chain in model.chains_:
        for a, b in chain.edges:
            for i, j in ((index[a], index[b]), (index[b], index[a])):
                ax.add_patch(plt.Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, edgecolor="r", lw=2))
    ax.set_title("second smallest principal angle" if second else "smallest principal angle")
    ax.set_xlabel("part")
    ax.set_ylabel("part")
    return ax


def plot_chain(chain, *, names=None, ax=None):
    """A chain as a tree diagram: joints solid, axes dashed, each labelled.

    Parameters
    ----------
    chain : networkx.Graph
        A tree, as in ``KinematicChainEstimator.chains_`` (edges with a
        ``type``) or :func:`skchain.datasets.make_articulated` ``.chains``.
    names : dict, default=None
        Node -> name shown (the nodes' ``name`` attribute, else their label).
    ax : matplotlib Axes, default=None

    Returns
    -------
    ax : matplotlib Axes

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from skchain.datasets import make_articulated
    >>> from skchain.plotting import plot_chain
    >>> ax = plot_chain(make_articulated("human").chains[0])
    >>> sorted(t.get_text() for t in ax.texts)[:3]
    ['axis', 'axis', 'axis']
    """
    ax = _axes(ax)
    positions = _tree_layout(chain)
    for a, b, link in chain.edges(data=True):
        (xa, ya), (xb, yb) = positions[a], positions[b]
        kind = link.get("type", "")
        ax.plot([xa, xb], [ya, yb], color="k", ls="--" if kind == "axis" else "-", lw=1.5, zorder=1)
        ax.text((xa + xb) / 2, (ya + yb) / 2, kind, fontsize=7, ha="center", va="center",
                bbox={"boxstyle": "round,pad=0.15", "fc": "w", "ec": "none"}, zorder=2)
    for node, (x, y) in positions.items():
        label = (names or {}).get(node, chain.nodes[node].get("name", node))
        ax.scatter(x, y, s=500, color="w", edgecolor="k", zorder=3)
        ax.annotate(str(label), (x, y), ha="center", va="center", fontsize=8, zorder=4)
    ax.set_axis_off()
    ax.margins(0.15)
    return ax


def _tree_layout(tree):
    """Node -> (x, y): the most central node on top, children below, leaves spread."""
    if tree.number_of_nodes() == 0:
        return {}
    root = min(nx.center(tree))
    depth = nx.single_source_shortest_path_length(tree, root)
    children = nx.bfs_successors(tree, root)
    order = {root: []}
    order.update({parent: sorted(kids) for parent, kids in children})
    x_of, next_leaf = {}, [0.0]

    def place(node):
        kids = order.get(node, [])
        if not kids:
            x_of[node] = next_leaf[0]
            next_leaf[0] += 1.0
        else:
            for kid in kids:
                place(kid)
            x_of[node] = float(np.mean([x_of[k] for k in kids]))

    place(root)
    return {node: (x_of[node], -float(depth[node])) for node in tree.nodes}
