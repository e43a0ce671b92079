"""mjcrash: vehicle crash lumped-parameter models made real in MuJoCo."""

__version__ = "0.1.0"
