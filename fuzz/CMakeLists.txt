# Fuzz targets (issue 3): placeholder until the targets land.
