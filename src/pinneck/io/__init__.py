"""Reading and writing: the results folder, its records, TOML inputs, atomic writes.

pinneck.io.results is the only reader and writer of a results folder; its JSON files are the
typed records of pinneck.io.records.
"""
