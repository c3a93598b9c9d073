"""The MLP baseline of seed A's Table 2 (a 2-layer MLP on scaled inputs), savable without pickle.

scikit-learn does the learning (StandardScaler + MLPClassifier). The model file holds only numbers
(scaler mean/scale, weight matrices, biases, class values) in the versioned JSON envelope, so loading a
file from someone else never runs code, unlike a pickle. `decide_one` is the decision engine's fast
path: a plain numpy forward pass over one already-validated row.
"""

from __future__ import annotations

import numbers
from typing import Any

import numpy as np
from scipy.special import expit, softmax
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.neural_network import MLPClassifier
from sklearn.preprocessing import StandardScaler
from sklearn.utils.multiclass import check_classification_targets
from sklearn.utils.validation import check_is_fitted, validate_data

from soccerdecide.errors import ModelFileError
from soccerdecide.learn.constraints import (
    Boolean,
    InstanceOf,
    Interval,
    NoneValue,
    SequenceOf,
    from_sklearn,
    validate_params,
)

KIND = "mlp"
KIND_VERSION = 1


class MLPBaseline(ClassifierMixin, BaseEstimator):
    """Two hidden layers (ReLU), inputs standardised on the training data, Adam, early stopping.

    Parameters are checked at `fit` by `_parameter_constraints` (as the other learners'); a value
    scikit-learn's `MLPClassifier` refuses comes out as the same one-line `InvalidParameterError`.
    """

    _parameter_constraints: dict = {
        "hidden_layer_sizes": [SequenceOf(Interval(numbers.Integral, 1, None))],
        "alpha": [Interval(numbers.Real, 0.0, None)],
        "max_iter": [Interval(numbers.Integral, 1, None)],
        "early_stopping": [Boolean()],
        "random_state": [NoneValue(), Interval(numbers.Integral, 0, 2**32 - 1),
                         InstanceOf((np.random.RandomState,), "a numpy RandomState")],
    }

    def __init__(self, hidden_layer_sizes: tuple[int, ...] = (64, 32), alpha: float = 1e-4,
                 max_iter: int = 200, early_stopping: bool = True, random_state: int | None = 0) -> None:
        self.hidden_layer_sizes = hidden_layer_sizes
        self.alpha = alpha
        self.max_iter = max_iter
        self.early_stopping = early_stopping
        self.random_state = random_state

    def fit(self, X, y):
        validate_params(self)
        X, y = validate_data(self, X, y, dtype=np.float64)
        check_classification_targets(y)
        self.classes_, y_enc = np.unique(y, return_inverse=True)
        self.scaler_ = StandardScaler().fit(X)
        Xs = self.scaler_.transform(X)
        if self.classes_.size == 1:
            self.mlp_ = None
        else:
            # early stopping needs a validation split with every class; fall back on tiny data
            early = self.early_stopping and X.shape[0] >= 1000
            mlp = MLPClassifier(hidden_layer_sizes=tuple(self.hidden_layer_sizes), alpha=self.alpha,
                                max_iter=self.max_iter, early_stopping=early, random_state=self.random_state)
            try:
                self.mlp_ = mlp.fit(Xs, y_enc)
            except ValueError as exc:
                mapped = from_sklearn(exc, self)
                if mapped is None:
                    raise
                raise mapped from None
        self.n_iter_ = 0 if self.mlp_ is None else int(self.mlp_.n_iter_)
        self._compile()
        return self

    def _compile(self) -> None:
        """Flat arrays for the numpy forward pass."""
        self._mean = np.asarray(self.scaler_.mean_, dtype=np.float64)
        self._scale = np.asarray(self.scaler_.scale_, dtype=np.float64)
        self._layers = [] if self.mlp_ is None else [
            (np.asarray(W, dtype=np.float64), np.asarray(b, dtype=np.float64))
            for W, b in zip(self.mlp_.coefs_, self.mlp_.intercepts_, strict=True)]

    def _scores(self, Xs: np.ndarray) -> np.ndarray:
        h = Xs
        for i, (W, b) in enumerate(self._layers):
            h = h @ W + b
            if i < len(self._layers) - 1:
                np.maximum(h, 0.0, out=h)
        return h

    def predict_proba(self, X) -> np.ndarray:
        check_is_fitted(self)
        X = validate_data(self, X, dtype=np.float64, reset=False)
        if not self._layers:
            return np.ones((X.shape[0], 1))
        z = self._scores((X - self._mean) / self._scale)
        if z.shape[1] == 1:  # binary: one logistic output, as MLPClassifier (scipy's expit: no overflow in exp)
            p1 = expit(z[:, 0])
            return np.c_[1.0 - p1, p1]
        return softmax(z, axis=1)  # shifts by the row maximum: exp never overflows

    def predict(self, X) -> np.ndarray:
        check_is_fitted(self)
        return self.classes_[np.argmax(self.predict_proba(X), axis=1)]

    def decide_one(self, x: np.ndarray) -> int:
        """Index into `classes_` for one validated float64 row (no checks: the engine's fast path)."""
        if not self._layers:
            return 0
        z = self._scores((x - self._mean) / self._scale)
        if z.shape[0] == 1:
            return int(z[0] > 0.0)
        return int(np.argmax(z))

    def to_payload(self) -> dict[str, Any]:
        check_is_fitted(self)
        return {"params": {"hidden_layer_sizes": list(self.hidden_layer_sizes), "alpha": self.alpha,
                           "max_iter": self.max_iter, "early_stopping": self.early_stopping,
                           "random_state": self.random_state},
                "classes": [c.item() if hasattr(c, "item") else c for c in self.classes_],
                "mean": self._mean.tolist(), "scale": self._scale.tolist(),
                "layers": [{"W": W.tolist(), "b": b.tolist()} for W, b in self._layers]}

    @classmethod
    def from_payload(cls, payload: dict[str, Any], source: str = "model") -> MLPBaseline:
        from soccerdecide.modelfile import number_array

        try:
            for key in ("mean", "scale"):  # finite numbers, no true/false standing in for 1/0
                number_array(payload[key], f"model.{key}", source)
            for i, L in enumerate(payload["layers"]):
                number_array(L["W"], f"model.layers[{i}].W", source)
                number_array(L["b"], f"model.layers[{i}].b", source)
            params = dict(payload["params"])
            params["hidden_layer_sizes"] = tuple(params["hidden_layer_sizes"])
            model = cls(**params)
            model.classes_ = np.asarray(payload["classes"])
            model._mean = np.asarray(payload["mean"], dtype=np.float64)
            model._scale = np.asarray(payload["scale"], dtype=np.float64)
            model._layers = [(np.asarray(L["W"], dtype=np.float64), np.asarray(L["b"], dtype=np.float64))
                             for L in payload["layers"]]
        except ModelFileError:
            raise
        except (KeyError, TypeError, ValueError) as exc:
            raise ModelFileError(f"{source}: broken MLP model ({exc.__class__.__name__}: {exc})") from None
        n = model._mean.shape[0] if model._mean.ndim == 1 else -1
        if n < 1 or model._scale.shape != (n,):
            raise ModelFileError(f"{source}: broken MLP model (mean and scale must be lists of one length)")
        if not np.all(model._scale > 0):
            j = int(np.argmin(model._scale > 0))
            raise ModelFileError(f"{source}: broken MLP model (scale[{j}] is {model._scale[j]:g}: every input "
                                 "is divided by its scale, which must be positive)")
        prev = n
        for i, (W, b) in enumerate(model._layers):
            if W.ndim != 2 or W.shape[0] != prev or b.shape != (W.shape[1],):
                raise ModelFileError(f"{source}: broken MLP model (layer {i} has shape {W.shape})")
            prev = W.shape[1]
        k = len(model.classes_) if model.classes_.ndim == 1 else -1
        if k < 1 or len(set(map(repr, model.classes_.tolist()))) != k:
            raise ModelFileError(f"{source}: broken MLP model ('classes' must be a list of distinct labels)")
        outputs = model._layers[-1][0].shape[1] if model._layers else None
        if outputs is not None and outputs != (1 if k == 2 else k):
            raise ModelFileError(f"{source}: broken MLP model (the last layer has {outputs} outputs for {k} classes)")
        if outputs is None and k != 1:
            raise ModelFileError(f"{source}: broken MLP model (no layers, but {k} classes)")
        model.n_features_in_ = n
        model.scaler_ = None
        model.mlp_ = None
        return model
