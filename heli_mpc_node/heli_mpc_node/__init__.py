"""Constrained MPC, estimator and closed-loop study (pure core) and the MPC node (node.py)."""
