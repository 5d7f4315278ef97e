"""The occupant: its URDF chain and how it is checked, sized and dressed.

The model (URDF -> Pinocchio, composite joints), its seed tables and checks, helmets, scaling to
other occupant sizes, the start posture.
"""
