# Imported targets for Debian packages whose CMake config does not provide them.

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
