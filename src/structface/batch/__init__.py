"""Batch stimulus generation: a spec of faces x expressions x intensities x views x formats
becomes a folder of files with a manifest and a contact sheet (locally or on a Dask cluster)."""
