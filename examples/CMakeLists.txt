# Literate example drivers; each folder also builds on its own against an installed libclog.
add_subdirectory(01_frozen_capture)
add_subdirectory(02_collision)
add_subdirectory(03_field)
add_subdirectory(04_drag)
add_subdirectory(05_voronoi)
add_subdirectory(06_capture)
add_subdirectory(07_cylinder_array)
add_subdirectory(08_clogging)
