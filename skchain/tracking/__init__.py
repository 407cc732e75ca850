"""Feature tracks from videos (needs OpenCV: ``pip install 'skchain[tracking]'``)."""

from ._klt import read_video, track_features

__all__ = ["read_video", "track_features"]
