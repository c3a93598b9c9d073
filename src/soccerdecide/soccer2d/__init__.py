"""2D-league domain: an embedded soccer simulator with the real soccer server's physics and rules.

Modules: `params` (server/player parameters), `physics` (objects, commands, step), `referee`
(play modes), `commands` (server command syntax, bad-command handling), `agent` (what an agent sees
and how it acts), `match` (the simulator loop), `logs` (.rcg/.rcl), `teams` (team registry,
`simple`), `render` (PNG/GIF of a log).
"""
