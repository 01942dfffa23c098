"""Scenarios: a planning problem with its obstacles and planner overrides, from TOML
(:mod:`.load`), the built-in ones of Sec. 5.1 and 5.2 (``builtin/``) and the seeded
generator of Tables 5-7 (:mod:`.generator`)."""
