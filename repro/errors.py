"""Errors the command line turns into one line on stderr and exit code 2, and the "did you
mean" hints their messages give."""

from __future__ import annotations

import difflib
from collections.abc import Sequence


class ReproError(Exception):
    """Bad input: the message names the file, the key and what is wrong."""


SPELLINGS: dict[str, tuple[str, str]] = {
    "center": ("centre", "British spelling"),
    "centre": ("center", "American spelling"),
    "lambda": ("step", "the paper's λ"),
    "lamda": ("step", "the paper's λ"),
    "λ": ("step", "the paper's λ"),
    "k": ("k_att", "the paper's k"),
    "katt": ("k_att", "the paper's k"),
    "η": ("eta", "the paper's η"),
    "rho0": ("b", "the paper's ρ0 = b × the ball's radius, Sec. 4.2.2"),
    "ρ0": ("b", "the paper's ρ0 = b × the ball's radius, Sec. 4.2.2"),
}
"""Words a user may type for a name the suite uses: another spelling, or the paper's
symbol; each with the name and why."""


def did_you_mean(word: str, names: Sequence[str]) -> str:
    """A hint for ``word``, which is none of ``names``: "did you mean X? " for the name
    :data:`SPELLINGS` gives (with why) or the names closest in spelling; "" for none."""
    known = SPELLINGS.get(word.lower()) or SPELLINGS.get(word)
    if known and known[0] in names:
        return f"did you mean {known[0]} ({known[1]})? "
    close = difflib.get_close_matches(word, list(names), n=3, cutoff=0.6)
    return f"did you mean {', '.join(close)}? " if close else ""


def refuse_unknown_keys(table: dict, allowed: Sequence[str], where: str) -> None:
    """Refuse the first key of ``table`` not in ``allowed`` in one line naming ``where``
    (the file and the table), the key, a "did you mean" and the keys allowed: a misspelt
    key is an error, never a silently default value."""
    for key in table:
        if key not in allowed:
            hint = did_you_mean(str(key), sorted(allowed))
            raise ReproError(
                f"{where}: unknown key {key!r}; {hint}allowed: {', '.join(allowed)}"
            )
