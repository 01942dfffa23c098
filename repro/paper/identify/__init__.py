"""``repro identify``: which reading of the paper's open choices takes the paper's own
steps?  Table 4's rows as lattice states (:mod:`.states`), teacher-forced one-step scoring
(:mod:`.scoring`), the reading space (:mod:`.space`) and the forward check
(:mod:`.forward`)."""
