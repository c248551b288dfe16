# granular: level-set DEM and DEM toolkit. See README.md.
