"""`--cluster ADDRESS | local:N`: the one definition of the option every fan-out command takes.

A command adds it with `add_cluster_option(parser)`; `main` runs the command inside `cluster_for(args)`,
which connects to the scheduler (or starts the local cluster) only when the option is given, so the
parser and every other command never import Dask (`soccerdecide.cluster`, docs/cluster.md).
"""

from __future__ import annotations

import argparse
import contextlib
import sys
from collections.abc import Iterator

CLUSTER_HELP = ("run the work on a Dask cluster instead of local processes: tcp://HOST:PORT of a running "
                "`dask scheduler`, or local:N for N single-threaded worker processes on 127.0.0.1; results are "
                "identical to --jobs 1 (needs pip install 'soccerdecide[cluster]'; docs/cluster.md)")


def add_cluster_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--cluster", metavar="ADDRESS", default=None, help=CLUSTER_HELP)


@contextlib.contextmanager
def cluster_for(args: argparse.Namespace) -> Iterator[None]:
    """The command's `--cluster` active around it (nothing at all without the option)."""
    text = getattr(args, "cluster", None)
    if not text:
        yield
        return
    from soccerdecide.cluster import parse_cluster, use_cluster
    from soccerdecide.errors import SoccerdecideError

    spec = parse_cluster(text)
    jobs = getattr(args, "jobs", 1)
    if jobs != 1:
        raise SoccerdecideError(f"--cluster and --jobs {jobs} exclude each other: the cluster's workers do the "
                                "work (leave out --jobs)")
    with use_cluster(spec) as cluster:
        print(f"soccerdecide: {cluster.describe()}", file=sys.stderr, flush=True)
        yield
