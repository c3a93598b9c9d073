"""Game logs of the 2D soccer server: `.rcg` (formats 5 and 6) and `.rcl` (command log)."""
