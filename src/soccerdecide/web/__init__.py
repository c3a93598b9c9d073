"""Web tools: the Trainer (seed A's Toolkit Trainer for the humanoid world).

`session.py` holds everything the Trainer does (world stepping, logging, trials) as a plain class;
`trainer_app.py` only wraps it in FastAPI (websocket, JSON API, static page, the 50 Hz clock).
"""
