# Finds the third-party packages behind each tooluse component. Used by the project's own build
# and by the installed tooluseConfig.cmake, so that both agree on names and versions.
include_guard(GLOBAL)

macro(_tooluse_find name)
  if(COMMAND find_dependency)
    find_dependency(${name} ${ARGN})
  else()
    find_package(${name} ${ARGN} REQUIRED)
  endif()
endmacro()

macro(tooluse_find_dependencies)
  foreach(_tooluse_c ${ARGN})
    if(_tooluse_c STREQUAL "core")
      _tooluse_find(Eigen3 3.4 NO_MODULE)
    elseif(_tooluse_c STREQUAL "fit")
      _tooluse_find(Ceres 2.1)
    elseif(_tooluse_c STREQUAL "perception")
      _tooluse_find(Ceres 2.1)
      _tooluse_find(nanoflann 1.4)   # nearest neighbours for outlier removal and normals
      # VTK is not needed by the PCL modules tooluse uses; skipping it saves seconds and Qt flags.
      if(NOT DEFINED CMAKE_DISABLE_FIND_PACKAGE_VTK)
        set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)
        set(_tooluse_unset_vtk ON)
      endif()
      _tooluse_find(PCL 1.13 COMPONENTS common io kdtree search features filters segmentation surface)
      if(_tooluse_unset_vtk)
        unset(CMAKE_DISABLE_FIND_PACKAGE_VTK)
        unset(_tooluse_unset_vtk)
      endif()
      set(TOOLUSE_PCL_TARGETS pcl_common pcl_io pcl_kdtree pcl_search pcl_features pcl_filters
          pcl_segmentation pcl_surface)
    elseif(_tooluse_c STREQUAL "kinematics")
      _tooluse_find(urdfdom)   # no version argument: urdfdom's config rejects one
    elseif(_tooluse_c STREQUAL "sim")
      # Debian's BulletConfig.cmake has no targets; the double-precision build through pkg-config
      # gives an imported target carrying -DBT_USE_DOUBLE_PRECISION.
      _tooluse_find(PkgConfig)
      if(NOT TARGET PkgConfig::BULLET)
        pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET GLOBAL bullet-float64)
      endif()
    elseif(_tooluse_c STREQUAL "mesh")
      _tooluse_find(assimp 5)   # mesh files: STL, OBJ, PLY, DAE
    elseif(_tooluse_c STREQUAL "io")
      _tooluse_find(nlohmann_json 3)
      _tooluse_find(PkgConfig)
      if(NOT TARGET PkgConfig::STB)
        pkg_check_modules(STB REQUIRED IMPORTED_TARGET GLOBAL stb)   # stb_image_write for PNGs
      endif()
      if(NOT TARGET PkgConfig::CAIRO)
        pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET GLOBAL cairo)   # charts with text
      endif()
    endif()
  endforeach()
endmacro()
