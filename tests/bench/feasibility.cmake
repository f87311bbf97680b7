# Benchmarks of the feasibility module (issue 3).
