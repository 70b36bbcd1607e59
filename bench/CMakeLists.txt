# benchmarks (issue 7)
