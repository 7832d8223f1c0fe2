# The layers, each a target in its own folder; a target links only the ones below it:
#   protocol -> engine -> core,  protocol -> format -> core.
# core and format are plain C++ (no OpenMP, no -march=native): libanalysis and the file tools
# link format alone. DEM_ENGINE=OFF builds just those (tests/architecture checks it).
add_subdirectory(core)
add_subdirectory(format)
if(DEM_ENGINE)
  add_subdirectory(engine)
  add_subdirectory(protocol)
endif()
