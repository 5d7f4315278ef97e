"""Sub-commands of the ``pinneck`` command line."""
