# The Python module `tstn` (docs/python.md): numpy in, numpy out. Two extension modules, so that
# importing tstn does not load libtorch:
#   tstn._core     meshes, sequences, bodies, motions, metrics, the fit, and every method and the
#                  evaluation through the registry without the networks (tstn_methods_light);
#   tstn._network  the same method and evaluation bindings over the full registry, imported by
#                  tstn/__init__.py the first time a network method is asked for.
# The package is assembled in ${PROJECT_BINARY_DIR}/python/tstn (PYTHONPATH=build/python) and
# installed under TSTN_PYTHON_INSTALL_DIR.
set(tstn_python_dir ${PROJECT_BINARY_DIR}/python/tstn)
set(TSTN_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
  CACHE STRING "Where `cmake --install` puts the Python package tstn, relative to the prefix")

# The method and evaluation bindings, compiled once and linked into both modules: each module's
# registry decides which methods run.
add_library(tstn_python_methods OBJECT bind_methods.cpp convert.cpp)
target_link_libraries(tstn_python_methods PRIVATE pybind11::headers Python::Module tstn_cxx
  tstn::geometry_io tstn::geometry_bodies tstn::geometry_motion tstn::evaluation_protocol tstn_warnings)
target_include_directories(tstn_python_methods PRIVATE ${PROJECT_SOURCE_DIR}/plugin/include)
set_target_properties(tstn_python_methods PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

foreach(module _core _network)
  pybind11_add_module(tstn_python${module} MODULE module${module}.cpp $<TARGET_OBJECTS:tstn_python_methods>)
  set_target_properties(tstn_python${module} PROPERTIES OUTPUT_NAME ${module}
    LIBRARY_OUTPUT_DIRECTORY ${tstn_python_dir})
  # Each module keeps its own copy of the static libraries to itself.
  target_link_options(tstn_python${module} PRIVATE -Wl,--exclude-libs,ALL)
  target_link_libraries(tstn_python${module} PRIVATE tstn_warnings)
  install(TARGETS tstn_python${module} LIBRARY DESTINATION ${TSTN_PYTHON_INSTALL_DIR}/tstn)
endforeach()
add_library(tstn_python_core_bindings OBJECT bind_core.cpp)
target_link_libraries(tstn_python_core_bindings PRIVATE pybind11::headers Python::Module tstn_cxx
  tstn::geometry_fitting tstn::evaluation_metrics tstn::geometry_motion tstn_warnings)
set_target_properties(tstn_python_core_bindings PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_sources(tstn_python_core PRIVATE $<TARGET_OBJECTS:tstn_python_core_bindings>)
target_link_libraries(tstn_python_core PRIVATE tstn_methods_light tstn::geometry_fitting tstn::evaluation_metrics
  tstn::evaluation_protocol tstn::geometry_motion)
target_link_libraries(tstn_python_network PRIVATE tstn_methods)

# The pure-Python part, copied beside the modules (a change re-runs the configure step).
foreach(file __init__.py __init__.pyi py.typed)
  configure_file(tstn/${file} ${tstn_python_dir}/${file} COPYONLY)
  install(FILES tstn/${file} DESTINATION ${TSTN_PYTHON_INSTALL_DIR}/tstn)
endforeach()
