"""Seed B's examples from games: `replay` (a log as situations of the ball holder), `examples` (the
examples file), `labelling` (labellers by name), `observed` (label = what the player did next) and
`observed_check`, `games` (seeded games for checks and benchmarks). Built on `soccer2d.server` and
`soccer2d.team`.
"""
