"""Min-max normalisation fitted on training data (seed A's formula 1), clipped at apply time.

scikit-learn's MinMaxScaler(clip=True) is close, but it maps a training-constant column to
(x - min), clipped, so unseen values move it to 1; seed A's FRBCS spec wants a constant column at 0
whatever comes later (it carries no information). Hence this small transformer with the same API.
"""

from __future__ import annotations

import numpy as np
from sklearn.base import BaseEstimator, TransformerMixin
from sklearn.utils.validation import check_is_fitted, validate_data


class MinMaxNormalizer(TransformerMixin, BaseEstimator):
    """x' = (x - min) / (max - min) with min/max of the training data, clipped to [0, 1].

    Constant training columns (max == min) map to 0. NaN passes through (unknown stays unknown).
    """

    def fit(self, X, y=None):
        X = validate_data(self, X, ensure_all_finite="allow-nan", dtype=np.float64)
        self.data_min_ = np.nanmin(X, axis=0)
        self.data_max_ = np.nanmax(X, axis=0)
        self.data_range_ = self.data_max_ - self.data_min_
        self.constant_ = ~(self.data_range_ > 0)
        return self

    def transform(self, X):
        check_is_fitted(self)
        X = validate_data(self, X, ensure_all_finite="allow-nan", dtype=np.float64, reset=False)
        scale = np.where(self.constant_, 1.0, self.data_range_)
        out = np.clip((X - self.data_min_) / scale, 0.0, 1.0)
        out[:, self.constant_] = np.where(np.isnan(X[:, self.constant_]), np.nan, 0.0)
        return out


def fit_minmax(X: np.ndarray) -> MinMaxNormalizer:
    """Fit the normaliser on training rows."""
    return MinMaxNormalizer().fit(X)
