"""The MuJoCo world talks to rcsssmj through one `Link` protocol, whichever link it uses."""

import inspect

from soccerdecide.humanoid.rcsssmj_link import InProcessLink, Link, TcpLink


def test_both_links_are_links_with_the_protocols_signatures():
    for cls in (InProcessLink, TcpLink):
        assert issubclass(cls, Link)
        for name in ("first_perception", "exchange", "place_robot", "place_ball", "close"):
            assert inspect.signature(getattr(cls, name)) == inspect.signature(getattr(Link, name)), (cls, name)
