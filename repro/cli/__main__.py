"""``python -m repro.cli``: the ``repro`` command."""

from . import entry

if __name__ == "__main__":
    entry()
