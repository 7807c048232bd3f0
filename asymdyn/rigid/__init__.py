"""Rigid-body algebra shared by both jobs: skew matrices, screw transforms, rotations,
kinematic matrices, Mises (spatial) inertia."""
