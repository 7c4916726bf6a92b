# Benchmarks (Google Benchmark micro-benchmarks and the quality/speed table) live here.
