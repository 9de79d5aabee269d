"""Experiments: programs that reproduce the paper's results (``becca <experiment>``)."""
