"""Readers and writers: one module per format, and atomic output files."""
