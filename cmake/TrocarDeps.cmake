# Every third-party package Trocar uses, found once here according to the TROCAR_WITH_* options.
# The installed package (TrocarConfig.cmake) includes this file again to recreate the same
# imported targets for a host, so it must work from the install tree too.

include(CMakeFindDependencyMacro)

# trocar_require(<option> <package> <found-var>): fail with the option to turn off.
macro(trocar_require option package found)
  if(NOT ${found})
    message(FATAL_ERROR "${option} is ON but ${package} was not found. Install it "
                        "(scripts/setup-deps installs every package) or configure with -D${option}=OFF.")
  endif()
endmacro()

# the engine: Eigen (public, some headers use its types), Bullet (private), threads
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# Bullet 3.24 (libbullet-dev): BulletConfig.cmake sets only variables, with paths relative to
# BULLET_ROOT_DIR. We use the single-precision build (no BT_USE_DOUBLE_PRECISION).
find_package(Bullet CONFIG REQUIRED)
if(NOT TARGET trocar::bullet)
  add_library(trocar::bullet INTERFACE IMPORTED)
  set(_bullet_libs "")
  foreach(_lib LinearMath BulletCollision BulletDynamics BulletSoftBody)
    find_library(TROCAR_${_lib}_LIBRARY NAMES ${_lib}
                 HINTS ${BULLET_ROOT_DIR}/${BULLET_LIBRARY_DIRS} REQUIRED)
    list(PREPEND _bullet_libs ${TROCAR_${_lib}_LIBRARY})
  endforeach()
  set_target_properties(trocar::bullet PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${_bullet_libs}")
endif()

if(TROCAR_WITH_ASSIMP)
  find_package(assimp QUIET)
  trocar_require(TROCAR_WITH_ASSIMP "assimp (libassimp-dev)" assimp_FOUND)
endif()

if(TROCAR_WITH_LUA)
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(LUA54 QUIET IMPORTED_TARGET lua5.4)
  endif()
  trocar_require(TROCAR_WITH_LUA "Lua 5.4 (liblua5.4-dev, through pkg-config)" LUA54_FOUND)
endif()

if(TROCAR_WITH_SQLITE)
  find_package(SQLite3 QUIET)
  trocar_require(TROCAR_WITH_SQLITE "SQLite 3 (libsqlite3-dev)" SQLite3_FOUND)
endif()

# the store's server backend lives in the metrics layer, which SQLite switches on
if(TROCAR_WITH_SQLITE AND TROCAR_WITH_POSTGRESQL)
  find_package(PostgreSQL QUIET)
  trocar_require(TROCAR_WITH_POSTGRESQL "libpq (libpq-dev)" PostgreSQL_FOUND)
endif()

if(TROCAR_WITH_VTK)
  # Debian's VTK 9.1; the components the viewer and the plots use (png: the system libpng VTK
  # links, for decoding textures safely).
  set(TROCAR_VTK_COMPONENTS
    ChartsCore CommonCore CommonDataModel IOImage InteractionStyle RenderingContext2D
    RenderingContextOpenGL2 RenderingCore RenderingFreeType RenderingOpenGL2 ViewsContext2D
    FiltersCore FiltersSources RenderingUI png
    # the anatomy asset pipeline (tools/assets): flying edges, texture maps, .vti
    FiltersGeneral FiltersTexture IOCore IOXML)
  find_package(VTK QUIET COMPONENTS ${TROCAR_VTK_COMPONENTS})
  trocar_require(TROCAR_WITH_VTK "VTK 9 (libvtk9-dev)" VTK_FOUND)
  set(TROCAR_VTK_LIBRARIES ${VTK_LIBRARIES})
endif()
