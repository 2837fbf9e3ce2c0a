# The Python package `araplus`: the extension `araplus._araplus` (one binding
# file per library header, plus cli.cpp for the command line's answers) and the
# pure-Python package beside it, laid out in build/python/araplus so that
# PYTHONPATH=build/python imports it (docs/python.md).
pybind11_add_module(_araplus MODULE NO_EXTRAS
  module.cpp error.cpp bound.cpp relation.cpp constraint.cpp network.cpp problem.cpp
  search.cpp reader.cpp explain.cpp solve.cpp match.cpp describe.cpp rigidity.cpp recover.cpp
  render.cpp cli.cpp)
target_link_libraries(_araplus PRIVATE ara-commands)
target_compile_options(_araplus PRIVATE -Wall -Wextra -Wpedantic)
set_target_properties(_araplus PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/araplus)

set(ARAPLUS_PYTHON_FILES __init__.py __init__.pyi _araplus.pyi py.typed)
foreach(f ${ARAPLUS_PYTHON_FILES})
  configure_file(araplus/${f} ${CMAKE_CURRENT_BINARY_DIR}/araplus/${f} COPYONLY)
endforeach()

# `cmake --install build --component python --prefix VENV` puts the package
# where a virtual environment of this python3 looks (VENV/lib/python3.X/site-packages).
set(ARAPLUS_PYTHON_INSTALL_DIR
  "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
  CACHE STRING "Where the Python package goes, under the install prefix")
install(TARGETS _araplus LIBRARY DESTINATION ${ARAPLUS_PYTHON_INSTALL_DIR}/araplus
  COMPONENT python EXCLUDE_FROM_ALL)
list(TRANSFORM ARAPLUS_PYTHON_FILES PREPEND araplus/)
install(FILES ${ARAPLUS_PYTHON_FILES} DESTINATION ${ARAPLUS_PYTHON_INSTALL_DIR}/araplus
  COMPONENT python EXCLUDE_FROM_ALL)
