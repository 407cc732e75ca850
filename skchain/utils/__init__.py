"""Internal helpers shared by the subpackages.

The rest of skchain imports them from here, never from the private modules
below; none of them is part of the public API.
"""

from ._numerics import (
    AXIS_STATISTIC_NOISE_FLOOR,
    BLOCK_ENTRIES,
    CACHE_BLOCK_ENTRIES,
    DEPENDENT_COLUMNS_RTOL,
    GRAM_SINGULAR_VALUE_RTOL,
    NOISE_VARIANCE_FLOOR,
    OBSERVED_ROUNDING,
    RESIDUAL_ROUNDING,
    SINGULAR_VALUE_RTOL,
    blocks,
    rms_norm,
)
from ._plain import plain
from ._progress import current_stage, progress_line, stage
from ._segment_column import (
    OUTLIER,
    SEGMENT_COLUMN,
    check_segment_labels,
    feature_names_with_segment,
    split_segment_column,
    with_segment_column,
)
from ._threads import SERIAL_BELOW, serial_if_small
from ._validation import (
    check_even_columns,
    check_n_clusters,
    check_not_point_array,
    validate_rows,
    validate_trajectories,
    warn_degenerate_trajectories,
)
