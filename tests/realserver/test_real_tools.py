"""Our embedded simulator's .rcg read by the real librcsc log tools (rcg2txt, rcgresultprinter).

The game log ends as the real server ends one: the result message `(msg T 1 "(result
YYYYmmddHHMM L_n-vs-R_m)")` and the team line, so rcgresultprinter prints the game's date, the team
names and the score as it does for the real server's logs.
"""

import subprocess
import time

import pytest

from soccerdecide.soccer2d.server.logs.rcg import read_rcg
from soccerdecide.soccer2d.server.match import Match
from soccerdecide.soccer2d.team.teams import make_team

pytestmark = pytest.mark.slow
EPOCH = 1781352000  # fixed: the same bytes every run (SOURCE_DATE_EPOCH)


@pytest.fixture(scope="module")
def embedded_log(tmp_path_factory, real_stack):
    import os

    rcg = tmp_path_factory.mktemp("emb") / "game.rcg"
    old = os.environ.get("SOURCE_DATE_EPOCH")
    os.environ["SOURCE_DATE_EPOCH"] = str(EPOCH)
    try:
        # seed 1: a goal within 1000 cycles (the seeds with one move whenever the base team or the referee changes)
        result = Match(make_team("base", "ours"), make_team("simple", "them"), seed=1, rcg=rcg).run(1000)
    finally:
        if old is None:
            del os.environ["SOURCE_DATE_EPOCH"]
        else:
            os.environ["SOURCE_DATE_EPOCH"] = old
    assert sum(result.score) >= 1  # a score worth checking
    return rcg, result


def run_tool(stack, name, *args):
    out = subprocess.run([str(stack.tool(name)), *map(str, args)], env=stack.env(), capture_output=True,
                         text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    return out.stdout


def test_rcgresultprinter_prints_our_date_teams_and_score(real_stack, embedded_log):
    rcg, result = embedded_log
    stamp = time.strftime("%Y%m%d%H%M", time.localtime(EPOCH))
    assert read_rcg(rcg).msgs[-1][2] == f"(result {stamp} ours_{result.score[0]}-vs-them_{result.score[1]})"
    date, home, away, goals_l, goals_r, *rest = run_tool(real_stack, "rcgresultprinter", rcg).split()
    assert (home, away, int(goals_l), int(goals_r)) == ("ours", "them", *result.score)
    # the printer turns the stamp back into a time; it prints the real server's stamps an hour early
    # too (202612170537 -> 20261217043700: its own local-time conversion), so allow that hour
    printed = time.mktime(time.strptime(date, "%Y%m%d%H%M%S"))
    assert abs(printed - time.mktime(time.strptime(stamp, "%Y%m%d%H%M"))) <= 3600, (date, stamp)
    assert " ".join(rest) == "(incomplete match : cycle=1000)"  # 1000 of 6000 cycles, as it says for real logs


def test_rcg2txt_reads_every_show_and_the_result(real_stack, embedded_log):
    rcg, result = embedded_log
    text = run_tool(real_stack, "rcg2txt", rcg)
    infos = [line for line in text.splitlines() if line.startswith("(Info ")]
    assert len(infos) == len(read_rcg(rcg).shows)
    assert f'(Result "ours" "them" {result.score[0]} {result.score[1]})' in text
