"""The UDP server's heterogeneous player types are rcssserver 19's for the same `player::random_seed`.

`traces/player_types_by_seed.json` holds the `(player_type ...)` messages the real server sent a v19
player for three seeds (recorded from the shared stack: a HELIOS-base player's received datagrams
for seed 0, a probe player's init for 7 and 123). `generate_player_types(..., as_rcssserver=True)`
draws them with rcssserver's own generator (`std::mt19937`, libstdc++'s uniform_real_distribution,
`HeteroPlayer`'s trial order), and the UDP server sends exactly those numbers: HELIOS then plays with
the same types in both servers, so a per-game comparison of the two servers is not blurred by two
different sets of types. The in-process simulator keeps its numpy-drawn types (its seeded games).
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from soccerdecide.soccer2d.server.params import Mt19937, PlayerParams, ServerParams, generate_player_types

TYPES = json.loads((Path(__file__).parent / "traces" / "player_types_by_seed.json").read_text())["types"]


def _fields(message: str) -> tuple[int, dict[str, str]]:
    return int(re.search(r"\(id (\d+)\)", message).group(1)), dict(re.findall(r"\((\w+) ([-\d.e]+)\)", message))


@pytest.mark.parametrize("seed", sorted(TYPES, key=int))
def test_types_are_the_real_servers_for_the_same_seed(seed):
    real = dict(_fields(m) for m in TYPES[seed])
    ours = generate_player_types(ServerParams(), PlayerParams(), int(seed), as_rcssserver=True)
    assert [t.id for t in ours] == sorted(real)
    compared = 0
    for t in ours:
        for name, value in t.items():
            if name in real[t.id]:
                assert format(float(value), ".6g") == format(float(real[t.id][name]), ".6g"), (seed, t.id, name)
                compared += 1
    assert compared >= 18 * 14  # every drawn trade-off, not only the fixed ones


def test_the_udp_server_sends_the_real_servers_types():
    from soccerdecide.cli.soccer2d_server_cmd import parse_options
    from soccerdecide.soccer2d.server.udp.server import UdpServer

    sp, pp = parse_options(["server::port=0", "server::coach_port=0", "server::olcoach_port=0",
                            "server::game_logging=false", "server::text_logging=false", "player::random_seed=7"])
    server = UdpServer(sp, pp, seed=7, out=lambda line: None)
    real = dict(_fields(m) for m in TYPES["7"])
    assert format(server.match.player_types[3].kickable_margin, ".6g") == real[3]["kickable_margin"]
    assert format(server.match.player_types[17].player_decay, ".6g") == real[17]["player_decay"]


def test_mt19937_is_cs_std_mt19937():
    """The C++ standard fixes the 10000th output of a default-seeded std::mt19937: 4123659995."""
    g = Mt19937(5489)
    for _ in range(9999):
        g.next32()
    assert g.next32() == 4123659995


def test_in_process_types_keep_their_own_draws():
    """The embedded simulator's seeded games keep numpy's types (not the real server's)."""
    a = generate_player_types(ServerParams(), PlayerParams(), 7)
    b = generate_player_types(ServerParams(), PlayerParams(), 7, as_rcssserver=True)
    assert a[0].items() == b[0].items() and a[1].items() != b[1].items()
