"""A 2D team: `worldmodel` (EgoWorld), `geometry`, `skills` (seed B's Figure 1), `actions` (the 15),
`attributes` (the 35), `tactics` and `scheme` (the supervision scheme), `regions`, `teams` (team
registry and the teams), `rcss` (playing on the real rcssserver). Built on `soccer2d.server`; does not
import `soccer2d.labels`.
"""
