"""Reading and writing track files and fitted chains."""

from ._results import chains_to_json, write_graphml, write_result
from ._tracks import read_tracks, write_tracks

__all__ = ["chains_to_json", "read_tracks", "write_graphml", "write_result", "write_tracks"]
