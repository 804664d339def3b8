"""Benchmarks behind ``unitachand bench <name>``: one module per benchmark, each exposing ``add_parser``."""
