"""cranefmu: the Python side of crane_fmu.

* ``cranefmu.master``   co-simulation masters for the FMU pairs on fmpy (Gauss-Seidel, Jacobi,
  extrapolated, iterative, TLM) and name-based ``Slave`` access;
* ``cranefmu.studies``  study files (TOML), their runner on Dask, results as Parquet;
* ``cranefmu.report``   one static HTML page per study;
* command line: ``cranefmu run|report|check``.
"""

__version__ = "0.1.0"
