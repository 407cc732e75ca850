"""Spectral embedding of an affinity matrix and labels from the embedding."""

import numpy as np
from scipy.linalg import eigh, qr, svd
from sklearn.cluster import KMeans

ASSIGN_LABELS = ("kmeans", "cluster_qr")


def spectral_embedding(affinity, n_components):
    """Rows of the leading eigenvectors of the normalised affinity.

    The embedding of Ng, Jordan & Weiss: the ``n_components`` eigenvectors
    of ``D^-1/2 A D^-1/2`` with the largest eigenvalues, each row scaled to
    unit length, so that points of one well-separated cluster map to one
    point of the sphere.

    Parameters
    ----------
    affinity : ndarray of shape (n_samples, n_samples)
        Symmetric, non-negative, with a positive degree for every row.
    n_components : int
        Number of eigenvectors kept, usually the number of clusters.

    Returns
    -------
    embedding : ndarray of shape (n_samples, n_components)
    """
    _, vectors = leading_eigenvectors(affinity, n_components)
    return normalize_rows(vectors)


def leading_eigenvectors(affinity, n_components):
    """Largest eigenvalues of ``D^-1/2 A D^-1/2`` and their eigenvectors, descending.

    A row of zero degree (no affinity to anything) gets a zero row.

    Parameters
    ----------
    affinity : ndarray of shape (n_samples, n_samples)
    n_components : int

    Returns
    -------
    values : ndarray of shape (n_components,)
    vectors : ndarray of shape (n_samples, n_components)
    """
    degree = affinity.sum(axis=1)
    inv_sqrt = np.divide(1.0, np.sqrt(degree), out=np.zeros_like(degree), where=degree > 0)
    normalized = affinity * inv_sqrt[:, None] * inv_sqrt[None, :]
    n = normalized.shape[0]
    n_components = min(n_components, n)
    values, vectors = eigh(normalized, subset_by_index=[n - n_components, n - 1])
    return values[::-1], vectors[:, ::-1]


def normalize_rows(vectors):
    """Rows scaled to unit length (zero rows stay zero)."""
    norms = np.linalg.norm(vectors, axis=1, keepdims=True)
    return np.divide(vectors, norms, out=np.zeros_like(vectors), where=norms > 0)


def assign_labels(embedding, n_clusters, *, method="kmeans", n_init=10, random_state=None):
    """Cluster labels from a spectral embedding.

    Parameters
    ----------
    embedding : ndarray of shape (n_samples, n_components)
    n_clusters : int
    method : {"kmeans", "cluster_qr"}, default="kmeans"
        ``"kmeans"`` runs k-means with ``n_init`` restarts; ``"cluster_qr"``
        picks one representative row per cluster by a column-pivoted QR
        (Damle, Minden & Ying 2019): deterministic and restart-free.
    n_init : int, default=10
    random_state : int, RandomState instance or None

    Returns
    -------
    labels : ndarray of shape (n_samples,)
    """
    if method == "cluster_qr":
        return _cluster_qr(embedding, n_clusters)
    return KMeans(n_clusters, n_init=n_init, random_state=random_state).fit_predict(
        embedding
    )


def _cluster_qr(embedding, n_clusters):
    # The pivots of a QR of the embedding's transpose are the rows that are
    # most linearly independent: one per cluster. Rotating the embedding so
    # these rows align with the axes makes each label an argmax.
    _, _, pivots = qr(embedding.T, pivoting=True, mode="economic")
    u, _, vt = svd(embedding[pivots[:n_clusters]].T)
    rotated = np.abs(embedding @ (u @ vt))
    return rotated.argmax(axis=1)


def keep_strongest(affinity, n_keep):
    """Zero all but each row's ``n_keep`` strongest affinities (and itself).

    Kept if either row keeps it, so the result stays symmetric. Weak
    affinities between segments add up over many pairs and blur the
    spectral embedding; dropping them sharpens it.
    """
    n = affinity.shape[0]
    if n_keep is None or n_keep >= n - 1:
        return affinity
    strongest = np.argpartition(-affinity, n_keep, axis=1)[:, : n_keep + 1]
    mask = np.zeros(affinity.shape, dtype=bool)
    np.put_along_axis(mask, strongest, True, axis=1)
    mask |= mask.T
    return np.where(mask, affinity, 0.0)
