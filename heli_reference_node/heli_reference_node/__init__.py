"""Piecewise-constant attitude references (pure core) and the reference node (node.py)."""
