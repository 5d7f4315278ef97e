"""The physics of a run: from a scenario to the states and channels of the chain.

Tissue stops, muscles, the torso excitation, head contacts, the forward dynamics, the
integrators (Python, CVODE, the compiled core), the channels of a state, and the scenario file
that ties them together.
"""
