import numpy as np
import pytest

from soccerdecide.data import Bookkeeping, Dataset, Feature, Schema, make_provenance


def seed_a_schema(bookkeeping: bool = True) -> Schema:
    """A schema shaped like seed A's Figure 3 (a subset of columns is enough for I/O tests)."""
    return Schema(
        features=(Feature("distance_to_ball", "m"), Feature("theta_to_ball", "deg"),
                  Feature("side", kind="discrete", values=("left", "right"))),
        label="current_skill",
        classes=("0", "1", "2"),
        class_names=("FORWARD_WALK", "TURN_LEFT", "TURN_RIGHT"),
        bookkeeping=(Bookkeeping("episode"), Bookkeeping("time_s", "float", "s"),
                     Bookkeeping("operator", "str")) if bookkeeping else (),
        name="demo",
    )


@pytest.fixture
def schema() -> Schema:
    return seed_a_schema()


def make_dataset(n: int = 40, seed: int = 0, bookkeeping: bool = True) -> Dataset:
    rng = np.random.default_rng(seed)
    X = np.c_[rng.uniform(0, 10, n), rng.uniform(-180, 180, n), rng.integers(0, 2, n)]
    meta = {"episode": np.repeat(np.arange(4), n // 4 + 1)[:n], "time_s": np.arange(n) * 0.02,
            "operator": np.array(["expert (simulated)"] * n, dtype=object)} if bookkeeping else {}
    return Dataset(X, rng.integers(0, 3, n), seed_a_schema(bookkeeping), meta,
                   make_provenance("unit test", seed=seed, world="none"))


@pytest.fixture
def dataset() -> Dataset:
    return make_dataset()
