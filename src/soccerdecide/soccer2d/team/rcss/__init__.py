"""Playing on the real RoboCup 2D soccer server (rcssserver): messages, clients, world model.

`sexp` parses the server's S-expressions, `messages` turns each message into a typed record,
`client` speaks UDP to the server (player and trainer), `localize` builds the world model from `see`.
"""
