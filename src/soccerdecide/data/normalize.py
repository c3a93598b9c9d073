"""Min-max normalisation fitted on training data (seed A's formula 1), clipped at apply time.

A thin, documented use of scikit-learn's MinMaxScaler: constant columns map to 0 (its data range of
0 is treated as 1), and values beyond the training range are clipped to [0, 1].
"""

from __future__ import annotations

import numpy as np
from sklearn.preprocessing import MinMaxScaler


def fit_minmax(X: np.ndarray) -> MinMaxScaler:
    """Fit x' = (x - min) / (max - min) on training rows; transform() clips to [0, 1]."""
    return MinMaxScaler(feature_range=(0.0, 1.0), clip=True).fit(np.asarray(X, dtype=np.float64))
