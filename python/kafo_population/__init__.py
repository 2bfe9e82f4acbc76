"""Population studies on the kafo FMU: virtual spinal-cord-injury cohorts, one Dask task
per patient (tune + final time through the kafo CLI), results in one Parquet file.
See docs/population.md."""

from .cohort import MODEL_VERSION, VirtualPatient, sample_patient

__all__ = ["MODEL_VERSION", "VirtualPatient", "sample_patient"]
