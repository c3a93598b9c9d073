"""The package's one angle module: each function keeps its range, at the edges too."""

import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from soccerdecide import angles as A

finite = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False)


@given(finite)
def test_every_function_lands_in_its_range_and_keeps_the_direction(a):
    r = A.wrap_rad(a)
    assert -math.pi <= r < math.pi and math.isclose(math.cos(r), math.cos(a), abs_tol=1e-6)
    r = A.wrap_rad_incl_pi(a)
    assert -math.pi < r <= math.pi and math.isclose(math.sin(r), math.sin(a), abs_tol=1e-6)
    d = A.wrap_deg(a)
    assert -180.0 <= d < 180.0 and math.isclose(math.cos(math.radians(d)), math.cos(math.radians(a)), abs_tol=1e-6)
    for f in (A.wrap_deg_incl_180, A.server_norm_deg):
        d = f(a)
        assert -180.0 < d <= 180.0 and math.isclose(math.sin(math.radians(d)), math.sin(math.radians(a)), abs_tol=1e-6)
    r = A.server_normalize_angle(a)
    assert -math.pi <= r <= math.pi and math.isclose(math.cos(r), math.cos(a), abs_tol=1e-6)


@given(st.lists(finite, min_size=1, max_size=20))
def test_the_array_forms_agree_with_the_scalar_ones(values):
    x = np.array(values)
    assert np.array_equal(A.wrap_deg(x), [A.wrap_deg(v) for v in values])
    assert np.array_equal(A.wrap_rad(x), [A.wrap_rad(v) for v in values])
    assert np.array_equal(A.wrap_deg_incl_180_array(x), [A.wrap_deg_incl_180(v) for v in values])
    out = A.server_norm_deg_array(x)
    assert np.allclose(out, [A.server_norm_deg(v) for v in values], atol=1e-9) and (out > -180.0).all()


def test_the_edges_fall_where_each_name_says():
    assert A.wrap_deg(180.0) == -180.0 and A.wrap_deg(-180.0) == -180.0
    assert A.wrap_deg_incl_180(-180.0) == 180.0 and A.wrap_deg_incl_180(180.0 + 2e-14) == 180.0
    assert A.server_norm_deg(-180.0) == 180.0 and A.server_norm_deg(540.0) == 180.0
    assert A.wrap_rad(math.pi) == -math.pi and A.wrap_rad_incl_pi(-math.pi) == math.pi
    assert A.wrap_rad_incl_pi(math.pi + 1e-16) == math.pi
    assert A.server_normalize_angle(math.pi) == math.pi and A.server_normalize_angle(-math.pi) == -math.pi
