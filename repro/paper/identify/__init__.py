"""``repro identify``: which reading of the paper's open choices takes the paper's own
steps?  Table 4's rows as lattice states (:mod:`.states`), teacher-forced one-step scoring
(:mod:`.scoring`, the reference), every reading of one field scored at once (:mod:`.batch`,
:mod:`.ranking`, :mod:`.walks`), the reading space (:mod:`.space`), forces mapped to the
joints through the Jacobian (:mod:`.jacobian`), the jump-outs on the lattice
(:mod:`.jumps`), Table 4 against the text (:mod:`.table4`), the behaviours and the driver
(:mod:`.run`) and the forward check (:mod:`.forward`)."""
