"""From a proximity graph to kinematic chains: spanning trees and link types."""

import networkx as nx
import numpy as np

# With threshold="auto", a spanning-tree edge splits two objects when its
# angle exceeds this many times the median angle of the tree's edges: links
# sit at the noise floor, unrelated parts far above it.
AUTO_SPLIT_RATIO = 3.0

# Angles below this are rounding errors (noise-free data), never a reason to
# split: no physical pair of distinct motions is that close.
MIN_SPLIT_ANGLE = 1e-6


def proximity_graph(first, second, segments, sizes, dims):
    """The complete graph of parts, each edge weighted by its minimum angle."""
    graph = nx.Graph()
    for k, label in enumerate(segments):
        graph.add_node(int(label), n_trajectories=int(sizes[k]), dim=int(dims[k]))
    for i in range(len(segments)):
        for j in range(i + 1, len(segments)):
            graph.add_edge(
                int(segments[i]), int(segments[j]),
                angle=float(first[i, j]), second_angle=float(second[i, j]),
            )
    return graph


def split_threshold(graph, threshold):
    """The angle above which a link is refused (Algorithm 2's threshold)."""
    if threshold != "auto":
        return float(threshold)
    tree = nx.minimum_spanning_tree(graph, weight="angle")
    angles = np.array([a for _, _, a in tree.edges(data="angle")])
    if angles.size == 0:
        return np.inf
    return max(AUTO_SPLIT_RATIO * float(np.median(angles)), MIN_SPLIT_ANGLE)


def grow_chains(graph, threshold):
    """Algorithm 2 of Yan & Pollefeys: trees grown while links stay below ``threshold``.

    A tree grows from the smallest remaining edge by Prim's rule (the
    smallest edge leaving it) while that edge is below the threshold; the
    parts left over start the next tree. This equals cutting the minimum
    spanning tree at its edges above the threshold: each tree is a
    connected component of the graph of sub-threshold edges, spanned
    minimally.

    Returns
    -------
    chains : list of networkx.Graph
        Largest first; a part linked to no other is a tree of one node.
    """
    tree = nx.minimum_spanning_tree(graph, weight="angle")
    tree.remove_edges_from([(u, v) for u, v, a in tree.edges(data="angle") if a >= threshold])
    chains = [tree.subgraph(c).copy() for c in nx.connected_components(tree)]
    return sorted(chains, key=lambda c: (-c.number_of_nodes(), min(c.nodes)))
