"""The links to rcsssmj by concept: `messages` (perception parsing, the reply, LinkError), `protocol`
(the `Link` Protocol), `inprocess` and `tcp` (the two links), `framing` (length-prefixed TCP messages),
`server` (the server process). `humanoid.rcsssmj_link` re-exports them under the names users import."""
