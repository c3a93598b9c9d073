"""Domain-free learners with the scikit-learn estimator API (no soccer imports here)."""
