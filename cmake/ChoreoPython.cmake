# The Python module (`import choreo`, python/, docs/python.md): built when pybind11 and the
# Python headers are found, unless CHOREO_PYTHON is set OFF. Not with the sanitizers: a module
# loaded into an uninstrumented interpreter cannot carry ASan's runtime.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  # Debian's interpreter, which has the numpy, h5py and pytest the tests use
  # (scripts/setup-debian.sh); a pyenv or venv python3 earlier on PATH may lack them.
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
set(choreo_python_default OFF)
if(NOT CHOREO_SANITIZE)
  find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
  if(Python3_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
    if(pybind11_FOUND)
      set(choreo_python_default ON)
    endif()
  endif()
endif()
option(CHOREO_PYTHON "Build the Python module (needs pybind11 and the Python 3 headers)"
       ${choreo_python_default})
if(CHOREO_PYTHON)
  if(CHOREO_SANITIZE)
    message(FATAL_ERROR "CHOREO_PYTHON cannot be built with CHOREO_SANITIZE")
  endif()
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.6 REQUIRED CONFIG)
endif()
