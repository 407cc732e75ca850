"""Fitted chains to files: networkx node-link JSON and GraphML."""

import json

import networkx as nx
import numpy as np
from sklearn.utils.validation import check_is_fitted

from ..utils._plain import plain as _plain


def chains_to_json(model):
    """A fitted :class:`~skchain.KinematicChainEstimator` as a JSON-ready dict.

    Parameters
    ----------
    model : KinematicChainEstimator
        Fitted.

    Returns
    -------
    result : dict
        ``labels`` (one per trajectory, -1 for outliers), ``segments``,
        ``split_on`` and ``threshold``, ``proximity`` (the smallest angles,
        rows and columns in the order of ``segments``) and ``chains``: one
        node-link dict per tree, as :func:`networkx.node_link_data` writes
        with ``edges="edges"`` (read back by
        ``networkx.node_link_graph(data, edges="edges")``), link positions
        as nested lists (``position``: n_frames x 2).

    Examples
    --------
    >>> import json
    >>> from skchain import KinematicChainEstimator
    >>> from skchain.datasets import make_articulated
    >>> from skchain.io import chains_to_json
    >>> scene = make_articulated("arm", noise=0.5, random_state=0)
    >>> model = KinematicChainEstimator(5, random_state=0).fit(scene.X)
    >>> result = json.loads(json.dumps(chains_to_json(model)))
    >>> len(result["chains"]), len(result["chains"][0]["edges"])
    (1, 4)
    """
    check_is_fitted(model, "chains_")
    chains = [
        {
            "directed": False,
            "multigraph": False,
            "graph": {},
            "nodes": [
                {"id": _plain(node), **{k: _plain(v) for k, v in data.items()}}
                for node, data in chain.nodes(data=True)
            ],
            "edges": [
                {"source": _plain(a), "target": _plain(b), **{k: _plain(v) for k, v in data.items()}}
                for a, b, data in chain.edges(data=True)
            ],
        }
        for chain in model.chains_
    ]
    return {
        "labels": model.labels_.tolist(),
        "segments": model.segments_.tolist(),
        "split_on": model.split_on_,
        "threshold": float(model.threshold_),
        "proximity": model.proximity_.tolist(),
        "chains": chains,
    }


def write_result(path, model):
    """Write :func:`chains_to_json` of a fitted model to ``path`` as JSON.

    Parameters
    ----------
    path : str or path-like
    model : KinematicChainEstimator
        Fitted.
    """
    with open(path, "w") as handle:
        json.dump(chains_to_json(model), handle, indent=1)


def write_graphml(path, model):
    """Write the fitted chains to ``path`` as one GraphML graph.

    GraphML holds scalar attributes only: every node gets its ``chain``
    index, and a link's ``position`` (and ``axis_points``) is stored as a
    JSON string.

    Parameters
    ----------
    path : str or path-like
    model : KinematicChainEstimator
        Fitted.
    """
    check_is_fitted(model, "chains_")
    graph = nx.Graph()
    for index, chain in enumerate(model.chains_):
        for node, data in chain.nodes(data=True):
            graph.add_node(node, chain=index, **{k: _plain(v) for k, v in data.items()})
        for a, b, data in chain.edges(data=True):
            attributes = {
                k: json.dumps(_plain(v)) if isinstance(v, np.ndarray) else _plain(v)
                for k, v in data.items()
            }
            graph.add_edge(a, b, **attributes)
    nx.write_graphml(graph, path)
