"""Exams as data on top of the library: each exercise's data, its printed solution transcribed as
data, the comparisons, and its panels and figures."""
