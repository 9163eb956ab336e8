"""Files: atomic writes (:mod:`.atomic`), netCDF datasets (:mod:`.netcdf`), CSV tables
(:mod:`.tables`) and a workflow job's log (:mod:`.log`)."""
