"""The embedded simulator behind rcssserver's UDP protocol (`soccerdecide soccer2d server`).

`wire` (numbers and parameter messages as the server prints them), `vision` (see messages: flags,
lines, ball and players with the server's quantisation), `body` (sense_body, hear), `options`
(`server::name=value` command-line options), `clients` (one connected player / coach), `server` (the
sockets and the synch-mode / real-time loop around `match.Match`).
"""
