"""Figures of zmpq, drawn with matplotlib's Agg backend into PNG files."""
