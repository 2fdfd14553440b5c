# Finger Flow on the neoDavid model: the paper's parameters (fingerflow/data/finger_flow.yaml,
# Table D.9), with the hull fitted to this model's hand.
hull: hull.yaml
