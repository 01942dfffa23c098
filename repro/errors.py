"""Errors the command line turns into one line on stderr and exit code 2."""


class ReproError(Exception):
    """Bad input: the message names the file, the key and what is wrong."""
