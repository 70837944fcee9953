# The Python module `voxgrasp` (pybind11): the C++ extension _voxgrasp plus the package files of
# voxgrasp/, laid out as a package in <build>/voxgrasp (importable from the build folder, or with
# PYTHONPATH=<build>) and installed by `cmake --install` under VOXGRASP_PYTHON_INSTALL_DIR.
#
# The interpreter, numpy and pybind11 are found in the top-level CMakeLists.txt (the tests use them).

set(VOXGRASP_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where `cmake --install` puts the voxgrasp package, relative to the prefix")
set(package_dir ${CMAKE_BINARY_DIR}/voxgrasp)

file(GLOB python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pybind11_add_module(voxgrasp_python MODULE NO_EXTRAS ${python_sources})
set_target_properties(voxgrasp_python PROPERTIES OUTPUT_NAME _voxgrasp LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_link_libraries(voxgrasp_python PRIVATE voxgrasp::cli voxgrasp::plan voxgrasp::data voxgrasp_warnings)

# The package's Python files, copied beside the extension at build time.
file(GLOB package_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/voxgrasp/*.py)
foreach(f ${package_files})
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${package_dir}/${name} COMMAND ${CMAKE_COMMAND} -E copy ${f} ${package_dir}/${name}
                     DEPENDS ${f})
  list(APPEND package_outputs ${package_dir}/${name})
endforeach()
add_custom_target(voxgrasp_python_files ALL DEPENDS ${package_outputs})
add_dependencies(voxgrasp_python voxgrasp_python_files)

# Installed: the extension, the package files and _paths.py, which names the shipped configs'
# folder relative to the package (both sit under the same prefix).
set(share_dir ${CMAKE_INSTALL_DATADIR}/voxgrasp)
file(RELATIVE_PATH share_from_package /p/${VOXGRASP_PYTHON_INSTALL_DIR}/voxgrasp /p/${share_dir})
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/_paths.py
     "# Written by CMake for the installed package: the shipped configs, relative to this folder.\n"
     "SHARE = \"${share_from_package}\"\n")
install(TARGETS voxgrasp_python LIBRARY DESTINATION ${VOXGRASP_PYTHON_INSTALL_DIR}/voxgrasp)
install(FILES ${package_files} ${CMAKE_CURRENT_BINARY_DIR}/_paths.py
        DESTINATION ${VOXGRASP_PYTHON_INSTALL_DIR}/voxgrasp)
