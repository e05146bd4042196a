"""The beater mill of Marijnissen & Rojek (2016): geometry as zones (:mod:`.geometry`), a zonal
air-flow model (:mod:`.airflow`, with the potential correction of :mod:`.potential`), particle
tracking zone by zone with the DEM engine (:mod:`.tracking`) and the classification study
(:mod:`.study`)."""
