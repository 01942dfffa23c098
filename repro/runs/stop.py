"""The signals that stop a command: finished work is kept and the exit code is 130
(:func:`repro.cli.main`, :class:`repro.runs.workers.StopGuard`)."""

import signal

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)
