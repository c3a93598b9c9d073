"""2D-league domain in three parts, layered so each imports only the ones above it:

* `server`: the embedded simulator as rcssserver structures it (parameters, physics, referee,
  command syntax, the match loop, game logs, rendering). It imports neither `team` nor `labels`.
* `team`: what plays on a server, the embedded one or the real rcssserver (the egocentric world
  model, geometry, seed B's skills, actions and attributes, the supervision scheme and its tactics,
  regions, the teams registry, the real-server client in `team.rcss`). It does not import `labels`.
* `labels`: turning games into seed B's examples (replay of a log, the examples file, labellers by
  name, the observed labeller and its check, seeded games).

The layer rules are checked by tests/test_import_graph.py.
"""
