"""Game logs of the 2D soccer server: `.rcg` (text 4, 5, 6 and binary 3; `rcg`, `rcg3`), `.rcl` (command
log; `rcl`) and what a log holds in a few lines (`summary`). See docs/logs2d.md."""
