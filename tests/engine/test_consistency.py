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


# ---- confirm c: a pending answer is re-examined after c steps instead of p -------------------------------
holds = st.integers(min_value=1, max_value=5)
periods = st.integers(min_value=1, max_value=30)


@given(answers, holds, periods)
def test_confirm_equal_to_the_period_is_the_hold_and_period_filter(stream, k, p):
    assert filtered(stream, Consistency(hold=k, period=p, confirm=p)) == filtered(stream, Consistency(k, p))
    assert Consistency(k, p, p) == Consistency(k, p) and Consistency(k, p).confirm == p


@given(answers, periods, st.data())
def test_with_hold_1_confirm_changes_nothing(stream, p, data):
    c = data.draw(st.integers(min_value=1, max_value=p))
    assert filtered(stream, Consistency(hold=1, period=p, confirm=c)) == filtered(stream, Consistency(period=p))


@given(answers)
def test_period_1_with_confirm_1_is_still_the_per_cycle_engine(stream):
    assert filtered(stream, Consistency(hold=1, period=1, confirm=1)) == stream


@given(answers, holds, periods, st.data())
def test_confirm_keeps_the_period_between_switches_and_k_wins_per_switch(stream, k, p, data):
    """After a switch the new decision stands for at least p steps (the period's stability), and every
    switch is backed by k consultations in a row that all gave the new answer."""
    c = data.draw(st.integers(min_value=1, max_value=p))
    f = Consistency(hold=k, period=p, confirm=c).new_filter()
    asked: list[int] = []
    out = [f.step(lambda i=i: i, lambda i: (asked.append(i), stream[i])[1]) for i in range(len(stream))]
    switches = [i for i in range(1, len(out)) if out[i] != out[i - 1]]
    for a, b in zip(switches, switches[1:], strict=False):
        assert b - a >= p
    for s in switches:
        last_k = [i for i in asked if i <= s][-k:]
        assert len(last_k) == k and all(stream[i] == out[s] for i in last_k)


@given(holds, periods, st.data())
def test_confirm_shortens_the_reaction_to_a_lasting_change(k, p, data):
    """A lasting change of the model's answer at step t is taken by t + p - 1 + (k - 1) * c: the first
    consultation that sees it comes within p steps, the k - 1 confirmations c steps apart."""
    c = data.draw(st.integers(min_value=1, max_value=p))
    t = data.draw(st.integers(min_value=1, max_value=3 * p))
    stream = [0] * t + [1] * (t + p * (k + 2))
    out = filtered(stream, Consistency(hold=k, period=p, confirm=c))
    first = out.index(1)
    assert first <= t + p - 1 + (k - 1) * c
    assert first >= t + (k - 1) * c  # and never before k consultations c apart could have seen it


def test_confirm_schedule_and_config():
    # hold 2, period 10, confirm 3: consulted at 0, 10, 20 (pending) -> 23 (confirmed), then 33, ...
    stream = [0] * 15 + [1] * 30
    f = Consistency(hold=2, period=10, confirm=3).new_filter()
    asked: list[int] = []
    out = [f.step(lambda i=i: i, lambda i: (asked.append(i), stream[i])[1]) for i in range(len(stream))]
    assert asked == [0, 10, 20, 23, 33, 43]
    assert out.index(1) == 23
    c = Consistency(hold=2, period=25, confirm=5)
    assert c.as_dict() == {"hold": 2, "period": 25, "confirm": 5} and Consistency.from_dict(c.as_dict()) == c
    assert Consistency(2, 25).as_dict() == {"hold": 2, "period": 25}  # older configs keep their shape
    assert c.describe() == "hold 2, period 25, confirm 5" and c.confirms_sooner
    assert not Consistency(1, 25, 5).confirms_sooner


@pytest.mark.parametrize("bad", [0, -1, 11, 1.5, True, "3"])
def test_bad_confirm_is_one_line(bad):
    with pytest.raises(SoccerdecideError, match=r"^engine confirm must be a whole number from 1 to the period \(10\) \(got "):
        Consistency(hold=2, period=10, confirm=bad)


def _hold_and_period_reference(answers: list[int], k: int, p: int) -> list[int]:
    """The hold-and-period filter as specified before confirm existed: consult on steps 0, p, 2p, ...;
    a new answer replaces the decision after k consecutive consultations that all gave it."""
    current, candidate, wins, out = -1, -1, 0, []
    for i, a in enumerate(answers):
        if current < 0 or i % p == 0:
            if current < 0 or a == current:
                current = a if current < 0 else current
                candidate, wins = -1, 0
            else:
                candidate, wins = (a, wins + 1) if a == candidate else (a, 1)
                if wins >= k:
                    current, candidate, wins = a, -1, 0
        out.append(current)
    return out


@given(answers, holds, periods)
def test_the_default_confirm_gives_the_hold_and_period_filter_as_specified(stream, k, p):
    """Without a confirm (or with confirm = period) every earlier engine decides exactly as before."""
    assert filtered(stream, Consistency(hold=k, period=p)) == _hold_and_period_reference(stream, k, p)
