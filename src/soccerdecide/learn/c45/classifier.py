"""`C45Classifier`: Quinlan's C4.5 Release 8 decision tree as a scikit-learn estimator.

One fit grows the unpruned tree (`tree_unpruned_`) and prunes a copy (`tree_pruned_`), as the C
program reports both; `tree_` is the one `predict` uses (the pruned tree unless `prune=False`).

Inputs: numeric arrays, or pandas DataFrames. Discrete attributes are the columns named in
`discrete_features` plus, for DataFrames, every categorical / string / object / bool column; their
values become multiway branches (value order: `categories`, else the pandas categories, else sorted
unique values). NaN (or None) is an unknown value, handled as C4.5 does (fractional cases).
"""

from __future__ import annotations

import numbers
from pathlib import Path
from typing import Any

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.utils.multiclass import check_classification_targets
from sklearn.utils.validation import check_is_fitted, column_or_1d, validate_data

from soccerdecide.errors import DataError
from soccerdecide.learn.c45.classify import FlatTree, predict_proba
from soccerdecide.learn.c45.export import c_g, plot_tree, print_tree, tree_text
from soccerdecide.learn.c45.prune import prune_tree
from soccerdecide.learn.c45.tree import Attribute, C45Tree, GrowOptions, grow_tree
from soccerdecide.learn.case_weights import check_sample_weight, class_weight_factors
from soccerdecide.learn.constraints import (
    Boolean,
    InstanceOf,
    Interval,
    NoneValue,
    StrOptions,
    validate_params,
)


def _is_dataframe(X: Any) -> bool:
    return hasattr(X, "columns") and hasattr(X, "dtypes") and hasattr(X, "iloc")


def _display(value: Any) -> str:
    if isinstance(value, (float, np.floating)):
        return c_g(float(value))
    if isinstance(value, (bool, np.bool_)):
        return str(bool(value))
    if isinstance(value, (numbers.Integral, np.integer)):
        return str(int(value))
    return str(value)


def _is_missing(v: Any) -> bool:
    if v is None:
        return True
    try:
        return bool(v != v)
    except Exception:  # noqa: BLE001 - objects without comparison are not missing
        return False


def _n_rows(X: Any) -> int:
    shape = getattr(X, "shape", None)
    if shape is not None and len(shape) >= 1:
        return int(shape[0])
    try:
        return len(X)
    except TypeError:  # array-likes with only __array__
        return int(np.asarray(X).shape[0])


def _keep_rows(X: Any, y: Any, w: np.ndarray, keep: np.ndarray):
    """X, y and w without the rows where `keep` is False (zero weight = the row is not there)."""
    if keep.all():
        return X, y, w
    X = X.iloc[np.flatnonzero(keep)] if _is_dataframe(X) else np.asarray(X)[keep]
    y = y.iloc[np.flatnonzero(keep)] if hasattr(y, "iloc") else np.asarray(y)[keep]
    return X, y, w[keep]


class C45Classifier(ClassifierMixin, BaseEstimator):
    """C4.5 Release 8 decision tree.

    Parameters
    ----------
    min_objs : int, default=2
        MINOBJS (`-m`): a test needs two outcomes with at least this many (weighted) cases.
    cf : float, default=0.25
        Pruning confidence (`-c 25` is 0.25), in (0, 1].
    subset : bool, default=False
        Value-subset tests for discrete attributes with more than two values (`-s`).
    gain_ratio : bool, default=True
        Choose tests by gain ratio (False: plain gain, `-g`).
    prune : bool, default=True
        Predict with the pruned tree (False: the unpruned one). Both are always built.
    discrete_features : None, list of column indices or names, or boolean mask
        Columns to treat as discrete, in addition to a DataFrame's categorical/string/bool columns.
    categories : None or dict {column index or name: list of values}
        Declared values of discrete columns, in branch order (values absent from the training
        data still get an empty `(0.0)` branch, as C4.5 does for declared values).
    classes : None or list
        All class labels in order (C4.5's names-file order; ties go to the earliest class).
        Default: the sorted unique labels of `y`.
    class_weight : None, "balanced" or dict {label: weight}
        Multiplies the case weights of each class ("balanced": total weight / (classes · class
        weight)). Combined with `fit(..., sample_weight=...)`, these are the initial case weights
        of R8's fractional-case machinery (R8 starts every case at 1).

    Attributes
    ----------
    classes_, n_features_in_, feature_names_in_ (DataFrames) : as in scikit-learn.
    tree_, tree_pruned_, tree_unpruned_ : C45Tree; pruning_changed_ : bool.
    feature_importances_ : (n_features,) gain-ratio importances of `tree_` (sum 1, or all 0 for a leaf).
    attributes_, feature_is_discrete_, category_values_ : how each column is read.
    """

    _parameter_constraints: dict = {
        "min_objs": [Interval(numbers.Integral, 1, None, closed="left")],
        "cf": [Interval(numbers.Real, 0.00001, 1.0, closed="both")],
        "subset": [Boolean()],
        "gain_ratio": [Boolean()],
        "prune": [Boolean()],
        "discrete_features": [NoneValue(), InstanceOf((list, tuple, np.ndarray),
                                                      "a list of column indices or names, or a boolean mask")],
        "categories": [NoneValue(), InstanceOf((dict,), "a dict {column: [values]}")],
        "classes": [NoneValue(), InstanceOf((list, tuple, np.ndarray), "a list of class labels")],
        "class_weight": [NoneValue(), StrOptions(("balanced",)), InstanceOf((dict,), "a dict {label: weight}")],
    }

    def __init__(self, min_objs: int = 2, cf: float = 0.25, subset: bool = False, gain_ratio: bool = True,
                 prune: bool = True, discrete_features=None, categories=None, classes=None,
                 class_weight=None) -> None:
        self.min_objs = min_objs
        self.cf = cf
        self.subset = subset
        self.gain_ratio = gain_ratio
        self.prune = prune
        self.discrete_features = discrete_features
        self.categories = categories
        self.classes = classes
        self.class_weight = class_weight

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        tags.input_tags.allow_nan = True
        return tags

    # -- input encoding --------------------------------------------------------------------------
    def _declared_discrete(self, names: list[str], n_features: int) -> set[int]:
        spec = self.discrete_features
        if spec is None:
            return set()
        arr = np.asarray(spec)
        if arr.dtype == bool:
            if arr.shape != (n_features,):
                raise ValueError(f"discrete_features mask has {arr.size} entries, X has {n_features} columns")
            return set(np.flatnonzero(arr).tolist())
        out = set()
        for item in list(spec):
            if isinstance(item, (numbers.Integral, np.integer)) and not isinstance(item, bool):
                if not 0 <= int(item) < n_features:
                    raise ValueError(f"discrete_features index {item} is out of range 0..{n_features - 1}")
                out.add(int(item))
            elif str(item) in names:
                out.add(names.index(str(item)))
            else:
                raise ValueError(f"discrete_features names unknown column {item!r}")
        return out

    def _declared_categories(self, j: int, name: str):
        cats = self.categories
        if not cats:
            return None
        for key in (j, name):
            if key in cats:
                return list(cats[key])
        return None

    def _encode_fit(self, X) -> np.ndarray:
        """Validate X at fit, decide the attributes, return the internal matrix."""
        if _is_dataframe(X):
            validate_data(self, X, skip_check_array=True, reset=True)
            names = [str(c) for c in X.columns]
            n, f = X.shape
            if n == 0:
                raise ValueError(f"Found array with 0 sample(s) (shape={X.shape}) while a minimum of 1 is required.")
            declared = self._declared_discrete(names, f)
            self.feature_is_discrete_ = np.zeros(f, dtype=bool)
            self.category_values_ = [None] * f
            for j, col in enumerate(X.columns):
                dtype = X[col].dtype
                is_cat = str(dtype) == "category"
                textual = is_cat or dtype.kind in "OSUb" or str(dtype).startswith("string")
                if j in declared or textual:
                    self.feature_is_discrete_[j] = True
                    values = self._declared_categories(j, names[j])
                    if values is None:
                        if is_cat:
                            values = list(X[col].cat.categories)
                        else:
                            present = [v for v in X[col].tolist() if not _is_missing(v)]
                            values = sorted(set(present), key=lambda v: (str(type(v)), v) if isinstance(
                                v, (numbers.Number, str)) else (str(type(v)), str(v)))
                    self.category_values_[j] = values
            self._set_attributes(names)
            return self._encode_frame(X, strict=True)
        X = validate_data(self, X, dtype=np.float64, ensure_all_finite="allow-nan", reset=True)
        n, f = X.shape
        names = [str(c) for c in getattr(self, "feature_names_in_", [f"x{j}" for j in range(f)])]
        declared = self._declared_discrete(names, f)
        self.feature_is_discrete_ = np.zeros(f, dtype=bool)
        self.category_values_ = [None] * f
        for j in sorted(declared):
            self.feature_is_discrete_[j] = True
            values = self._declared_categories(j, names[j])
            if values is None:
                col = X[:, j]
                values = np.unique(col[~np.isnan(col)]).tolist()
            self.category_values_[j] = [float(v) for v in values]
        self._set_attributes(names)
        return self._encode_array(X, strict=True)

    def _set_attributes(self, names: list[str]) -> None:
        attrs = []
        self._code_maps = []
        for j, name in enumerate(names):
            if self.feature_is_discrete_[j]:
                values = self.category_values_[j]
                if len(values) == 0:
                    values = self.category_values_[j] = []
                attrs.append(Attribute(name, "discrete", tuple(_display(v) for v in values)))
                self._code_maps.append({v: i + 1 for i, v in enumerate(values)})
            else:
                attrs.append(Attribute(name, "continuous"))
                self._code_maps.append(None)
        self.attributes_ = attrs

    def _map_codes(self, values, j: int, strict: bool) -> np.ndarray:
        cmap = self._code_maps[j]
        out = np.zeros(len(values))
        for i, v in enumerate(values):
            if _is_missing(v):
                continue
            code = cmap.get(v)
            if code is None and isinstance(v, (numbers.Number, np.number)) and not isinstance(v, bool):
                code = cmap.get(float(v))
            if code is None:
                if strict:
                    raise DataError(f"value {v!r} is not among the declared values "
                                    f"{[str(c) for c in cmap]}", row=i, column=self.attributes_[j].name)
                continue  # unseen value at predict time: C4.5 sends it down every branch
            out[i] = code
        return out

    def _encode_frame(self, X, strict: bool) -> np.ndarray:
        n = X.shape[0]
        Z = np.empty((n, len(self.attributes_)))
        for j, col in enumerate(X.columns):
            if self.feature_is_discrete_[j]:
                Z[:, j] = self._map_codes(X[col].tolist(), j, strict)
            else:
                try:
                    vals = np.asarray(X[col].astype("float64"), dtype=np.float64)
                except (TypeError, ValueError):
                    raise DataError("column holds values that are not numbers; declare it in discrete_features "
                                    "or give it a categorical dtype", column=str(col)) from None
                if np.isinf(vals).any():
                    raise DataError(f"infinite value at row {int(np.flatnonzero(np.isinf(vals))[0])}",
                                    column=str(col))
                Z[:, j] = vals
        return Z

    def _encode_array(self, X: np.ndarray, strict: bool) -> np.ndarray:
        if not self.feature_is_discrete_.any():
            return X
        Z = np.array(X, dtype=np.float64, copy=True)
        for j in np.flatnonzero(self.feature_is_discrete_):
            Z[:, j] = self._map_codes(X[:, j].tolist(), int(j), strict)
        return Z

    def _encode(self, X) -> np.ndarray:
        check_is_fitted(self, "tree_")
        if _is_dataframe(X) and self.input_kind_ == "dataframe":
            validate_data(self, X, skip_check_array=True, reset=False)
            return self._encode_frame(X, strict=False)
        X = validate_data(self, X, dtype=np.float64, ensure_all_finite="allow-nan", reset=False)
        return self._encode_array(X, strict=False)

    # -- fit / predict ----------------------------------------------------------------------------
    def _encode_y(self, y) -> np.ndarray:
        if y is None:
            raise ValueError(f"This {type(self).__name__} estimator requires y to be passed, but the target y is None.")
        y = column_or_1d(y, warn=True)
        import pandas as pd

        missing = np.flatnonzero(np.asarray(pd.isna(y))).tolist() if y.dtype.kind in "fcOSUM" else []
        if missing:
            more = f" (and {len(missing) - 1} more rows)" if len(missing) > 1 else ""
            raise DataError(f"label y is NaN/None at row {missing[0]}{more}: every case needs a class")
        check_classification_targets(y)
        if self.classes is not None:
            classes = np.asarray(list(self.classes))
            index = {c: i for i, c in enumerate(classes.tolist())}
            codes = np.empty(len(y), dtype=np.int64)
            for i, v in enumerate(y.tolist()):
                if v not in index:
                    raise DataError(f"label {v!r} at row {i} is not in classes {classes.tolist()}")
                codes[i] = index[v]
            self.classes_ = classes
            return codes
        self.classes_, codes = np.unique(y, return_inverse=True)
        return codes.astype(np.int64)

    def fit(self, X, y, sample_weight=None):
        """Grow the tree from (X, y) and prune a copy of it.

        `sample_weight` (n,) non-negative: initial case weights (a weight of k counts a case k
        times; rows of weight 0 are left out), multiplied by `class_weight`. Weights that sum to
        less than the number of rows with a weight (AdaBoost's sum to 1) are relative: they are
        rescaled to average 1, so that `min_objs` and MinSplit still count cases.
        """
        validate_params(self)
        self.input_kind_ = "dataframe" if _is_dataframe(X) else "array"
        if y is None:
            self._encode_y(y)
        weights = None
        if sample_weight is not None:
            weights = check_sample_weight(sample_weight, _n_rows(X))
            X, y, weights = _keep_rows(X, y, weights, weights > 0)
        Z = self._encode_fit(X)
        codes = self._encode_y(y)
        if len(codes) != Z.shape[0]:
            raise ValueError(f"X has {Z.shape[0]} rows but y has {len(codes)}")
        if self.class_weight is not None:
            base = np.ones(len(codes)) if weights is None else weights
            weights = base * class_weight_factors(self.class_weight, self.classes_, codes, base)[codes]
            keep = weights > 0
            if not keep.any():
                raise DataError("sample weights are all zero after class_weight: at least one row needs a "
                                "non-zero weight")
            Z, codes, weights = Z[keep], codes[keep], weights[keep]
        if weights is not None and float(weights.sum()) < len(weights):
            # Relative weights (AdaBoost's sum to 1): rescaled to average 1, so that MINOBJS and
            # MinSplit still count cases. Weights summing to at least the rows count as given.
            weights = weights * (len(weights) / float(weights.sum()))
        class_names = [_display(c) for c in self.classes_]
        opts = GrowOptions(min_objs=int(self.min_objs), subset=bool(self.subset), gain_ratio=bool(self.gain_ratio))
        self.tree_unpruned_ = grow_tree(Z, codes, self.attributes_, class_names, opts, weights)
        self.tree_pruned_, self.pruning_changed_ = prune_tree(self.tree_unpruned_, Z, codes, float(self.cf),
                                                              subset=bool(self.subset), weights=weights)
        self._finish()
        return self

    def to_rules(self, X, y, *, cf: float = 0.25, redundancy: float = 1.0, significance: float | None = None,
                 anneal: bool = False):
        """The rule set R8's c4.5rules makes from the unpruned tree and the training cases (X, y).

        Paths to leaves become rules whose conditions are pruned with the pessimistic estimate at
        confidence `cf` (`-c`), optionally Fisher's test at `significance` (`-F`, a fraction);
        rule subsets are sifted by MDL (`redundancy` is `-r`; `anneal` is `-a`), ordered, given a
        default class, and rules that do more harm than good on (X, y) are dropped, as the C
        program does before it saves the rule set. Returns a `C45Rules` (`.text()`, `.predict`).
        """
        from soccerdecide.learn.c45.rules import C45Rules, RuleBuilder, RuleOptions, interpret

        check_is_fitted(self, "tree_")
        Z = self._encode(X)
        labels = column_or_1d(np.asarray(y, dtype=object) if not hasattr(y, "dtype") else y)
        index = {c: i for i, c in enumerate(self.classes_.tolist())}
        try:
            codes = np.asarray([index[v] for v in labels.tolist()], dtype=np.int64)
        except KeyError as exc:
            raise DataError(f"label {exc.args[0]!r} is not among the model's classes {self.classes_.tolist()}") from None
        if len(codes) != Z.shape[0]:
            raise DataError(f"X has {Z.shape[0]} rows but y has {len(codes)}")
        opts = RuleOptions(cf=float(cf), redundancy=float(redundancy), sig_threshold=significance, anneal=anneal)
        builder = RuleBuilder(Z, codes, self.attributes_, self._tree_class_names(), opts)
        ruleset = builder.ruleset_from_tree(self.tree_unpruned_.root)
        interpret(ruleset, Z, codes, delete_rules=True, cm_info=False, arrow=False)
        return C45Rules(ruleset, self)

    # -- for the c4.5 program's own drivers (windowing grows the trees itself) ---------------------
    def _prepare(self, X, y) -> np.ndarray:
        """Validate and encode (X, y) as `fit` does, without growing; returns the internal matrix."""
        validate_params(self)
        self.input_kind_ = "dataframe" if _is_dataframe(X) else "array"
        Z = self._encode_fit(X)
        self._encode_y(y)
        return Z

    def _tree_class_names(self) -> list[str]:
        return [_display(c) for c in self.classes_]

    def _install_trees(self, unpruned, pruned, changed: bool) -> None:
        """Make grown trees (nodes) this model's trees, as `fit` would have."""
        names = self._tree_class_names()
        self.tree_unpruned_ = C45Tree(unpruned, list(self.attributes_), names)
        self.tree_pruned_ = C45Tree(pruned, list(self.attributes_), names)
        self.pruning_changed_ = bool(changed)
        self._finish()

    @property
    def feature_importances_(self) -> np.ndarray:
        """Gain-ratio importances of `tree_`: per attribute, the sum over its tests of
        (cases at the node / cases at the root) x the test's gain ratio (its gain with
        gain_ratio=False), normalised to sum to 1 (all zeros when the tree is a single leaf)."""
        check_is_fitted(self, "tree_")
        imp = np.zeros(len(self.attributes_))
        root = self.tree_.root
        for node in root.iter_nodes():
            if not node.is_leaf and root.items > 0:
                imp[node.attribute] += node.items / root.items * max(node.worth, 0.0)
        total = imp.sum()
        return imp / total if total > 0 else imp

    def get_depth(self, tree: str = "default") -> int:
        """Depth of the tree (a single leaf has depth 0), as scikit-learn's trees count it."""
        return self._named(tree).root.depth()

    def get_n_leaves(self, tree: str = "default") -> int:
        """Number of leaves of the tree (empty `(0.0)` branches count: C4.5 prints them)."""
        return self._named(tree).root.n_leaves()

    def _finish(self) -> None:
        """Derived state: which tree predicts, and the flat compiled trees."""
        self.tree_ = self.tree_pruned_ if self.prune else self.tree_unpruned_
        max_code = max([len(a.values) for a in self.attributes_ if a.is_discrete] or [0])
        self._max_code = max_code
        self._flat = FlatTree(self.tree_.root, len(self.classes_), max_code)
        self._flat_unpruned = FlatTree(self.tree_unpruned_.root, len(self.classes_), max_code)
        self._class_list = self.classes_.tolist()
        self._fast_maps = [None if m is None else {float(k) if isinstance(k, (int, float)) else k: v
                                                   for k, v in m.items()} for m in self._code_maps]
        self._any_discrete = bool(self.feature_is_discrete_.any())

    def _flat_for(self, tree: str) -> FlatTree:
        if tree == "pruned":
            return self._flat if self.prune else FlatTree(self.tree_pruned_.root, len(self.classes_), self._max_code)
        if tree == "unpruned":
            return self._flat_unpruned
        if tree == "default":
            return self._flat
        raise ValueError(f"tree must be 'default', 'pruned' or 'unpruned', got {tree!r}")

    def predict_proba(self, X, tree: str = "default") -> np.ndarray:
        """Class probabilities: the leaf class distributions, unknowns routed fractionally."""
        Z = self._encode(X)
        return predict_proba(self._flat_for(tree), Z)

    def predict(self, X, tree: str = "default") -> np.ndarray:
        """C4.5's Category(): the class with the largest summed weight (first class on ties)."""
        Z = self._encode(X)
        return self.classes_[np.argmax(self._flat_for(tree).class_sums(Z), axis=1)]

    def predict_codes(self, Z: np.ndarray, tree: str = "default") -> np.ndarray:
        """Class indices for an already encoded matrix (internal encoding; no validation)."""
        return np.argmax(self._flat_for(tree).class_sums(Z), axis=1)

    def decide_index(self, x) -> int:
        """Decision-engine fast path: the class index (into `classes_`) of one case, no validation.

        `x` is a sequence of numbers in column order. Discrete columns take the values seen at fit
        (numeric arrays) or the category values (DataFrames); unseen values and NaN are unknown and
        routed fractionally, as C4.5 does.
        """
        if self._any_discrete:
            row = list(x)
            for j, m in enumerate(self._fast_maps):
                if m is not None:
                    v = row[j]
                    row[j] = m.get(v, 0) if not _is_missing(v) else 0
            return self._flat.decide_one(row)
        return self._flat.decide_one(x.tolist() if hasattr(x, "tolist") else x)

    def decide_one(self, x) -> Any:
        """The class label of one case via the fast path (see `decide_index`)."""
        return self._class_list[self.decide_index(x)]

    # -- showing and saving -----------------------------------------------------------------------
    def _named(self, tree: str, feature_names=None, class_names=None) -> C45Tree:
        check_is_fitted(self, "tree_")
        t = {"pruned": self.tree_pruned_, "unpruned": self.tree_unpruned_, "default": self.tree_}.get(tree)
        if t is None:
            raise ValueError(f"tree must be 'default', 'pruned' or 'unpruned', got {tree!r}")
        if feature_names is not None:
            if len(feature_names) != len(t.attributes):
                raise ValueError(f"feature_names has {len(feature_names)} names, the model has {len(t.attributes)}")
            attrs = [Attribute(str(n), a.kind, a.values) for n, a in zip(feature_names, t.attributes, strict=True)]
        else:
            attrs = t.attributes
        if class_names is not None:
            if len(class_names) != len(t.class_names):
                raise ValueError(f"class_names has {len(class_names)} names, the model has {len(t.class_names)}")
            classes = [str(c) for c in class_names]
        else:
            classes = t.class_names
        return C45Tree(t.root, attrs, classes)

    def export_text(self, tree: str = "default", feature_names=None, class_names=None) -> str:
        """The tree exactly as C4.5 prints it (leaves first, `|   ` indentation, `[S1]` subtrees)."""
        return tree_text(self._named(tree, feature_names, class_names))

    def print_tree(self, tree: str = "default") -> str:
        """R8 PrintTree() output, with its "Decision Tree:" heading and blank lines."""
        return print_tree(self._named(tree))

    def plot(self, tree: str = "default", ax=None, fontsize: float = 8.0):
        """Draw the tree with matplotlib; returns the Axes."""
        return plot_tree(self._named(tree), ax=ax, fontsize=fontsize)

    def save(self, path: str | Path, domain: str | None = None) -> Path:
        """Write the model as a versioned JSON model file (kind "c45")."""
        from soccerdecide.learn.c45.export import save_model

        return save_model(self, path, domain=domain)

    @classmethod
    def load(cls, path: str | Path) -> C45Classifier:
        """Read a model file written by `save` (validated; errors name the file)."""
        from soccerdecide.learn.c45.export import load_model

        return load_model(path)
