"""What users run: the command line, studies, sweeps, calibration and the pictures.

The pictures (figures, replays, videos, the report) are pinneck.apps.viz, the only package that
draws.
"""
