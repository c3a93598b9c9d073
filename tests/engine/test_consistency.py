"""Hold k and period p: decisions that behave like chosen actions (property tests)."""

import pytest
from hypothesis import given
from hypothesis import strategies as st

from soccerdecide.engine.consistency import Consistency, DecisionFilter, filtered
from soccerdecide.errors import SoccerdecideError

answers = st.lists(st.integers(min_value=0, max_value=5), min_size=1, max_size=300)


@given(answers)
def test_hold_1_period_1_is_the_per_cycle_engine(stream):
    assert filtered(stream, Consistency()) == stream


@given(st.lists(st.integers(min_value=0, max_value=5), min_size=2, max_size=300))
def test_a_decision_that_flips_every_cycle_never_switches_with_hold_2(stream):
    flips = [a for a, b in zip(stream, stream[1:], strict=False) if a != b]
    # make the stream flip on every cycle: alternate its first value with anything else
    first = stream[0]
    other = next((v for v in flips if v != first), (first + 1) % 6)
    alternating = [first if i % 2 == 0 else other for i in range(len(stream))]
    assert set(filtered(alternating, Consistency(hold=2))) == {first}


@given(answers, st.integers(min_value=1, max_value=6))
def test_with_hold_k_a_switch_needs_k_wins_in_a_row(stream, k):
    out = filtered(stream, Consistency(hold=k))
    assert out[0] == stream[0]  # the first answer is taken at once
    for i in range(1, len(out)):
        if out[i] != out[i - 1]:  # a switch at i: the k answers up to i all said the new decision
            assert i + 1 >= k and all(a == out[i] for a in stream[i - k + 1:i + 1])


@given(answers, st.integers(min_value=1, max_value=30))
def test_period_p_consults_only_every_p_steps(stream, p):
    f = Consistency(period=p).new_filter()
    asked = []

    def decide(x):
        asked.append(x)
        return stream[x]

    out = [f.step(lambda i=i: i, decide) for i in range(len(stream))]
    assert asked == list(range(0, len(stream), p))  # the features are not even computed in between
    assert f.consultations == len(asked)
    assert out == [stream[(i // p) * p] for i in range(len(stream))]


def test_reset_forgets_the_current_decision():
    f = DecisionFilter(Consistency(hold=3))
    assert [f.offer(a) for a in (2, 4, 4)] == [2, 2, 2]
    f.reset()
    assert f.offer(4) == 4  # a new episode: the first answer is taken at once


@pytest.mark.parametrize("bad", [0, -1, 1.5, True, "3"])
def test_bad_options_are_one_line(bad):
    with pytest.raises(SoccerdecideError, match=r"^engine hold must be a whole number >= 1 \(got "):
        Consistency(hold=bad)
    with pytest.raises(SoccerdecideError, match=r"^engine period must be a whole number >= 1 \(got "):
        Consistency(period=bad)


def test_config_round_trip_and_text():
    c = Consistency(hold=5, period=10)
    assert Consistency.from_dict(c.as_dict()) == c and c.as_dict() == {"hold": 5, "period": 10}
    assert c.describe() == "hold 5, period 10" and Consistency().describe() == "per cycle (hold 1, period 1)"
