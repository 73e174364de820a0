# Benchmark programs: run by hand, figures recorded in docs/ (not tests).
