"""Physics-based Puma SA 330 model (pure core, no ROS imports) and the plant node (node.py)."""
