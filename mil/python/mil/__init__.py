"""mil — model-in-the-loop campaigns for the project's controller and plant FMUs.

`mil.cosim` is the co-simulation master (FMPy reference backend and the native Rust loop),
`mil.campaign_file` reads and validates campaign TOML files, `mil.execution` runs them on
Dask, `mil.results` stores them as Parquet and `mil.report` writes the HTML report. The
command line is `mil campaign run|report` (mil.cli).
"""

__version__ = "0.1.0"
