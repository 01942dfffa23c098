"""Runs: one task type (:mod:`.task`), one runner (:mod:`.execute`), the stores that keep
finished plans (:mod:`.store`) and the typed record read back from them (:mod:`.record`)."""
