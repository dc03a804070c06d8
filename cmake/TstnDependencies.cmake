# Every third-party dependency of tstn, found once, all from Debian 12 packages
# (scripts/setup.sh installs them). TSTN_NETWORK_ONLY needs just Eigen and libtorch.

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

if(TSTN_SANITIZE)
  # The sanitized build has no Boost or FLANN: geometry, evaluation, the methods without the network,
  # and the adapters (PCL's common component). libtorch is used only by the network model library
  # (instrumented like every tstn target) and the checkpoint loader's fuzz target; Debian's libtorch
  # itself is not instrumented.
  find_package(CGAL REQUIRED)
  find_package(PCL 1.12 REQUIRED COMPONENTS common)
  find_package(nlohmann_json 3.10 REQUIRED)
  find_package(ZLIB REQUIRED)
  find_package(PNG REQUIRED)
  find_package(GIF 5 REQUIRED)  # animated previews (tstn render --animate)
  find_package(TinyGLTF REQUIRED CONFIG)
  find_package(Torch REQUIRED)
else()
  # Debian's libtorch is CPU-only; a CUDA libtorch (e.g. from a PyTorch wheel) is found the same way
  # through CMAKE_PREFIX_PATH.
  find_package(Torch REQUIRED)
  message(STATUS "tstn: libtorch ${Torch_VERSION} at ${Torch_DIR}")
endif()

if(NOT TSTN_NETWORK_ONLY AND NOT TSTN_SANITIZE)
  find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
  find_package(CGAL REQUIRED)
  find_package(flann REQUIRED CONFIG)
  # Only the components tstn uses: `common` holds pcl::PolygonMesh and needs no VTK.
  find_package(PCL 1.12 REQUIRED COMPONENTS common)
  find_package(nlohmann_json 3.10 REQUIRED)
  find_package(ZLIB REQUIRED)
  find_package(PNG REQUIRED)
  find_package(GIF 5 REQUIRED)  # animated previews (tstn render --animate)
  find_package(TinyGLTF REQUIRED CONFIG)  # the .glb sequences that Blender and web viewers play
  message(STATUS "tstn: CGAL ${CGAL_VERSION}, PCL ${PCL_VERSION}, Boost ${Boost_VERSION}")
endif()

# The Python module (plugin/python): pybind11 finds the interpreter and its headers through CMake's
# FindPython (Debian's python3-dev and pybind11-dev). The Debian interpreter comes first, since
# Debian's python3-numpy and python3-pytest are installed for it, whatever else is on PATH (a pyenv);
# -DPython_EXECUTABLE=... picks another.
if(TSTN_PYTHON AND NOT TSTN_NETWORK_ONLY AND NOT TSTN_SANITIZE)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter the module is built for")
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.6 CONFIG)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "tstn: the Python module needs pybind11 (apt install pybind11-dev python3-dev); "
                        "configure with -DTSTN_PYTHON=OFF to build without it")
  endif()
  message(STATUS "tstn: Python ${Python_VERSION}, pybind11 ${pybind11_VERSION}")
endif()

if(TSTN_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
