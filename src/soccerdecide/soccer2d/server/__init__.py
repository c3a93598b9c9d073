"""The embedded 2D soccer server: `params` (server/player parameters), `physics` (objects, commands,
step), `referee` (play modes), `commands` (server command syntax, bad-command handling), `agent` (what
an agent sees and how it acts: the protocols between the server and a team), `match` (the simulator
loop), `logs` (.rcg/.rcl), `render` (PNG/GIF of a log). Imports neither `soccer2d.team` nor
`soccer2d.labels`.
"""
