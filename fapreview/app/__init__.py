"""The expert review app (Qt): generate, judge, compare Gaussian samples, export (issue 5)."""
