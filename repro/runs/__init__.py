"""Runs: one task type (:mod:`.task`), one runner (:mod:`.execute`), the stores that keep
finished plans (:mod:`.store`), the typed record read back from them (:mod:`.record`), and
the kernels' warm-up before any plan is timed (:mod:`.warm`)."""
