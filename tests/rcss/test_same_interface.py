"""On the real server our agents see the same world as in the embedded simulator.

A short embedded game is logged; each logged cycle is turned into the `fullstate` message the real
server would send a player (v13+ layout: raw field coordinates for both sides), fed through the
rcssserver client's world model, and the ball holder's 35 attributes and the scheme's decision are
compared with those computed from the log itself. The base and scheme teams then act on that world.
"""

import numpy as np
import pytest

from soccerdecide.soccer2d.server.agent import Commands
from soccerdecide.soccer2d.server.logs.rcg import read_rcg
from soccerdecide.soccer2d.server.match import Match
from soccerdecide.soccer2d.team.attributes import compute_attributes
from soccerdecide.soccer2d.team.rcss.messages import InitReply, parse_message
from soccerdecide.soccer2d.team.rcss.player import render_commands
from soccerdecide.soccer2d.team.rcss.world import RemoteWorld
from soccerdecide.soccer2d.team.scheme import decide
from soccerdecide.soccer2d.team.teams import make_team
from soccerdecide.soccer2d.team.worldmodel import EgoWorld

WIDTH_NAME = {60.0: "narrow", 120.0: "normal", 180.0: "wide"}


def fullstate(show, side: str, unum: int) -> str:
    me = show.player(side, unum)
    ours, theirs = show.score if side == "l" else show.score[::-1]
    parts = [f"(fullstate {show.time} (pmode {show.playmode or 'play_on'}) "
             f"(vmode high {WIDTH_NAME[round(me.view_width, 6)]}) (score {ours} {theirs})",
             "((b) {} {} {} {})".format(*show.ball)]
    for p in show.players:
        goalie = " g" if p.state & 0x8 else ""
        parts.append(f"((p {p.side} {p.unum}{goalie} {p.type_id}) {p.x!r} {p.y!r} {p.vx!r} {p.vy!r} "
                     f"{p.body!r} {p.neck!r} (stamina {p.stamina!r} {p.effort!r} {p.recovery!r} {p.capacity!r}))")
    return " ".join(parts) + ")"


@pytest.fixture(scope="module")
def shows(tmp_path_factory):
    rcg = tmp_path_factory.mktemp("g") / "g.rcg"
    Match(make_team("scheme", "S"), make_team("base", "B"), seed=5, rcg=rcg, kick_off_wait=2).run(300)
    return [s for s in read_rcg(rcg).shows if s.playmode in ("", "play_on")][::10]


@pytest.mark.parametrize("side", ["l", "r"])
def test_attributes_and_scheme_from_fullstate_equal_those_from_the_log(shows, side):
    compared = 0
    for show in shows:
        for unum in (2, 7, 10):
            world = RemoteWorld("S" if side == "l" else "B")
            world.update(InitReply(side, unum, "play_on"))
            world.update(parse_message("(ok synch_see)"))
            world.update(parse_message(fullstate(show, side, unum)))
            remote = EgoWorld.from_world(world.world_model())
            logged = EgoWorld.from_show(show, side, unum)
            a, b = compute_attributes(remote), compute_attributes(logged)
            assert np.allclose(a, b, equal_nan=True, atol=1e-6), (show.time, side, unum)
            if logged.ball_known:  # the scheme decides for a player who sees the ball
                assert decide(remote).action == decide(logged).action
            compared += 1
    assert compared >= 60


@pytest.mark.parametrize("policy", ["base", "scheme"])
def test_teams_act_on_the_remote_world_with_valid_commands(shows, policy):
    from soccerdecide.soccer2d.server.commands import parse_command, split_message

    for side in ("l", "r"):
        agents = make_team(policy, "T").create_agents(side)
        for show in shows[:10]:
            for unum in (1, 6, 9):
                world = RemoteWorld("T")
                world.update(InitReply(side, unum, "play_on"))
                world.update(parse_message("(ok synch_see)"))
                world.update(parse_message(fullstate(show, side, unum)))
                commands = Commands()
                agents[unum - 1].act(world.world_model(), commands)
                text = render_commands(commands)
                assert all(parse_command(c) is not None for c in split_message(text) or []), text
