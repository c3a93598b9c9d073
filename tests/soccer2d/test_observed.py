"""The observed labeller (issue 11, way (c)): labels from what the player did next.

* Against known decisions: a game in the embedded simulator where both teams' ball-holder choices
  are recorded (the scheme team and the base team), labelled from its log, with and without .rcl.
* On the real HELIOS log: every kick accounted for, hand-checked situations.
* Edge cases on small hand-built logs with exact ball physics: passes of each side, goal, ball out
  (kick out under pressure or not), goalie catch, two kicks in one cycle, the log ending, no .rcl.
"""

from __future__ import annotations

import math
from collections import Counter

import pytest

from soccerdecide.soccer2d.labels.examples import read_examples
from soccerdecide.soccer2d.labels.observed import ObservedLabeller, ObservedStats, label_observed
from soccerdecide.soccer2d.labels.observed_check import agreement, play_recorded
from soccerdecide.soccer2d.labels.replay import Replay
from soccerdecide.soccer2d.server.logs.rcg import PlayerShow, RcgLog, Show
from soccerdecide.soccer2d.server.logs.rcl import RclEntry
from soccerdecide.soccer2d.team.actions import Action
from tests.shared_paths import SHARED

HELIOS = SHARED / "rcss2d" / "helios_vs_helios_ulg6_first500.rcg.gz"
PASSES = ("DIRECT_PASS_ATTACK", "THROUGH_PASS", "LEADING_PASS", "DIRECT_PASS_BUILDUP", "BACK_PASS",
          "FORWARD_PASS", "CROSS", "SWITCH_WING")
GROUPS = {"pass": PASSES, "dribble": ("DRIBBLE", "OUTPLAY_OPPONENT")}
DECAY = 0.94
RATE = 0.027  # kick_power_rate: a ball right in front of the body (dist 0, angle 0) gets power x RATE


# ---------------------------------------------------------------------- hand-built logs

class Scene:
    """A tiny game log with exact ball physics: place players, kick, step; then `replay()`.

    Kicks are written to the rcl as `(kick POWER DIR)` for a ball placed right in front of the
    kicker's body (so power = acceleration / kick_power_rate), and counted in the show counters.
    """

    def __init__(self, players: dict[tuple[str, int], tuple[float, float]], ball: tuple[float, float],
                 body: dict[tuple[str, int], float] | None = None) -> None:
        self.pos = {k: list(v) for k, v in players.items()}
        for side in ("l", "r"):  # everyone else far from the action, on his own half's touch line
            for u in range(1, 12):
                x = -3.0 * u if side == "l" else 3.0 * u
                self.pos.setdefault((side, u), [x, -33.0 if side == "l" else 33.0])
        self.body = {k: 0.0 for k in self.pos} | (body or {})
        self.ball = list(ball)
        self.bvel = [0.0, 0.0]
        self.counts = Counter()
        self.shows: list[Show] = []
        self.rcl: list[RclEntry] = []
        self.mode = "play_on"
        self.score = (0, 0)
        self.time = 1

    def _show(self) -> Show:
        players = []
        for (side, u), (x, y) in sorted(self.pos.items()):
            state = 0x1 | (0x8 if u == 1 else 0)
            c = self.counts
            counts = (c[(side, u, "kick")], c[(side, u, "dash")], c[(side, u, "turn")], c[(side, u, "catch")],
                      0, 0, 0, 0, c[(side, u, "tackle")], 0, 0, 0)
            players.append(PlayerShow(side, u, 0, state, x, y, 0.0, 0.0, self.body[(side, u)], 0.0, None, "h",
                                      120.0, None, 8000.0, 1.0, 1.0, None, None, counts))
        return Show(self.time, (self.ball[0], self.ball[1], self.bvel[0], self.bvel[1]), players, self.mode,
                    self.score)

    def step(self, kicks: dict[tuple[str, int], tuple[float, float]] | None = None,
             moves: dict[tuple[str, int], tuple[float, float]] | None = None,
             turns: dict[tuple[str, int], float] | None = None, catch: tuple[str, int] | None = None,
             mode: str | None = None, score: tuple[int, int] | None = None, ball_to: tuple[float, float] | None = None):
        """Write the frame of now (with these commands), then move everything one cycle."""
        self.shows.append(self._show())
        team = {"l": "A", "r": "B"}
        ax = ay = 0.0
        for key, (vx, vy) in (kicks or {}).items():
            b = self.body[key]
            a = math.hypot(vx, vy)
            direction = (math.degrees(math.atan2(vy, vx)) - b + 180.0) % 360.0 - 180.0
            self.rcl.append(RclEntry(self.time, 0, "player", team[key[0]], key[1],
                                     f"(kick {a / RATE:.4f} {direction:.4f})"))
            self.counts[(*key, "kick")] += 1
            ax, ay = ax + vx, ay + vy
        for key, angle in (turns or {}).items():
            self.rcl.append(RclEntry(self.time, 0, "player", team[key[0]], key[1], f"(turn {angle})"))
            self.counts[(*key, "turn")] += 1
        if catch is not None:
            self.rcl.append(RclEntry(self.time, 0, "player", team[catch[0]], catch[1], "(catch 0)"))
            self.counts[(*catch, "catch")] += 1
        for key, (dx, dy) in (moves or {}).items():
            self.rcl.append(RclEntry(self.time, 0, "player", team[key[0]], key[1], "(dash 100)"))
            self.counts[(*key, "dash")] += 1
            self.pos[key][0] += dx
            self.pos[key][1] += dy
        for key, angle in (turns or {}).items():
            self.body[key] += angle
        vx, vy = self.bvel[0] + ax, self.bvel[1] + ay
        self.ball = [self.ball[0] + vx, self.ball[1] + vy] if ball_to is None else list(ball_to)
        self.bvel = [vx * DECAY, vy * DECAY] if ball_to is None else [0.0, 0.0]
        self.mode = mode or self.mode
        self.score = score or self.score
        self.time += 1

    def roll(self, n: int, **kw) -> None:
        for _ in range(n):
            self.step(**kw)

    def replay(self, *, rcl: bool = True) -> Replay:
        self.shows.append(self._show())
        log = RcgLog(version=6, teams=[(0, "A", "B", *self.score)], shows=self.shows)
        return Replay(log, name="scene.rcg", rcl=self.rcl if rcl else None)


def label_of(replay: Replay, side: str, unum: int, time: int) -> tuple[Action | None, str]:
    v = ObservedLabeller(replay).verdict(replay.frame_index(time), side, unum)
    return v.action, v.why


def front(x: float, y: float, body: float = 0.0) -> tuple[float, float]:
    """The ball right in front of a player at (x, y) facing `body` (touching his body)."""
    r = 0.385
    return x + r * math.cos(math.radians(body)), y + r * math.sin(math.radians(body))


def pass_velocity(src: tuple[float, float], dst: tuple[float, float], end_speed: float = 0.9) -> tuple[float, float]:
    d = math.hypot(dst[0] - src[0], dst[1] - src[1])
    s = min(end_speed + d * (1 - DECAY), 2.7)
    return (dst[0] - src[0]) / d * s, (dst[1] - src[1]) / d * s


def run_until_kickable(scene: Scene, key: tuple[str, int], limit: int = 60) -> None:
    """Roll the ball until it is in `key`'s kickable area (he stands still)."""
    for _ in range(limit):
        x, y = scene.pos[key]
        if math.hypot(scene.ball[0] - x, scene.ball[1] - y) <= 1.085:
            return
        scene.step()
    raise AssertionError("the ball never reached the receiver")


# ---------------------------------------------------------------------- passes and dribbles

@pytest.mark.parametrize("rcl", [True, False])
def test_pass_to_an_attacker_is_a_direct_pass_attack_with_or_without_rcl(rcl):
    src, dst = (0.0, 0.0), (15.0, 2.0)
    s = Scene({("l", 7): src, ("l", 10): dst}, front(*src))
    s.step(kicks={("l", 7): pass_velocity(front(*src), dst)})
    run_until_kickable(s, ("l", 10))
    s.roll(2)
    r = s.replay(rcl=rcl)
    action, why = label_of(r, "l", 7, 1)
    assert action is Action.DIRECT_PASS_ATTACK, why


def test_the_right_team_is_judged_in_its_own_mirrored_frame():
    # right team attacks -x: a pass from r10 at x=-20 to r6 at x=-5 goes back toward its own goal
    src, dst = (-20.0, 3.0), (-5.0, 3.0)
    s = Scene({("r", 10): src, ("r", 6): dst}, front(*src, 0.0))
    s.step(kicks={("r", 10): pass_velocity(front(*src, 0.0), dst)})
    run_until_kickable(s, ("r", 6))
    r = s.replay()
    action, why = label_of(r, "r", 10, 1)
    assert action is Action.BACK_PASS, why


def test_defender_to_midfielder_is_build_up_and_midfielder_forward_is_forward_pass():
    src, dst = (-30.0, 0.0), (-18.0, 4.0)
    s = Scene({("l", 3): src, ("l", 7): dst}, front(*src))
    s.step(kicks={("l", 3): pass_velocity(front(*src), dst)})
    run_until_kickable(s, ("l", 7))
    assert label_of(s.replay(), "l", 3, 1)[0] is Action.DIRECT_PASS_BUILDUP
    src, dst = (-5.0, 0.0), (8.0, 4.0)
    s = Scene({("l", 6): src, ("l", 8): dst}, front(*src))
    s.step(kicks={("l", 6): pass_velocity(front(*src), dst)})
    run_until_kickable(s, ("l", 8))
    assert label_of(s.replay(), "l", 6, 1)[0] is Action.FORWARD_PASS


def test_cross_from_the_wing_into_the_box():
    src, dst = (40.0, -28.0), (44.0, -2.0)
    s = Scene({("l", 9): src, ("l", 10): dst}, front(*src))
    s.step(kicks={("l", 9): pass_velocity(front(*src), dst, 1.2)})
    run_until_kickable(s, ("l", 10))
    action, why = label_of(s.replay(), "l", 9, 1)
    assert action is Action.CROSS, why


def test_dribble_kept_and_outplay_past_a_close_opponent():
    s = Scene({("l", 10): (0.0, 0.0)}, front(0.0, 0.0))
    s.step(kicks={("l", 10): (0.9, 0.0)})
    for _ in range(6):  # he runs after it and gets it again
        s.step(moves={("l", 10): (1.0, 0.0)})
    r = s.replay()
    assert label_of(r, "l", 10, 1)[0] is Action.DRIBBLE
    # the same kick with an opponent 1.5 m ahead, just off the line: played past him
    s = Scene({("l", 10): (0.0, 0.0), ("r", 4): (1.6, 0.8)}, front(0.0, 0.0))
    s.step(kicks={("l", 10): (0.9, 0.0)})
    for _ in range(6):
        s.step(moves={("l", 10): (1.0, 0.0)})
    action, why = label_of(s.replay(), "l", 10, 1)
    assert action is Action.OUTPLAY_OPPONENT, why


def test_turn_to_the_opponent_goal_only_without_an_opponent_close():
    s = Scene({("l", 6): (-10.0, 0.0)}, front(-10.0, 0.0, 180.0), body={("l", 6): 180.0})
    s.step(turns={("l", 6): 180.0})
    s.roll(2)
    assert label_of(s.replay(), "l", 6, 1)[0] is Action.TURN_TO_OPPONENT_GOAL
    s = Scene({("l", 6): (-10.0, 0.0), ("r", 9): (-13.0, 1.0)}, front(-10.0, 0.0, 180.0), body={("l", 6): 180.0})
    s.step(turns={("l", 6): 180.0})
    s.roll(2)
    action, why = label_of(s.replay(), "l", 6, 1)
    assert action is Action.HOLD_BALL, why


def test_a_preparing_touch_gets_the_label_of_the_kick_that_follows():
    # a small touch that keeps the ball, then the pass the next cycle: both cycles are the pass
    src, dst = (0.0, 0.0), (15.0, 0.0)
    s = Scene({("l", 7): src, ("l", 10): dst}, front(*src))
    s.step(kicks={("l", 7): (0.0, 0.05)})
    s.step(kicks={("l", 7): pass_velocity(tuple(s.ball), dst)})
    run_until_kickable(s, ("l", 10))
    r = s.replay()
    assert label_of(r, "l", 7, 1) == (Action.DIRECT_PASS_ATTACK, "before: pass: to an attacker")
    assert label_of(r, "l", 7, 2)[0] is Action.DIRECT_PASS_ATTACK


# ---------------------------------------------------------------------- goal, out, catch

def test_a_goal_is_a_shot():
    s = Scene({("l", 9): (40.0, 0.0)}, front(40.0, 0.0))
    s.step(kicks={("l", 9): (2.7, 0.3)})
    while s.ball[0] <= 52.5:
        s.step()
    s.step(mode="goal_l", score=(1, 0))
    action, why = label_of(s.replay(), "l", 9, 1)
    assert (action, why) == (Action.SHOOT, "goal")


def test_a_shot_caught_by_the_goalie_is_a_shot_and_the_catch_is_skipped():
    s = Scene({("l", 9): (35.0, 0.0), ("r", 1): (50.0, 0.0)}, front(35.0, 0.0))
    s.step(kicks={("l", 9): (2.6, 0.0)})
    while s.ball[0] < 49.0:
        s.step()
    catch_time = s.time
    s.step(catch=("r", 1), mode="free_kick_r", ball_to=(49.5, 0.0))
    s.roll(2)
    r = s.replay()
    action, why = label_of(r, "l", 9, 1)
    assert action is Action.SHOOT, why
    # the goalie's own cycle: a catch is none of the 15 actions
    stats = ObservedStats()
    sits = [x for x in r.situations(goalies=True, playmodes=None) if x.side == "r" and x.time == catch_time]
    assert sits, "the goalie could catch the ball"
    assert label_observed(r, sits, stats=stats) == []
    assert stats.skipped == Counter({"goalie catch": 1})


@pytest.mark.parametrize("pressed, expected", [(True, Action.KICK_OUT), (False, Action.CLEAR_BALL)])
def test_kicked_out_over_the_touch_line_under_pressure_is_kick_out(pressed, expected):
    players = {("l", 4): (-30.0, 26.0)}
    if pressed:
        players[("r", 9)] = (-32.0, 24.0)  # 2.8 m away
    s = Scene(players, front(-30.0, 26.0, 70.0), body={("l", 4): 70.0})
    s.step(kicks={("l", 4): (2.6 * math.cos(math.radians(70)), 2.6 * math.sin(math.radians(70)))})
    while abs(s.ball[1]) <= 34.0:
        s.step()
    s.step(mode="kick_in_r")
    action, why = label_of(s.replay(), "l", 4, 1)
    assert action is expected, why


# ---------------------------------------------------------------------- contested, log end, stats

def test_two_kicks_in_one_cycle_judged_by_intent_with_rcl_and_skipped_without():
    src, dst = (0.0, 0.0), (15.0, 0.0)
    s = Scene({("l", 7): src, ("l", 10): dst, ("r", 7): (0.8, 0.6)}, front(*src))
    s.step(kicks={("l", 7): pass_velocity(front(*src), dst), ("r", 7): (-0.5, 0.4)})
    s.roll(25)
    action, why = label_of(s.replay(), "l", 7, 1)
    assert action is Action.DIRECT_PASS_ATTACK and "contested" in why, why
    assert label_of(s.replay(rcl=False), "l", 7, 1) == (None, "contested kick without rcl")


def test_log_ending_before_the_outcome_is_skipped_and_counted():
    src = (0.0, 0.0)
    s = Scene({("l", 7): src}, front(*src))
    s.step(kicks={("l", 7): (1.5, 0.0)})  # to nobody, and the log ends 5 cycles later
    s.roll(4)
    r = s.replay()
    stats = ObservedStats()
    sits = list(r.situations())
    assert label_observed(r, sits, stats=stats) == []
    assert stats.skipped == Counter({"log ends before the outcome": 1})
    assert stats.kicks == Counter({"in a skipped situation": 1})


def test_label_observed_writes_examples_with_provenance(tmp_path):
    src, dst = (0.0, 0.0), (15.0, 2.0)
    s = Scene({("l", 7): src, ("l", 10): dst}, front(*src))
    s.step(kicks={("l", 7): pass_velocity(front(*src), dst)})
    run_until_kickable(s, ("l", 10))
    r = s.replay()
    examples = label_observed(r, list(r.situations()))
    assert [(e.cycle, e.side, e.unum, e.action, e.labeller) for e in examples][:1] == [
        (1, "l", 7, Action.DIRECT_PASS_ATTACK, "observed")]
    from soccerdecide.soccer2d.labels.examples import write_examples

    back = read_examples(write_examples(examples, tmp_path / "ex.csv"))
    assert [e.key for e in back] == [e.key for e in examples]


# ---------------------------------------------------------------------- the real HELIOS log

@pytest.fixture(scope="module")
def helios():
    return Replay.open(HELIOS)


def test_helios_every_kick_accounted_for(helios):
    stats = ObservedStats()
    examples = label_observed(helios, list(helios.situations()), stats=stats)
    rcl_kicks = sum(1 for e in helios.rcl if e.kind == "player" and "(kick" in e.text)
    lab = ObservedLabeller(helios)
    moving = sum(len(v) for v in lab.g.ball_commands.values())
    assert sum(stats.kicks.values()) == moving
    # the other rcl kicks were sent with the ball out of reach (they do nothing)
    out_of_reach = [(f, k) for (f, k), names in lab.g.commands.items()
                    if "kick" in names and not lab.g.kickable[f, k]]
    assert moving - sum(1 for n in lab.g.commands.values() if "tackle" in n) <= rcl_kicks
    assert rcl_kicks == len(out_of_reach) + sum(1 for f, ks in lab.g.ball_commands.items() for k in ks
                                                  if "kick" in lab.g.commands[(f, k)])
    # every kick of a play_on field player is in a situation; the rest are set plays / goalie / tackles
    assert set(stats.kicks) <= {"in a labelled situation", "in a skipped situation", "set-play kick not asked for",
                                "goalie kick not asked for", "tackle out of reach"}
    assert stats.kicks["in a labelled situation"] >= 70
    assert len(examples) >= 95 and stats.situations == 105
    dist = Counter(e.action for e in examples)
    assert dist[Action.DRIBBLE] > 50 and sum(dist[Action[p]] for p in PASSES) >= 8


@pytest.mark.parametrize("time, side, unum, action", [
    (371, "l", 2, Action.DIRECT_PASS_BUILDUP),  # defender l2 (-32.0, -17.7) to midfielder l6 (-28.7, -11.7)
    (89, "l", 10, Action.DIRECT_PASS_ATTACK),  # l10 on the wing (24.5, 32.4) to attacker l11 (25.5, 17.7)
    (53, "l", 10, Action.DRIBBLE),  # kicks it 1.5 m ahead and gets it again 5 cycles later
    (315, "r", 11, Action.KICK_OUT),  # full speed to the touch line, l6 2.8 m away; out at (-31.8, -34)
])
def test_helios_hand_checked_situations(helios, time, side, unum, action):
    v = ObservedLabeller(helios).verdict(helios.frame_index(time), side, unum)
    assert v.action is action, v.why


def test_a_cut_off_rcl_leaves_the_later_situations_unlabelled(helios):
    """An .rcl that ends before the .rcg (a crash mid-write, a partial copy) has no commands for the later
    cycles; reading that as "he did not kick" would label them wrongly, so they are skipped and counted."""
    cut = 250
    short = Replay(helios.log, name=helios.name, rcl=[e for e in helios.rcl if e.time <= cut])
    situations = list(short.situations())
    stats = ObservedStats()
    examples = label_observed(short, situations, stats=stats)
    after = sum(s.time > cut for s in situations)
    assert after > 20 and stats.skipped["after the end of the .rcl (cut off?)"] == after
    assert max(e.cycle for e in examples) <= cut
    full = {e.key: e.action for e in label_observed(helios, list(helios.situations()))}
    early = [e for e in examples if e.cycle < cut - 50]  # outcomes there end before the cut
    assert len(early) > 20 and all(full[e.key] == e.action for e in early)


def test_helios_pass_receiver_is_the_team_mate_who_got_it(helios):
    lab = ObservedLabeller(helios)
    out = lab.follow(helios.frame_index(371), lab.g.index("l", 2))
    assert (out.kind, out.side, out.unum, helios.frames[out.end].time) == ("mate", "l", 6, 375)


# ---------------------------------------------------------------------- against known decisions

@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    return play_recorded(2, 2500, tmp_path_factory.mktemp("observed"))


@pytest.mark.slow
def test_agreement_with_the_decisions_the_teams_really_took(recorded):
    rcg, rec = recorded
    # the scheme's defensive block is the paper's (clear, not pass, under pressure), so its team passes less
    # than it did before; the counts below are sample-size guards for the rates (1449 decisions after the
    # server-19 two-legs dash of issue 24 changed the seeded game's trajectory; 1500+ before)
    assert len(rec.chosen) == len(rec.executed) > 1400
    a = agreement(Replay.open(rcg), rec.executed)
    # few skipped: 94.6 % labelled in this seeded game after issue 24's two-legs dash (exhausted players'
    # bodies turn as on the real server) changed its trajectory; 95 %+ before
    assert a.labelled() >= 0.94 * a.total()
    assert a.overall() >= 0.83
    assert a.grouped(GROUPS) >= 0.85
    # passes: of the passes the teams chose, most are labelled as some pass; and the other way round
    true_pass = sum(n for (t, p), n in a.confusion.items() if t in PASSES and p != "skipped")
    pass_as_pass = sum(n for (t, p), n in a.confusion.items() if t in PASSES and p in PASSES)
    assert true_pass >= 20 and pass_as_pass >= 0.8 * true_pass
    dribble = sum(n for (t, p), n in a.confusion.items() if t in GROUPS["dribble"] and p != "skipped")
    dribble_ok = sum(n for (t, p), n in a.confusion.items() if t in GROUPS["dribble"] and p in GROUPS["dribble"])
    assert dribble_ok >= 0.85 * dribble  # the rest: dribbles that froze the ball near the edge of reach
    assert a.precision("DRIBBLE") >= 0.95
    assert a.recall("DIRECT_PASS_ATTACK") >= 0.9
    assert a.recall("BACK_PASS") >= 0.6  # 2 of the game's 3
    assert a.recall("OUTPLAY_OPPONENT") >= 0.5 and a.recall("TURN_TO_OPPONENT_GOAL") >= 0.4
    # shots: the base team shoots within 20 m of goal
    assert a.labelled("SHOOT") >= 5
    # 5 of 8 since the teams of #18/#19 (0.8 was 4 of 5 before): a shot a defender blocks at once looks like a
    # dribble or a hold to an observer of the log. Precision: 11 of the 13 kicks labelled a shot were one
    # after issue 24's foul referee and server-rounded collisions changed this seeded game (all were before)
    assert a.recall("SHOOT") >= 0.6 and a.precision("SHOOT") >= 0.8


@pytest.mark.slow
def test_without_rcl_fewer_labels_but_still_in_agreement(recorded):
    rcg, rec = recorded
    with_rcl = agreement(Replay.open(rcg), rec.executed)
    without = agreement(Replay.open(rcg, find_rcl=False), rec.executed)
    assert without.total() == with_rcl.total()
    assert without.labelled() < with_rcl.labelled()  # contested kicks are skipped
    assert without.confusion[("DRIBBLE", "skipped")] > 0
    assert without.overall() >= 0.72
    assert without.recall("DIRECT_PASS_ATTACK") >= 0.8


@pytest.mark.slow
def test_the_truth_is_the_executed_action_not_the_chosen_one(recorded):
    # the base team chooses FORWARD_PASS under pressure; with nobody to pass to, the action dribbles
    rcg, rec = recorded
    fell_back = [k for k, a in rec.chosen.items() if a == Action.FORWARD_PASS and rec.executed[k] != a]
    assert len(fell_back) > 100 and {rec.executed[k] for k in fell_back} == {int(Action.DRIBBLE)}
    chosen = agreement(Replay.open(rcg), rec.chosen, ("r",))
    executed = agreement(Replay.open(rcg), rec.executed, ("r",))
    assert executed.overall() > chosen.overall() + 0.3


def test_cli_label_by_observed_prints_the_summary(tmp_path, capsys):
    from soccerdecide.cli import main

    out = tmp_path / "helios.csv"
    assert main(["soccer2d", "label", str(HELIOS), "--by", "observed", "-o", str(out)]) == 0
    printed = capsys.readouterr().out.splitlines()
    assert printed[0] == f"103 examples from 1 log(s), labelled by observed -> {out}"
    assert any(line.startswith("observed: 105 situations, 103 labelled, 2 skipped (") for line in printed)
    assert "  skipped: lost the ball without a kick 2" in printed
    assert any(line.startswith("  83 kicks/tackles in the log: in a labelled situation 76") for line in printed)
    examples = read_examples(out)
    assert len(examples) == 103 and {e.labeller for e in examples} == {"observed"}
