"""Tables of examples: schema, I/O (CSV, Parquet, ARFF, C4.5), validation, critical rows, folds.

Domain-free: knows tables and schemas, not soccer.
"""

from soccerdecide.data.dataset import Dataset, make_provenance
from soccerdecide.data.schema import Bookkeeping, Feature, Provenance, Schema

__all__ = ["Bookkeeping", "Dataset", "Feature", "Provenance", "Schema", "make_provenance"]
