"""Seed B's skill hierarchy (Figure 1), each layer built on the one below and on the server's commands:

* `low`: dash to a position, accelerate the ball to a velocity (one or several kicks, with the
  server's kick model), freeze the ball;
* `intermediate`: move to a position, kick the ball to a point;
* `high`: dribble (fast / slow), pass to a team-mate, intercept (ball path with decay, earliest
  reachable point), shoot.

Skills write server commands (`agent.Commands`) for one cycle and return what they did; the caller
calls them again next cycle (the server acts cycle by cycle).
"""
